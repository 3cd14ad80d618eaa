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
/// `cargo test` builds the library as an rlib only, so the shared library is
/// built here when it is missing (cargo releases its lock while tests run).
pub fn lib_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().and_then(Path::parent).unwrap().to_path_buf();
    if !dir.join("libpmo.so").exists() {
        let status = Command::new(env!("CARGO"))
            .args(["build", "-p", "pmo-capi", "--lib"])
            .current_dir(repo())
            .status()
            .expect("cargo runs");
        assert!(status.success(), "cargo build -p pmo-capi failed");
    }
    assert!(
        dir.join("libpmo.so").exists(),
        "no libpmo.so in {}",
        dir.display()
    );
    dir
}
