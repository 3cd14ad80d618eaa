//! examples/host.rs, the embedding example, runs: its own function and
//! constant reach the script, and its callback sees every cycle.

use std::path::Path;
use std::process::Command;

#[test]
fn the_host_example_registers_a_function_and_runs_its_script() {
    // `cargo test` builds the examples beside the test binaries' folder.
    let exe = std::env::current_exe().unwrap();
    let debug = exe.parent().and_then(Path::parent).unwrap();
    let host = debug.join("examples/host");
    let out = Command::new(&host)
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", host.display()));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // goto, then `passes` = 2 times (move, goto back).
    assert!(stdout.contains("compiled: 5 moves"), "{stdout}");
    assert!(stdout.contains("ok "), "{stdout}");
    assert!(
        stdout.contains("worst following error seen by the host"),
        "{stdout}"
    );
}
