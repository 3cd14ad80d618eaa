//! Shared by the file-driven tests: the `.pmo` files of a folder under `lang/tests/`.

use std::path::{Path, PathBuf};

/// The `.pmo` files in `lang/tests/<folder>`, sorted so reports are stable.
pub fn pmo_files(folder: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join(folder);
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "pmo"))
        .collect();
    v.sort();
    v
}
