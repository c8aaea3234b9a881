//! armctl-sim (being built).
