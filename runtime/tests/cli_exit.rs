//! The `pmo` command's exit codes and outputs: 0 ok, 1 script errors, 2 usage.

mod common;

use std::path::PathBuf;

fn pmo(args: &[&str]) -> (i32, String, String) {
    common::run(common::pmo_command().args(args))
}

fn example(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(name)
        .display()
        .to_string()
}

fn temp(name: &str, text: &[u8]) -> String {
    let dir = std::env::temp_dir().join(format!("pmo-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn check_ok_is_0() {
    let (code, _, err) = pmo(&["check", &example("fig3.pmo")]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("ok"));
}

#[test]
fn compile_json_has_the_summary() {
    let (code, out, err) = pmo(&["compile", &example("fig3.pmo")]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let s = &v["summary"];
    assert_eq!(s["cycles"], 567);
    assert!(s["duration_s"].as_f64().unwrap() > 6.0);
    assert!(s["dda"]["period_s"].as_f64().unwrap() < 0.015);
    assert_eq!(s["axes"][0]["axis"], 2);
    assert!(s["axes"][0]["net_pulses"].is_i64());
    assert!(s["axes"][0]["max_pulses_per_cycle"].is_u64());
    assert_eq!(s["moves"][1]["profile"], "cruise");
    assert!(v["program"]["runs"].is_array());
}

#[test]
fn compile_csv_to_file() {
    let out_path = std::env::temp_dir().join(format!("pmo-cli-{}-fig3.csv", std::process::id()));
    let (code, _, err) = pmo(&[
        "compile",
        &example("fig3.pmo"),
        "-o",
        &out_path.display().to_string(),
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(&out_path).unwrap();
    assert!(csv.starts_with("cycle,"));
    assert_eq!(csv.lines().count(), 568);
}

#[test]
fn run_executes_fig3_on_the_simulator_and_writes_the_plots() {
    let plots = std::env::temp_dir().join(format!("pmo-cli-plots-{}", std::process::id()));
    let dir = plots.display().to_string();
    let (code, out, err) = pmo(&["run", &example("fig3.pmo"), "--plots", &dir]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("567"), "{out}");
    assert!(out.contains("14.8444 ms"), "{out}");
    assert!(out.contains("dominant joint"), "{out}");
    assert!(
        out.contains("executed     on the simulator: 567 of 567 cycles"),
        "{out}"
    );
    assert!(out.contains("after settling 0"), "{out}");
    for f in [
        "path.svg",
        "joints.svg",
        "pulses.svg",
        "following_error.svg",
        "speed.svg",
    ] {
        assert!(plots.join(f).exists(), "{f} missing: {out}");
    }
    // The JSON report carries the same figures for tools.
    let (code, out, _) = pmo(&["run", &example("fig3.pmo"), "--no-plots", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["execution"]["outcome"], "completed");
    assert_eq!(v["execution"]["program_cycles"], 567);
    assert!(v["execution"]["axes"][0]["max_abs_error"].as_u64().unwrap() < 2047);
}

#[test]
fn a_run_that_faults_is_3_and_says_why() {
    // Gain 0: the axis never follows, the executor stops on the following-error limit.
    let f = temp(
        "gain0.pmo",
        include_str!("../../examples/fig3.pmo")
            .replace("gain 8; }\n    axis 3", "gain 0; }\n    axis 3")
            .as_bytes(),
    );
    let (code, out, err) = pmo(&["run", &f, "--no-plots"]);
    assert_eq!(code, 3, "{out}{err}");
    assert!(out.contains("fault"), "{out}");
}

#[test]
fn script_errors_are_1_with_a_rendered_diagnostic() {
    let f = temp(
        "bad.pmo",
        b"robot puma560 {\n    joint 2 { vmax 0.5 mm/s; }\n}\n",
    );
    for cmd in ["check", "compile", "run"] {
        let (code, _, err) = pmo(&[cmd, &f]);
        assert_eq!(code, 1, "{cmd}: {err}");
        assert!(
            err.contains("E0306") && err.contains("bad.pmo:2:15"),
            "{err}"
        );
    }
}

#[test]
fn check_json_lists_diagnostics() {
    let f = temp("bad2.pmo", b"let r = 250 mmm;\n");
    let (code, out, _) = pmo(&["check", &f, "--json"]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let d = &v[0];
    assert_eq!(d["code"], "E0301");
    assert_eq!(d["line"], 1);
    assert_eq!(d["column"], 13);
    assert!(d["span"]["start"].is_u64() && d["help"].is_string() && d["message"].is_string());
}

#[test]
fn usage_and_unreadable_files_are_2() {
    assert_eq!(pmo(&[]).0, 2);
    assert_eq!(pmo(&["frobnicate"]).0, 2);
    assert_eq!(pmo(&["check"]).0, 2);
    assert_eq!(pmo(&["check", "/nonexistent/x.pmo"]).0, 2);
    assert_eq!(
        pmo(&["compile", &example("fig3.pmo"), "--format", "xml"]).0,
        2
    );
}

#[test]
fn empty_file_is_ok() {
    let f = temp("empty.pmo", b"");
    assert_eq!(pmo(&["check", &f]).0, 0);
}

#[test]
fn random_bytes_are_1() {
    let f = temp(
        "bytes.pmo",
        &[0x89, b'P', b'N', b'G', 0, 0xff, 0xfe, b'{', b'('],
    );
    let (code, _, err) = pmo(&["check", &f]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("bytes.pmo:1:1"), "{err}");
}

#[test]
fn the_card_block_overrides_the_simulator() {
    // A 1 A amplifier on axis 3 cannot hold the arm against gravity: the run faults,
    // while the same program with the default 12 A one completes.
    let weak = include_str!("../../examples/fig3.pmo").replace(
        "encoder 1000; gain 8; }",
        "encoder 1000; gain 8; peak_current 1; }",
    );
    let f = temp("weak.pmo", weak.as_bytes());
    let (code, out, err) = pmo(&["run", &f, "--no-plots"]);
    assert_eq!(code, 3, "{out}{err}");
    assert!(out.contains("on axis 3"), "{out}");
    // The pulse program itself does not change.
    let (_, a, _) = pmo(&["compile", &f]);
    let (_, b, _) = pmo(&["compile", &example("fig3.pmo")]);
    let cycles = |s: &str| {
        serde_json::from_str::<serde_json::Value>(s).unwrap()["summary"]["cycles"].clone()
    };
    assert_eq!(cycles(&a), cycles(&b));
}
