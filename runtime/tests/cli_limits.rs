//! Limits through the real `pmo` binary: the sandbox's flags and its memory
//! budget (the binary counts its allocations), the card's limits agreeing
//! between `check` and `run`, the simulator's settings' ranges, and a run
//! that ends off target.

mod common;

use std::time::{Duration, Instant};

/// `script` in a file of its own.
fn script_file(script: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("pmo-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let n = SCRIPTS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let file = dir.join(format!("s{n}.pmo"));
    std::fs::write(&file, script).unwrap();
    file
}

fn pmo(args: &[&str], script: &str) -> (i32, String, String) {
    let file = script_file(script);
    common::run(
        common::pmo_command()
            .args(&args[..1])
            .arg(&file)
            .args(&args[1..]),
    )
}

static SCRIPTS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

const AXES: &str = "axis 2 { joint 2; gear 107.36; encoder 800; gain 8; }
    axis 3 { joint 3; gear 53.69; encoder 1000; gain 8; }";

fn card(settings: &str) -> String {
    format!("card pcl832 {{\n    {settings}\n    {AXES}\n}}\n")
}

#[test]
fn the_sandbox_flags_set_the_budget() {
    let (code, _, err) = pmo(
        &["check", "--max-operations", "1000"],
        "let n = 0; loop { n += 1; }",
    );
    assert_eq!(code, 1);
    assert!(
        err.contains("E0902") && err.contains("more than 1000 operations"),
        "{err}"
    );
    let t = Instant::now();
    let (code, _, err) = pmo(
        &["check", "--max-operations", "0", "--timeout", "0.5"],
        "loop {}",
    );
    assert_eq!(code, 1);
    assert!(
        err.contains("E0909") && err.contains("longer than 0.5 s"),
        "{err}"
    );
    assert!(t.elapsed() < Duration::from_secs(10));
    let (code, _, err) = pmo(&["check", "--timeout", "-1"], "");
    assert_eq!(code, 2, "{err}");
}

#[test]
fn memory_is_bounded_without_quadratic_walks() {
    for script in [
        "let a = [1]; loop { a += a; }",
        "let s = \"ab\"; loop { s += s; }",
        "let a = []; loop { a.push([1, 2, 3, 4, 5, 6, 7, 8]); }",
    ] {
        let (code, _, err) = pmo(
            &["check", "--max-memory", "16", "--max-operations", "0"],
            script,
        );
        assert_eq!(code, 1, "{script}");
        assert!(
            err.contains("E0908") && err.contains("16 MB"),
            "{script}: {err}"
        );
    }
    // 10⁵ pushes: linear now (it took 4 s when every push walked the array).
    let t = Instant::now();
    let (code, _, err) = pmo(
        &["check"],
        "let a = []; for i in 0..100000 { a.push(i); } let b = []; for i in 0..20000 { b.push([i, #{ x: [i] }]); }",
    );
    assert_eq!(code, 0, "{err}");
    assert!(t.elapsed() < Duration::from_secs(10), "{:?}", t.elapsed());
}

#[test]
fn what_check_accepts_the_card_runs() {
    // 3907 ticks is the driver's largest DDA word: check and run both take it.
    let longest = format!("{}wait 3 s;", card("dda 1999.896 ms;"));
    let (code, _, err) = pmo(&["check"], &longest);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = pmo(&["run", "--no-plots"], &longest);
    assert_eq!(code, 0, "{out}{err}");
    for (setting, code_) in [
        ("dda 2000.5 ms;", "E0805"),
        ("dda 30 s;", "E0805"),
        ("base 0xFFF0;", "E0805"),
        ("base 0x250;", "E0805"),
        ("base 0x10;", "E0805"),
    ] {
        let (code, _, err) = pmo(&["check"], &format!("{}wait 1 s;", card(setting)));
        assert_eq!(code, 1, "{setting}");
        assert!(err.contains(code_), "{setting}: {err}");
    }
    let (code, _, err) = pmo(&["run", "--base", "0xFFF0", "--no-plots"], "wait 1 s;");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a PCL-832 base address"), "{err}");
}

#[test]
fn every_simulator_setting_has_a_range() {
    for setting in [
        "substep_hz 1e12 Hz;",
        "substep_hz 1 Hz;",
        "dynamics_every 0;",
        "dynamics_every 2.5;",
        "dac_bits 64;",
        "dac_bits 0;",
        "gain_divisor 1e300;",
        "offset_codes 1e9;",
        "fv_filter_s 1e-12 s;",
        "fv_full_scale_hz 1e300 Hz;",
        "friction_smoothing 0;",
        "axis 2 { peak_current 0.001; }",
        "axis 2 { bus_voltage 1e9; }",
        "axis 3 { velocity_integral_s 0 s; }",
        "axis 3 { armature_resistance -1; }",
    ] {
        let (code, _, err) = pmo(&["check"], &format!("{}wait 1 s;", card(setting)));
        assert_eq!(code, 1, "{setting}: {err}");
        assert!(
            err.contains("E0309") || err.contains("E0906") || err.contains("E0805"),
            "{setting}: {err}"
        );
        assert!(
            !err.contains("invalid type") && !err.contains("overflow"),
            "{setting}: {err}"
        );
    }
}

#[test]
fn a_run_that_ends_off_target_is_a_fault() {
    // Gain 0: the card drives nothing, the arm stays where it was.
    let script = "card pcl832 {
    axis 2 { joint 2; gear 107.36; encoder 800; gain 0; }
    axis 3 { joint 3; gear 53.69; encoder 1000; gain 0; }
}
goto (433 mm, 440 mm);";
    let (code, out, err) = pmo(&["run", "--no-plots"], script);
    assert_eq!(code, 3, "{out}{err}");
    assert!(
        out.contains("off target") && out.contains("--position-tolerance"),
        "{out}"
    );
    let (code, out, err) = pmo(
        &["run", "--no-plots", "--position-tolerance", "2000"],
        script,
    );
    assert_eq!(code, 0, "{out}{err}");
    let (code, _, _) = pmo(&["run", "--position-tolerance", "5000"], script);
    assert_eq!(code, 2);
}

/// A zigzag of `legs` 400 mm lines at `resolution`, moved along with `profile`.
fn zigzag(legs: usize, resolution: &str, extra: &str) -> String {
    format!(
        "robot puma560 {{ resolution {resolution}; joint 2 {{ amax 1 rad/s^2; }} joint 3 {{ amax 1 rad/s^2; }} }}
path p {{
    from (350 mm, 100 mm);
    for i in 0..{legs} {{ line to (if i % 2 == 0 {{ 750 mm }} else {{ 350 mm }}, 100 mm + (i + 1) * 1 mm); }}
}}
goto p.start;
move p time_optimal{extra};
"
    )
}

/// Peak resident memory of `pmo check` on `script` with `args`, MB, and its
/// exit code and standard error.
// The child is reaped by `wait4`, which alone gives its peak memory.
#[allow(clippy::zombie_processes)]
fn peak_of_check(args: &[&str], script: &str) -> (f64, i32, String) {
    use std::io::Read;
    let file = script_file(script);
    let mut child = common::pmo_command()
        .arg("check")
        .args(args)
        .arg(&file)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let mut status = 0;
    // SAFETY: plain FFI call with valid pointers to locals, on our own child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = child.id() as libc::pid_t;
    assert_eq!(unsafe { libc::wait4(pid, &mut status, 0, &mut usage) }, pid);
    let code = if libc::WIFEXITED(status) {
        libc::WEXITSTATUS(status)
    } else {
        -1
    };
    (usage.ru_maxrss as f64 / 1024.0, code, err)
}

#[test]
fn a_move_is_refused_before_it_outgrows_the_memory_limit() {
    // 10⁷ samples (25 legs of 400 mm at 1 µm) would hold 640 MB while
    // planned; the 256 MB limit used to be checked only after the move.
    for extra in ["", " blend 0.5 mm"] {
        let (peak, code, err) = peak_of_check(&[], &zigzag(25, "0.001 mm", extra));
        assert_eq!(code, 1, "{extra}: {err}");
        assert!(
            err.contains("E0709") && err.contains("more than the limit of 256 MB"),
            "{extra}: {err}"
        );
        assert!(peak < 100.0, "{extra}: {peak} MB before the refusal");
    }
    // The budget follows `--max-memory`: 4·10⁴ samples need about 2.5 MB.
    let small = zigzag(10, "0.1 mm", "");
    let (code, _, err) = pmo(&["check", "--max-memory", "1"], &small);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("E0709") && err.contains("1 MB"), "{err}");
    let (code, _, err) = pmo(&["check", "--max-memory", "8"], &small);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn an_embedding_host_gets_the_same_memory_bound() {
    use pmo_runtime::compile::{CompileOptions, compile};
    use pmo_runtime::engine::Limits;
    let options = CompileOptions {
        limits: Some(Limits {
            max_memory: 1 << 20,
            ..Limits::default()
        }),
        ..CompileOptions::default()
    };
    let err = compile(&zigzag(10, "0.1 mm", ""), &options).unwrap_err();
    assert!(format!("{err:?}").contains("E0709"), "{err:?}");
}
