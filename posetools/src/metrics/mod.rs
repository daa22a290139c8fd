//! Error metrics: each metric's exact definition is written next to its code.
