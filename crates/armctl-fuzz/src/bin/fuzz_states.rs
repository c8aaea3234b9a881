//! AFL++ entry point for the `armctl dynamics` JSON Lines reader target
//! ([`armctl_fuzz::states`]). Built and run by `cargo xtask fuzz --target states`.

fn main() {
    afl::fuzz!(|data: &[u8]| armctl_fuzz::states(data));
}
