//! AFL++ entry point for the URDF loader target ([`armctl_fuzz::urdf`]).
//! Built and run by `cargo xtask fuzz --target urdf`.

fn main() {
    afl::fuzz!(|data: &[u8]| armctl_fuzz::urdf(data));
}
