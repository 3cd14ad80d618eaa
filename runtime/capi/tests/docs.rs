//! The C example of docs/embedding.md compiles with gcc against libpmo and runs.

mod common;

use std::process::Command;

#[test]
fn the_c_example_of_the_embedding_guide_runs() {
    let repo = common::repo();
    let doc = std::fs::read_to_string(repo.join("docs/embedding.md")).unwrap();
    let start = doc.find("```c\n").expect("a ```c block") + 5;
    let code = &doc[start..start + doc[start..].find("```").unwrap()];
    let dir = std::env::temp_dir().join(format!("pmo-doc-c-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("example.c"), code).unwrap();
    let lib = common::lib_dir();
    let cc = Command::new("gcc")
        .args(["-std=c99", "-Wall", "-Werror", "-o"])
        .arg(dir.join("example"))
        .arg(dir.join("example.c"))
        .arg("-I")
        .arg(repo.join("runtime/capi/include"))
        .arg("-L")
        .arg(&lib)
        .arg("-lpmo")
        .output()
        .unwrap();
    assert!(
        cc.status.success(),
        "{}",
        String::from_utf8_lossy(&cc.stderr)
    );
    let run = Command::new(dir.join("example"))
        .env("LD_LIBRARY_PATH", &lib)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(out.contains("cycles on 2 axes; completed"), "{out}");
}
