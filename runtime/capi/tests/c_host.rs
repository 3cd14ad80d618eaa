//! libpmo from outside, as hosts use it: a C program compiled with gcc and
//! linked against the cdylib, and Python through ctypes against the same
//! library; both must see the figures the Rust API gives for fig3.

mod common;

use std::path::PathBuf;
use std::process::Command;

use common::{compile_c, lib_dir, repo, run_host};

use pmo_runtime::compile::{CompileOptions, compile};

fn fig3() -> PathBuf {
    repo().join("examples/fig3.pmo")
}

/// What the Rust API says of fig3, as the hosts print it.
fn expected() -> Vec<(String, String)> {
    let source = std::fs::read_to_string(fig3()).unwrap();
    let p = compile(&source, &CompileOptions::default())
        .unwrap()
        .program;
    let net = p.net_pulses();
    let mut e = vec![
        ("cycles".to_string(), p.cycles().to_string()),
        ("duration".to_string(), format!("{:.9}", p.duration_s())),
        ("axes".to_string(), p.header.axes.len().to_string()),
        ("runs".to_string(), p.runs.len().to_string()),
    ];
    for a in &p.header.axes {
        e.push((
            format!("net_axis{}", a.axis),
            net[usize::from(a.axis - 1)].to_string(),
        ));
    }
    e
}

fn parse(stdout: &str) -> Vec<(String, String)> {
    stdout
        .lines()
        .filter_map(|l| l.split_once('='))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn check(stdout: &str) {
    let got = parse(stdout);
    for (k, v) in expected() {
        let found = got
            .iter()
            .find(|(key, _)| *key == k)
            .map(|(_, v)| v.clone());
        assert_eq!(found.as_deref(), Some(v.as_str()), "{k} in\n{stdout}");
    }
    assert!(
        got.iter().any(|(k, v)| k == "misuse" && v == "refused"),
        "{stdout}"
    );
}

#[test]
fn a_c_program_linked_against_libpmo_sees_the_rust_figures() {
    let out = std::env::temp_dir().join(format!("pmo-c-host-{}", std::process::id()));
    compile_c(&repo().join("runtime/capi/tests/hosts/fig3.c"), &out);
    let stdout = run_host(Command::new(&out).arg(fig3()));
    check(&stdout);
    assert!(stdout.contains(&format!("version={}", env!("CARGO_PKG_VERSION"))));
}

#[test]
fn python_through_ctypes_sees_the_rust_figures() {
    let stdout = run_host(
        Command::new("python3")
            .arg(repo().join("runtime/capi/tests/hosts/fig3_ctypes.py"))
            .arg(lib_dir().join("libpmo.so"))
            .arg(fig3()),
    );
    check(&stdout);
}
