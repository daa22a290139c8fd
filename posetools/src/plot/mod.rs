//! Plots of tracks and error series (PNG and SVG, embedded font).
