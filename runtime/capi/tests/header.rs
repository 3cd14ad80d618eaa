//! `include/pmo.h` is what cbindgen makes of the code: if a signature, a
//! status or a doc comment changes without the header, this fails.
//! `BLESS=1 cargo test -p pmo-capi --test header` rewrites the header.

use std::path::PathBuf;

#[test]
fn the_header_matches_the_code() {
    let crate_dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).unwrap();
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(&crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen reads the crate")
        .write(&mut generated);
    let generated = String::from_utf8(generated).unwrap();
    let path = crate_dir.join("include/pmo.h");
    if std::env::var_os("BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/pmo.h differs from the code; run BLESS=1 cargo test -p pmo-capi --test header"
    );
}
