//! The `pmo` command.
fn main() {}
