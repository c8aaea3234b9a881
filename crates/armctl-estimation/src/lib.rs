//! armctl-estimation (being built).
