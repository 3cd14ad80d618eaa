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
