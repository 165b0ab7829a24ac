//! Repository tasks, run as `cargo xtask TASK`.

fn main() {
    println!("xtask: placeholder");
}
