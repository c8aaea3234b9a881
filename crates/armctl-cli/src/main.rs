//! The armctl command-line tool (being built).
fn main() {}
