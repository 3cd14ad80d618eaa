//! What the CLI tests share: running the real `pmo` binary.
// Each test binary compiles this module and uses a part of it.
#![allow(dead_code)]

use std::process::Command;

/// A `pmo` command with plain (uncoloured) diagnostics.
pub fn pmo_command() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_pmo"));
    c.env("NO_COLOR", "1");
    c
}

/// Runs `command`: (exit code, or −1 for a signal; stdout; stderr).
pub fn run(command: &mut Command) -> (i32, String, String) {
    let out = command.output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs `command` with `input` on its standard input: as [`run`].
pub fn run_with_input(command: &mut Command, input: &str) -> (i32, String, String) {
    use std::io::Write;
    use std::process::Stdio;
    let mut child = command
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_string();
    // Written from a thread: the child may answer before it read everything.
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let out = child.wait_with_output().unwrap();
    let _ = writer.join();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The paper's robot (planar, elbow up, with acceleration limits) and card,
/// for scripts that add their paths and moves.
pub const PAPER_SETUP: &str = r#"
robot puma560 {
    plane x = -149.09 mm;
    elbow up;
    joint 2 { vmax 0.5 rad/s; amax 1 rad/s^2; }
    joint 3 { vmax 0.5 rad/s; amax 1 rad/s^2; }
}
card pcl832 {
    dda 15 ms;
    axis 2 { joint 2; gear 107.36; encoder 800;  gain 8; }
    axis 3 { joint 3; gear 53.69;  encoder 1000; gain 8; }
}
"#;
