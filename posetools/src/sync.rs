//! Time synchronisation of an estimate against a ground truth.
