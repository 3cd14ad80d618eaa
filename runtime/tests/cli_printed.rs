//! What a script prints reaches stderr in every command, and standard
//! output keeps only the command's result.

mod common;

fn pmo(args: &[&str]) -> (i32, String, String) {
    common::run(common::pmo_command().args(args))
}

fn script(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("pmo-printed-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn check_compile_and_run_show_printed_lines_on_stderr() {
    let f = script(
        "hello.pmo",
        "print(\"hello\");\ndebug(2 mm);\ngoto (400 mm, 300 mm);\n",
    );
    let (code, out, err) = pmo(&["check", "--json", &f]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("hello\n[debug] 2 mm\n"), "{err}");
    assert!(
        serde_json::from_str::<serde_json::Value>(&out).is_ok(),
        "{out}"
    );
    let (code, out, err) = pmo(&["compile", &f]);
    assert_eq!(code, 0, "{err}");
    assert!(err.starts_with("hello\n"), "{err}");
    assert!(!out.contains("hello"));
    let (code, _, err) = pmo(&["run", "--no-plots", &f]);
    assert_eq!(code, 0, "{err}");
    assert!(err.starts_with("hello\n"), "{err}");
}

#[test]
fn lines_printed_before_an_error_come_before_it() {
    let f = script("fails.pmo", "print(\"before\");\nlet x = 1 mm + 1 s;\n");
    let (code, _, err) = pmo(&["check", &f]);
    assert_eq!(code, 1);
    let at = err.find("before").expect("printed");
    assert!(at < err.find("E0306").expect("diagnostic"), "{err}");
}
