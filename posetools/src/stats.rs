//! Summary statistics of an error series.
