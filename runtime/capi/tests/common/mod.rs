//! What the host tests share: the folder of `libpmo.so`.
// Each test binary compiles this module and uses a part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository's root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The target folder this test binary was built into, holding `libpmo.so`.
/// `cargo test` does not put the shared library there (it builds it under
/// `deps/` at most), so it is built here every time, in the test binary's
/// profile: a copy left by an earlier build would be tested against today's
/// Rust figures (cargo releases its lock while tests run, and an up-to-date
/// build is a no-op).
pub fn lib_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().and_then(Path::parent).unwrap().to_path_buf();
    let mut build = Command::new(env!("CARGO"));
    build.args(["build", "-p", "pmo-capi", "--lib"]);
    if dir.file_name().is_some_and(|n| n == "release") {
        build.arg("--release");
    }
    let status = build.current_dir(repo()).status().expect("cargo runs");
    assert!(status.success(), "cargo build -p pmo-capi failed");
    assert!(
        dir.join("libpmo.so").exists(),
        "no libpmo.so in {}",
        dir.display()
    );
    dir
}

/// Compiles the C program `source` with gcc against `pmo.h` and libpmo, strictly
/// (`-Wall -Wextra -Werror`), into the executable `out`.
pub fn compile_c(source: &Path, out: &Path) {
    let cc = Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(out)
        .arg(source)
        .arg("-I")
        .arg(repo().join("runtime/capi/include"))
        .arg("-L")
        .arg(lib_dir())
        .arg("-lpmo")
        .output()
        .expect("gcc runs");
    assert!(
        cc.status.success(),
        "gcc: {}",
        String::from_utf8_lossy(&cc.stderr)
    );
}

/// Runs a host program with libpmo on its library path; its standard output,
/// after checking that it succeeded.
pub fn run_host(command: &mut Command) -> String {
    let run = command
        .env("LD_LIBRARY_PATH", lib_dir())
        .output()
        .expect("the host runs");
    let stdout = String::from_utf8_lossy(&run.stdout).into_owned();
    assert!(
        run.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&run.stderr)
    );
    stdout
}
