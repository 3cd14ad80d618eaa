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
    common::compile_c(&dir.join("example.c"), &dir.join("example"));
    let out = common::run_host(&mut Command::new(dir.join("example")));
    assert!(out.contains("cycles on 2 axes; completed"), "{out}");
}
