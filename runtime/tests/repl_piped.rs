//! `pmo repl`'s protocol for other programs, through the real binary:
//! standard input is not a terminal, so entries are read whole and each
//! gets one headline (its body indented) or, with `--json`, one JSON line.

mod common;

use serde_json::Value;

fn repl(args: &[&str], input: &str) -> (i32, String, String) {
    common::run_with_input(common::pmo_command().arg("repl").args(args), input)
}

/// The unindented lines: one per answer.
fn headlines(out: &str) -> Vec<&str> {
    out.lines()
        .filter(|l| !l.is_empty() && !l.starts_with(' '))
        .collect()
}

#[test]
fn one_headline_per_statement_and_errors_do_not_end_the_session() {
    let (code, out, err) = repl(
        &[],
        "let a = 1 + 2;\nlet b = nope;\na\ngoto (400 mm, 300 mm);\n",
    );
    assert_eq!(code, 0, "{err}");
    let h = headlines(&out);
    assert_eq!(h.len(), 4, "{out}");
    assert_eq!(h[0], "ok");
    assert!(h[1].starts_with("error[E0404]:"), "{out}");
    assert_eq!(h[2], "ok 3");
    assert!(h[3].starts_with("ok goto "), "{out}");
    assert!(
        h[3].contains("cycles") && h[3].contains("max following error"),
        "{out}"
    );
    // the diagnostic is drawn under its headline, pointing into the text typed
    assert!(out.contains("let b = nope;"), "{out}");
}

#[test]
fn a_multi_line_path_block_is_one_entry() {
    let input = "goto (400 mm, 300 mm);\n\
                 path p {\n    from (400 mm, 300 mm);\n    line to (450 mm, 300 mm);\n}\n\
                 // a comment alone gets no answer\n\n\
                 move p speed 20 mm/s;\n";
    let (code, out, err) = repl(&[], input);
    assert_eq!(code, 0, "{err}");
    let h = headlines(&out);
    assert_eq!(h.len(), 3, "{out}");
    assert_eq!(h[1], "ok");
    assert!(h[2].starts_with("ok speed "), "{out}");
}

#[test]
fn commands_answer_like_statements() {
    let (code, out, _) = repl(
        &[],
        ":status\n:frobnicate\n:program\nlet x = 1;\n:quit\nlet y = 2;\n",
    );
    assert_eq!(code, 0);
    let h = headlines(&out);
    assert_eq!(h.len(), 5, "{out}");
    assert_eq!(h[0], "ok");
    assert!(out.contains("  card         not opened yet"), "{out}");
    assert!(
        h[1].starts_with("error: unknown command `:frobnicate`"),
        "{out}"
    );
    assert!(h[1].contains(":status") && h[1].contains(":quit"), "{out}");
    assert_eq!(h[2], "error: nothing has moved yet");
    assert_eq!(h[4], "ok", "`:quit` answers, and nothing after it runs");
}

#[test]
fn json_is_one_object_per_entry() {
    let input = "let a = 2;\nlet b = nope;\npath p {\n  from (400 mm, 300 mm);\n  line to (410 mm, 300 mm);\n}\n\
                 goto (400 mm, 300 mm);\n:status\n";
    let (code, out, err) = repl(&["--json"], input);
    assert_eq!(code, 0, "{err}");
    let replies: Vec<Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    assert_eq!(replies.len(), 5, "{out}");
    let status: Vec<&str> = replies
        .iter()
        .map(|r| r["status"].as_str().unwrap())
        .collect();
    assert_eq!(status, ["ok", "error", "ok", "ok", "ok"]);
    assert_eq!(replies[1]["diagnostics"][0]["code"], "E0404");
    assert!(
        replies[1]["rendered"]
            .as_str()
            .unwrap()
            .contains("let b = nope;")
    );
    assert!(replies[3]["motion"]["cycles"].as_u64().unwrap() > 0);
    assert_eq!(replies[4]["command"], "status");
    assert_eq!(replies[4]["data"]["card"]["configured"], true);
}

#[test]
fn a_fault_is_exit_3_and_the_session_goes_on() {
    let input = "goto (400 mm, 300 mm);\ncard pcl832 { axis 2 { gain 0; } }\n\
                 goto (500 mm, 200 mm);\nlet x = 1;\n";
    let (code, out, _) = repl(&[], input);
    assert_eq!(code, 3, "{out}");
    let h = headlines(&out);
    assert!(h[2].starts_with("fault: "), "{out}");
    assert_eq!(h[3], "ok");
}

#[test]
fn a_file_runs_first_and_keeps_its_definitions() {
    let dir = std::env::temp_dir().join(format!("pmo-repl-piped-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("defs.pmo");
    std::fs::write(&file, "let pitch = 8;\nfn twice(x) { 2 * x }\n").unwrap();
    let (code, out, _) = repl(
        &[file.to_str().unwrap()],
        "twice(pitch)\ngoto (400 mm, 300 mm)\n",
    );
    assert_eq!(code, 0);
    assert_eq!(headlines(&out)[..2], ["ok", "ok 16"]);
    // An error at the end of a typed entry points into that entry, not the file.
    assert!(out.contains("[repl:1:"), "{out}");
    assert!(!out.contains("fn twice"), "{out}");
}

#[test]
fn an_unfinished_entry_at_the_end_gets_its_error_and_no_input_is_no_answer() {
    let (code, out, _) = repl(&[], "goto (400 mm,\n");
    assert_eq!(code, 0);
    let h = headlines(&out);
    assert_eq!(h.len(), 1, "{out}");
    assert!(h[0].starts_with("error["), "{out}");
    let (code, out, err) = common::run(common::pmo_command().arg("repl"));
    assert_eq!((code, out.as_str(), err.as_str()), (0, "", ""));
}

#[test]
fn program_and_plot_write_the_last_move() {
    let dir = std::env::temp_dir().join(format!("pmo-repl-out-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let program = dir.join("last.json");
    let plots = dir.join("plots");
    let input = format!(
        "goto (400 mm, 300 mm);\n:program {}\n:plot {}\n:program {}\n",
        program.display(),
        plots.display(),
        dir.join("no/such/dir/p.json").display()
    );
    let (code, out, _) = repl(&["--json"], &input);
    assert_eq!(code, 0, "{out}");
    let replies: Vec<Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(replies[1]["status"], "ok", "{out}");
    let saved: Value = serde_json::from_str(&std::fs::read_to_string(&program).unwrap()).unwrap();
    assert!(saved.is_object());
    assert_eq!(replies[2]["status"], "ok", "{out}");
    let files = replies[2]["data"].as_array().unwrap();
    assert!(!files.is_empty());
    assert!(
        files
            .iter()
            .all(|f| std::path::Path::new(f.as_str().unwrap()).exists())
    );
    // an unwritable place is an error that leaves nothing behind
    assert_eq!(replies[3]["status"], "error", "{out}");
    assert!(
        replies[3]["headline"]
            .as_str()
            .unwrap()
            .starts_with("error: cannot write")
    );
}

#[test]
fn the_real_time_flags_of_pmo_run_are_the_repls() {
    // The same flag groups as `pmo run --card pcl832`, with the same checks.
    for bad in [
        &["--rt-priority", "100"][..],
        &["--cpu", "100000"],
        &["--port-io", "isa"],
        &["--cycle-source", "/dev/ttyS0"],
        &["--clock-tolerance", "-5"],
    ] {
        let (code, _, err) = repl(bad, "");
        assert_eq!(code, 2, "{bad:?}: {err}");
    }
    let (code, out, err) = repl(
        &[
            "--rt-priority",
            "10",
            "--cpu",
            "0",
            "--port-io",
            "dev-port",
            "--cycle-source",
            "pc-clock",
            "--clock-tolerance",
            "50",
        ],
        "let a = 1;\n",
    );
    assert_eq!(code, 0, "{out}{err}");
}
