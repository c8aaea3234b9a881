//! armctl-plot (being built).
