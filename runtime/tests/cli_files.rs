//! The `pmo` command never loses data: outputs are written atomically, never
//! onto the script, plots that cannot be written are an error (exit 2) and
//! leave no half-written file; a script can come from standard input.

mod common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const PMO: &str = env!("CARGO_BIN_EXE_pmo");

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("pmo-files-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn fig3() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/fig3.pmo"))
        .unwrap()
}

fn pmo_in(cwd: &Path, args: &[&str]) -> (i32, String) {
    let (code, _, stderr) = common::run(common::pmo_command().args(args).current_dir(cwd));
    (code, stderr)
}

fn leftovers(d: &Path) -> Vec<String> {
    std::fs::read_dir(d)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect()
}

#[test]
fn compile_refuses_to_overwrite_its_script() {
    let d = dir("self");
    std::fs::write(d.join("x.pmo"), fig3()).unwrap();
    std::os::unix::fs::symlink("x.pmo", d.join("link.pmo")).unwrap();
    std::fs::hard_link(d.join("x.pmo"), d.join("hard.pmo")).unwrap();
    std::fs::create_dir(d.join("sub")).unwrap();
    for (script, out) in [
        ("x.pmo", "x.pmo"),
        ("x.pmo", "./x.pmo"),
        ("x.pmo", "sub/../x.pmo"),
        ("link.pmo", "x.pmo"),
        ("x.pmo", "link.pmo"),
        ("hard.pmo", "x.pmo"),
    ] {
        let (code, err) = pmo_in(&d, &["compile", script, "-o", out]);
        assert_eq!(code, 2, "{script} -o {out}: {err}");
        assert!(err.contains("the script itself"), "{err}");
    }
    assert_eq!(std::fs::read_to_string(d.join("x.pmo")).unwrap(), fig3());
}

#[test]
fn a_failed_write_keeps_the_old_output_whole() {
    let d = dir("fsize");
    std::fs::write(d.join("x.pmo"), fig3()).unwrap();
    std::fs::write(d.join("out.json"), "old contents").unwrap();
    // 16 blocks of 512 bytes: the 130 kB program cannot be written.
    let out = Command::new("prlimit")
        .args(["--fsize=8192", PMO, "compile", "x.pmo", "-o", "out.json"])
        .current_dir(&d)
        .output();
    let Ok(out) = out else {
        eprintln!("prlimit not available: skipped");
        return;
    };
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read_to_string(d.join("out.json")).unwrap(),
        "old contents"
    );
    assert!(leftovers(&d).is_empty(), "{:?}", leftovers(&d));
    // Standard output redirected to a file is held to the same limit.
    let file = std::fs::File::create(d.join("stdout.json")).unwrap();
    let out = Command::new("prlimit")
        .args(["--fsize=8192", PMO, "compile", "x.pmo"])
        .current_dir(&d)
        .stdout(file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn compile_replaces_an_existing_output() {
    let d = dir("replace");
    std::fs::write(d.join("x.pmo"), fig3()).unwrap();
    std::fs::write(d.join("out.csv"), "old").unwrap();
    let (code, err) = pmo_in(
        &d,
        &["compile", "x.pmo", "-o", "out.csv", "--format", "csv"],
    );
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::read_to_string(d.join("out.csv"))
            .unwrap()
            .starts_with("cycle,")
    );
    assert!(leftovers(&d).is_empty());
}

#[test]
fn plots_that_cannot_be_written_exit_2_and_leave_nothing() {
    let d = dir("plots");
    std::fs::write(d.join("x.pmo"), fig3()).unwrap();
    std::fs::write(d.join("plots"), "a file, not a folder").unwrap();
    let (code, err) = pmo_in(&d, &["run", "x.pmo", "--plots", "plots"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("plots could not be written"), "{err}");
    assert!(leftovers(&d).is_empty(), "{:?}", leftovers(&d));
    // A file size limit stops the pictures half-way: none is left.
    let out = Command::new("prlimit")
        .args(["--fsize=4096", PMO, "run", "x.pmo", "--plots", "pics"])
        .current_dir(&d)
        .output();
    if let Ok(out) = out {
        assert_eq!(
            out.status.code(),
            Some(2),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let pics: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains("pics"))
            .flat_map(|e| std::fs::read_dir(e.path()).into_iter().flatten())
            .collect();
        assert!(pics.is_empty(), "{pics:?}");
        assert!(leftovers(&d).is_empty(), "{:?}", leftovers(&d));
    }
}

fn with_stdin(args: &[&str], input: &str) -> (i32, String, String) {
    let mut child = Command::new(PMO)
        .args(args)
        .env("NO_COLOR", "1")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_dash_reads_the_script_from_standard_input() {
    let (code, _, err) = with_stdin(&["check", "-"], &fig3());
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("<stdin>: ok"), "{err}");
    let (code, _, err) = with_stdin(&["check", "-"], "let x = 1 mm + 1 s;");
    assert_eq!(code, 1);
    assert!(err.contains("E0306") && err.contains("<stdin>:1:"), "{err}");
    let (code, out, err) = with_stdin(&["compile", "-", "--format", "csv"], &fig3());
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("cycle,"));
    let (code, out, err) = with_stdin(&["run", "-", "--no-plots"], &fig3());
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("result       ok"), "{out}");
}
