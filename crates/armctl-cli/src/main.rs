//! The `armctl` binary: everything is in the library (`src/lib.rs`).

fn main() {
    std::process::exit(armctl_cli::main());
}
