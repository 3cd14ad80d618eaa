//! The adversarial corpus: inputs an attacker or a careless user would try,
//! each run through the real `pmo` binary under a wall-clock timeout and an
//! address-space limit, with its expected outcome in header comments (see
//! `tests/adversarial/README.md`). Stored files live in
//! `tests/adversarial/`; inputs too big to store (deep nesting, 70 000
//! columns or lines, 10⁵ bad characters) are generated here into a temp dir.
//!
//! A run passes when the exit code is the expected one (never a signal or
//! an abort), nothing panicked, the expected code is among the diagnostics,
//! and every diagnostic is located.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// What a file's header asks for.
#[derive(Debug)]
struct Case {
    /// `ok`, `error CODE` (exit 1) or `fault CODE` (exit 3, `run`).
    exit: i32,
    code: Option<String>,
    /// `LINE:COL` of the first diagnostic with `code`.
    at: Option<(u64, u64)>,
    command: String,
    timeout: Duration,
    memory_bytes: u64,
}

fn header(source: &str) -> Result<Case, String> {
    let mut case = Case {
        exit: -1,
        code: None,
        at: None,
        command: "check".into(),
        timeout: Duration::from_secs(10),
        memory_bytes: 1 << 30,
    };
    for line in source.trim_start_matches('\u{feff}').lines() {
        let Some(rest) = line.strip_prefix("// ") else {
            break;
        };
        let Some((key, value)) = rest.split_once(':') else {
            continue;
        };
        let value = value.trim();
        match key {
            "expect" => {
                let mut words = value.split_whitespace();
                case.exit = match words.next() {
                    Some("ok") => 0,
                    Some("error") => 1,
                    Some("fault") => 3,
                    other => return Err(format!("unknown expectation {other:?}")),
                };
                case.code = words.next().map(String::from);
            }
            "command" => case.command = value.to_string(),
            "at" => {
                let (l, c) = value.split_once(':').ok_or("at: LINE:COL")?;
                case.at = Some((
                    l.parse().map_err(|_| "at: line")?,
                    c.parse().map_err(|_| "at: col")?,
                ));
            }
            "limits" => {
                for limit in value.split(',').map(str::trim) {
                    let (n, unit) = limit.split_once(' ').ok_or("limits: `5 s, 512 MB`")?;
                    let n: f64 = n.parse().map_err(|_| format!("limits: {n}"))?;
                    match unit {
                        "s" => case.timeout = Duration::from_secs_f64(n),
                        "MB" => case.memory_bytes = (n * 1048576.0) as u64,
                        "GB" => case.memory_bytes = (n * 1073741824.0) as u64,
                        _ => return Err(format!("limits: unknown unit {unit}")),
                    }
                }
            }
            _ => {}
        }
    }
    if case.exit < 0 {
        return Err("no `// expect:` line".into());
    }
    Ok(case)
}

/// The `pmo` binary of this build profile, built if needed (the binary of
/// another crate is not built for this one's tests by itself).
fn pmo() -> PathBuf {
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            let exe = std::env::current_exe().unwrap();
            let profile_dir = exe.parent().unwrap().parent().unwrap().to_path_buf();
            let profile = profile_dir.file_name().unwrap().to_string_lossy();
            let profile = if profile == "debug" {
                "dev".into()
            } else {
                profile
            };
            let status = Command::new(env!("CARGO"))
                .args(["build", "--quiet", "-p", "pmo-runtime", "--bin", "pmo"])
                .args(["--profile", &profile])
                .arg("--target-dir")
                .arg(profile_dir.parent().unwrap())
                .current_dir(pmo_tests::root())
                .status()
                .expect("cargo runs");
            assert!(status.success(), "building pmo failed");
            profile_dir.join("pmo")
        })
        .clone()
}

/// The result of one run.
struct Run {
    status: Option<i32>,
    stdout: String,
    stderr: String,
    elapsed: Duration,
}

/// Runs `pmo ARGS` under the address-space limit, killed at the timeout.
fn run(args: &[&str], case: &Case, dir: &Path) -> Result<Run, String> {
    let pmo = pmo();
    let mut cmd = if Path::new("/usr/bin/prlimit").exists() {
        let mut c = Command::new("/usr/bin/prlimit");
        c.arg(format!("--as={}", case.memory_bytes))
            .arg("--")
            .arg(&pmo);
        c
    } else {
        // POSIX sh's ulimit takes KiB
        let mut c = Command::new("sh");
        c.arg("-c")
            .arg(format!(
                "ulimit -v {} && exec \"$0\" \"$@\"",
                case.memory_bytes / 1024
            ))
            .arg(&pmo);
        c
    };
    // The script's own time limit is the case's wall clock: a case that
    // expects the operation limit (E0902) must not lose a race with the
    // default 10 s (E0909) on a slow machine's debug build; a hang is still
    // killed at the wall clock.
    let mut child = cmd
        .arg("--timeout")
        .arg(case.timeout.as_secs_f64().to_string())
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start pmo: {e}"))?;
    let (mut out, mut err) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let out_reader = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = out.read_to_end(&mut s);
        s
    });
    let err_reader = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = err.read_to_end(&mut s);
        s
    });
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            break s;
        }
        if start.elapsed() > case.timeout {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("timed out after {:?}", case.timeout));
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let elapsed = start.elapsed();
    let text = |b: Vec<u8>| String::from_utf8_lossy(&b).into_owned();
    Ok(Run {
        status: status.code(),
        stdout: text(out_reader.join().unwrap()),
        stderr: text(err_reader.join().unwrap()),
        elapsed,
    })
}

/// Failures of one run against its case (empty: it passed).
fn judge(run: &Run, case: &Case, what: &str) -> Vec<String> {
    let mut fails = Vec::new();
    match run.status {
        None => fails.push(format!("{what}: killed by a signal")),
        Some(c) if c != case.exit => fails.push(format!(
            "{what}: exit {c}, expected {}\n{}",
            case.exit,
            tail(&run.stderr)
        )),
        _ => {}
    }
    for sign in [
        "panicked",
        "E0999",
        "overflowed its stack",
        "memory allocation",
    ] {
        if run.stderr.contains(sign) || run.stdout.contains(sign) {
            fails.push(format!("{what}: {sign}\n{}", tail(&run.stderr)));
        }
    }
    if run.elapsed > case.timeout {
        fails.push(format!("{what}: took {:?}", run.elapsed));
    }
    fails
}

fn tail(text: &str) -> String {
    let start = text.len().saturating_sub(1500);
    let start = (start..text.len())
        .find(|&i| text.is_char_boundary(i))
        .unwrap_or(0);
    text[start..].to_string()
}

/// `--json` diagnostics: every one located and coded, none naming generated
/// code or printing a 300-digit number; the expected code among them.
fn judge_json(stdout: &str, source: &str, case: &Case, name: &str) -> Vec<String> {
    let diags: Vec<serde_json::Value> = match serde_json::from_str(stdout) {
        Ok(v) => v,
        Err(e) => return vec![format!("{name}: --json output is not JSON ({e})")],
    };
    let mut fails = Vec::new();
    for d in &diags {
        let located = d["line"].as_u64().is_some_and(|l| l >= 1)
            && d["column"].as_u64().is_some_and(|c| c >= 1)
            && d["span"]["start"].is_u64();
        if !located {
            fails.push(format!("{name}: a diagnostic without a location: {d}"));
        }
        if d["code"].as_str().is_none_or(|c| !c.starts_with('E')) {
            fails.push(format!("{name}: a diagnostic without a code: {d}"));
        }
        for text in [&d["message"], &d["help"]]
            .iter()
            .filter_map(|t| t.as_str())
        {
            if text.contains("__") && !source.contains("__") {
                fails.push(format!("{name}: a message names generated code: {text}"));
            }
            let longest_number = text
                .split(|c: char| !c.is_ascii_digit())
                .map(str::len)
                .max();
            if longest_number > Some(20) {
                fails.push(format!("{name}: a message with a 20-digit number: {text}"));
            }
        }
    }
    if let Some(code) = &case.code {
        match diags.iter().find(|d| d["code"] == code.as_str()) {
            None => fails.push(format!("{name}: no {code} in {stdout}")),
            Some(d) => {
                if let Some((line, col)) = case.at {
                    let got = (d["line"].as_u64(), d["column"].as_u64());
                    if got != (Some(line), Some(col)) {
                        fails.push(format!("{name}: {code} at {got:?}, expected {line}:{col}"));
                    }
                }
            }
        }
    }
    fails
}

/// Runs one corpus file: `check` twice (`--json` for the data, plain for
/// the renderer), or `compile`/`run` once.
fn run_case(path: &Path, dir: &Path) -> Vec<String> {
    let name = path.file_name().unwrap().to_string_lossy().to_string();
    let source = String::from_utf8_lossy(&std::fs::read(path).unwrap()).into_owned();
    let case = match header(&source) {
        Ok(c) => c,
        Err(e) => return vec![format!("{name}: bad header: {e}")],
    };
    let file = path.to_str().unwrap();
    let runs: Vec<(Vec<&str>, bool)> = match case.command.as_str() {
        "check" => vec![
            (vec!["check", "--json", file], true),
            (vec!["check", file], false),
        ],
        "compile" => vec![(vec!["compile", file, "-o", "out.json"], false)],
        "run" => vec![(vec!["run", file, "--no-plots"], false)],
        other => return vec![format!("{name}: unknown command {other}")],
    };
    let mut fails = Vec::new();
    let program = dir.join("out.json");
    for (args, json) in runs {
        let what = format!("{name} ({})", args[..args.len() - 1].join(" "));
        let _ = std::fs::remove_file(&program);
        let result = run(&args, &case, dir);
        if case.command == "compile" && case.exit == 0 && !program.exists() {
            fails.push(format!("{what}: wrote no program"));
        }
        match result {
            Err(e) => fails.push(format!("{what}: {e}")),
            Ok(r) => {
                fails.extend(judge(&r, &case, &what));
                if json {
                    fails.extend(judge_json(&r.stdout, &source, &case, &what));
                } else if let Some(code) = &case.code
                    && !r.stderr.contains(code.as_str())
                {
                    fails.push(format!("{what}: no {code} in\n{}", tail(&r.stderr)));
                }
            }
        }
    }
    fails
}

/// Inputs too big to store, with their headers.
fn generated() -> Vec<(String, String)> {
    let mut cases = Vec::new();
    let nestings = [
        ("braces", "{", "}"),
        ("parens", "let a = (", ");"),
        ("brackets", "let a = [", "];"),
        ("maps", "let a = #{b: ", "};"),
        ("points", "let a = (1 mm, ", ");"),
        ("calls", "let a = f(", ");"),
        ("paths", "path p { from (1 mm, 2 mm); ", "}"),
        ("fn_bodies", "fn f() { ", "}"),
        ("closures", "let c = |x| { ", "};"),
        ("settings", "card pcl832 { dda { ", "} }"),
        ("speed_laws", "line to (1 mm, 2 mm) speed |s| (", ");"),
    ];
    for (name, open, close) in nestings {
        cases.push((
            format!("deep_{name}.pmo"),
            format!(
                "// expect: error E0214\n{}1{}\n",
                open.repeat(10_000),
                close.repeat(10_000)
            ),
        ));
    }
    let pad = " ".repeat(70_000);
    cases.push((
        "throw_past_column_65535.pmo".into(),
        format!("// expect: error E0901\n// at: 3:70012\nlet a = 1;{pad} throw \"boom\";\n"),
    ));
    cases.push((
        "syntax_error_past_column_65535.pmo".into(),
        format!(
            "// expect: error E0901\n// at: 3:140033\nlet a = 1;{pad}let b = 2;{pad}let c = a + ;\n"
        ),
    ));
    cases.push((
        "warning_past_column_65535.pmo".into(),
        format!("// expect: ok E0305\nrobot puma560 {{ elbow up;{pad}elbow up; }}\n"),
    ));
    cases.push((
        "compile_with_warning_past_column_65535.pmo".into(),
        format!("// expect: ok E0305\n// command: compile\nrobot puma560 {{ elbow up;{pad}elbow up; }}\n"),
    ));
    let lines = "\n".repeat(70_000);
    cases.push((
        "throw_past_line_65535.pmo".into(),
        format!("// expect: error E0901\n// at: 70003:1\n{lines}throw \"x\";\n"),
    ));
    let statements = "let a = 1;\n".repeat(70_000);
    cases.push((
        "syntax_error_past_line_65535.pmo".into(),
        format!("// expect: error E0901\n// at: 70003:13\n{statements}let x = a + ;\n"),
    ));
    cases.push((
        "undefined_name_past_line_65535.pmo".into(),
        format!("// expect: error E0404\n// at: 70003:9\n{statements}let x = nowhere;\n"),
    ));
    cases.push((
        "bad_characters_100k_lines.pmo".into(),
        format!(
            "// expect: error E0215\n// limits: 10 s\n{}",
            "¤\n".repeat(100_000)
        ),
    ));
    cases.push((
        "bad_characters_one_line.pmo".into(),
        format!("// expect: error E0215\n{}\n", "¤".repeat(100_000)),
    ));
    cases
}

#[test]
fn adversarial_corpus() {
    let stored = pmo_tests::pmo_files("tests/adversarial");
    assert!(stored.len() >= 10, "only {} stored inputs", stored.len());
    let dir = std::env::temp_dir().join(format!("pmo-adversarial-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut paths = stored;
    for (name, text) in generated() {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        paths.push(path);
    }
    let fails: Vec<String> = paths.iter().flat_map(|p| run_case(p, &dir)).collect();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(fails.is_empty(), "{}", fails.join("\n\n"));
}

#[test]
fn headers_are_read() {
    let c = header("// expect: error E0214\n// command: run\n// limits: 5 s, 512 MB\nx").unwrap();
    assert_eq!((c.exit, c.code.as_deref()), (1, Some("E0214")));
    assert_eq!(c.command, "run");
    assert_eq!(c.timeout, Duration::from_secs(5));
    assert_eq!(c.memory_bytes, 512 << 20);
    assert_eq!(header("// expect: ok\n").unwrap().exit, 0);
    assert!(header("let a = 1;").is_err());
}
