//! AFL++ entry point for the scenario parser and builder target
//! ([`armctl_fuzz::scenario`]). Built and run by `cargo xtask fuzz --target scenario`.

fn main() {
    afl::fuzz!(|data: &[u8]| armctl_fuzz::scenario(data));
}
