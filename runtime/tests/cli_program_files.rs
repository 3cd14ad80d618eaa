//! The program files `pmo compile` writes and `pmo run` reads back: the
//! streamed JSON is the document the in-memory serialiser gives, the binary
//! form reads back identical to the JSON, both run as the script does, and a
//! damaged file is refused with a reason and exit code 2.

mod common;

use std::path::{Path, PathBuf};

use pmo_runtime::compile::{CompileOptions, Summary, compile};
use pmo_stdlib::program::{FORMAT_VERSION, PulseProgram};
use serde::{Deserialize, Serialize};

fn examples() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "pmo"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "{files:?}");
    files
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("pmo-programs-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `pmo ARGS` in `cwd`: (exit code, stdout, stderr).
fn pmo(cwd: &Path, args: &[&str]) -> (i32, String, String) {
    common::run(common::pmo_command().args(args).current_dir(cwd))
}

fn compile_to(cwd: &Path, script: &Path, out: &str, extra: &[&str]) -> PathBuf {
    let script = script.to_str().unwrap();
    let (code, _, err) = pmo(cwd, &[&["compile", script, "-o", out], extra].concat());
    assert_eq!(code, 0, "{err}");
    cwd.join(out)
}

/// The program of `script`, compiled in this process as `pmo compile` does.
fn compiled(script: &Path) -> PulseProgram {
    let source = std::fs::read_to_string(script).unwrap();
    let options = CompileOptions {
        source_hash: Some(pmo_runtime::compile::source_hash(&source)),
        ..CompileOptions::default()
    };
    compile(&source, &options).unwrap().program
}

/// What `pmo compile` wrote before it streamed: one pretty string of the
/// summary and the program, built in memory.
fn in_memory(p: &PulseProgram, with_trajectory: bool) -> String {
    #[derive(Serialize)]
    struct Out<P> {
        summary: Summary,
        program: P,
    }
    let out = Out {
        summary: Summary::of(p),
        program: p.stored(with_trajectory),
    };
    serde_json::to_string_pretty(&out).unwrap() + "\n"
}

#[derive(Deserialize)]
struct Compiled {
    program: PulseProgram,
}

fn read_json(file: &Path) -> PulseProgram {
    let text = std::fs::read_to_string(file).unwrap();
    serde_json::from_str::<Compiled>(&text).unwrap().program
}

fn read_binary(file: &Path) -> PulseProgram {
    let bytes = std::fs::read(file).unwrap();
    PulseProgram::read_binary(&bytes[..], bytes.len() as u64).unwrap()
}

#[test]
fn the_streamed_json_is_the_in_memory_document_on_every_example() {
    let d = dir("streamed");
    for script in examples() {
        let program = compiled(&script);
        let file = compile_to(&d, &script, "full.json", &["--trajectory"]);
        let streamed = std::fs::read_to_string(&file).unwrap();
        assert!(
            streamed == in_memory(&program, true),
            "{}",
            script.display()
        );
        // Standard output streams the same bytes; without --trajectory the
        // document only lacks the trajectory.
        let (code, stdout, err) = pmo(&d, &["compile", script.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        assert!(stdout == in_memory(&program, false), "{}", script.display());
        assert!(!stdout.contains("\"trajectory\""));
    }
}

#[test]
fn a_binary_program_reads_back_identical_to_the_json_one() {
    let d = dir("binary");
    for script in examples() {
        for extra in [&["--trajectory"][..], &[]] {
            let json = compile_to(&d, &script, "p.json", extra);
            let binary = compile_to(
                &d,
                &script,
                "p.bin",
                &[&["--format", "binary"], extra].concat(),
            );
            let (from_json, from_binary) = (read_json(&json), read_binary(&binary));
            // (Not assert_eq: a difference would print two whole programs.)
            assert!(from_json == from_binary, "{} {extra:?}", script.display());
            assert_eq!(from_binary.format, FORMAT_VERSION);
            let bytes = (
                std::fs::metadata(&json).unwrap().len(),
                std::fs::metadata(&binary).unwrap().len(),
            );
            assert!(
                bytes.1 < bytes.0,
                "binary {} B, JSON {} B",
                bytes.1,
                bytes.0
            );
        }
    }
}

/// `pmo run FILE --json --no-plots`: its summary and execution report.
fn run_json(cwd: &Path, file: &Path) -> serde_json::Value {
    let (code, out, err) = pmo(
        cwd,
        &["run", file.to_str().unwrap(), "--json", "--no-plots"],
    );
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

#[test]
fn a_program_file_runs_as_its_script_does() {
    let d = dir("run");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/fig3.pmo");
    let from_script = run_json(&d, &script);
    for (file, extra) in [
        ("p.json", &[][..]),
        ("t.json", &["--trajectory"][..]),
        ("p.bin", &["--format", "binary"][..]),
    ] {
        let program = compile_to(&d, &script, file, extra);
        let run = run_json(&d, &program);
        assert_eq!(run["summary"], from_script["summary"], "{file}");
        assert_eq!(
            run["execution"]["axes"], from_script["execution"]["axes"],
            "{file}"
        );
        assert_eq!(run["execution"]["outcome"], "completed");
    }
    // A bare program, as `PulseProgram::to_json` and the REPL's `:program FILE` write it.
    let bare = d.join("bare.json");
    std::fs::write(&bare, compiled(&script).to_json()).unwrap();
    assert_eq!(run_json(&d, &bare)["summary"], from_script["summary"]);
    // The plots of a program without its trajectory are drawn from the
    // angles its pulses command (no path-speed figure: λ is not in them).
    let bin = d.join("p.bin");
    let (code, _, err) = pmo(&d, &["run", bin.to_str().unwrap(), "--plots", "plots"]);
    assert_eq!(code, 0, "{err}");
    assert!(d.join("plots/joints.svg").exists());
    assert!(d.join("plots/following_error.svg").exists());
}

#[test]
fn a_damaged_program_file_is_refused_with_a_reason() {
    let d = dir("damaged");
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/fig3.pmo");
    let good = std::fs::read(compile_to(&d, &script, "good.bin", &["--format", "binary"])).unwrap();
    let mut newer = good.clone();
    newer[8..12].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes());
    let mut huge_runs = good.clone();
    let meta = u64::from_le_bytes(good[16..24].try_into().unwrap()) as usize;
    huge_runs[24 + meta..32 + meta].copy_from_slice(&u64::MAX.to_le_bytes());
    let cases: [(&str, Vec<u8>, &str); 5] = [
        ("cut.bin", good[..good.len() / 2].to_vec(), "truncated"),
        ("newer.bin", newer, "use a newer pmo"),
        ("runs.bin", huge_runs, "corrupt"),
        ("empty.json", Vec::new(), "cannot read the program"),
        (
            "text.json",
            b"{\"summary\": {}, \"program\": 3}".to_vec(),
            "cannot read the program",
        ),
    ];
    for (name, bytes, expected) in cases {
        std::fs::write(d.join(name), bytes).unwrap();
        let (code, _, err) = pmo(&d, &["run", name, "--no-plots"]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(
            err.contains(expected) && !err.contains("panicked"),
            "{name}: {err}"
        );
    }
}
