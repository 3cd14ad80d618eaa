//! `pmo completions` and `pmo man`: generated from the command's own
//! definition, so every subcommand and flag is in them.

mod common;

fn pmo(args: &[&str]) -> String {
    let (code, out, err) = common::run(common::pmo_command().args(args));
    assert_eq!(code, 0, "{err}");
    out
}

#[test]
fn completions_for_every_shell_know_the_subcommands() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let script = pmo(&["completions", shell]);
        for word in ["repl", "run", "compile", "check", "position-tolerance"] {
            assert!(script.contains(word), "{shell} completion lacks {word}");
        }
    }
    // The bash script is valid bash.
    let dir = std::env::temp_dir().join(format!("pmo-completions-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("pmo.bash");
    std::fs::write(&path, pmo(&["completions", "bash"])).unwrap();
    let status = std::process::Command::new("bash")
        .arg("-n")
        .arg(&path)
        .status()
        .unwrap();
    assert!(status.success());
}

#[test]
fn the_man_page_lists_the_subcommands() {
    let page = pmo(&["man"]);
    assert!(page.contains(".TH pmo 1"), "{page}");
    for word in ["repl", "completions", "compile"] {
        assert!(page.contains(word), "the man page lacks {word}");
    }
}

#[test]
fn an_unknown_shell_is_a_usage_error() {
    let (code, _, err) = common::run(common::pmo_command().args(["completions", "cmd.exe"]));
    assert_eq!(code, 2);
    assert!(err.contains("possible values"), "{err}");
}
