//! Ctrl-C in `pmo run`: the first one holds the motion along its path, and
//! the run reports where the arm stopped.

mod common;

use std::io::Read;
use std::time::{Duration, Instant};

const SLOW: &str = r#"
robot puma560 {
    plane x = -149.09 mm;
    elbow up;
    joint 2 { vmax 0.5 rad/s; amax 1 rad/s^2; }
    joint 3 { vmax 0.5 rad/s; amax 1 rad/s^2; }
}
path out { from (150 mm, 350 mm); line to (450 mm, 350 mm); }
path back { from (450 mm, 350 mm); line to (150 mm, 350 mm); }
goto out.start;
for i in 0..30 {
    move out speed 10 mm/s;
    move back speed 10 mm/s;
}
"#;

#[test]
fn sigint_holds_the_motion_and_reports_where_it_stopped() {
    let dir = std::env::temp_dir().join(format!("pmo-stop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let script = dir.join("slow.pmo");
    std::fs::write(&script, SLOW).unwrap();
    let mut child = common::pmo_command()
        .args(["run", "--no-plots", "--json"])
        .arg(&script)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Once `pmo` catches SIGINT, which it starts to just before executing,
    // and a little more: well inside the slow moves (30 minutes of motion,
    // 2 s to simulate in a release build). A fixed wait from the start
    // landed before execution in a debug build, whose compile is slower,
    // or after the end of the run in a release one.
    wait_until_it_catches_sigint(child.id());
    std::thread::sleep(Duration::from_millis(100));
    // SAFETY: sending SIGINT to the child we spawned.
    unsafe {
        libc::kill(child.id() as i32, libc::SIGINT);
    }
    let started = Instant::now();
    // Read before waiting: the report of 60 moves is more than a pipe holds.
    let mut out = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    let status = child.wait().unwrap();
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "the hold did not end the run"
    );
    let json: serde_json::Value =
        serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"));
    let execution = &json["execution"];
    assert_eq!(execution["outcome"], "held", "{execution}");
    let hold = &execution["hold"];
    // At 10 mm/s a joint turns about 0.025 rad/s: more than 1 rad/s² can stop in one cycle.
    assert!(hold["cycles"].as_u64().unwrap() > 0, "{hold}");
    assert!(
        execution["cycles_run"].as_u64().unwrap() < 40_000,
        "{execution}"
    );
    assert!(hold["end_q"].is_array(), "{hold}");
    assert_eq!(hold["excess"], 0.0);
    assert_eq!(execution["card_left_safe"], true);
    // Held is not completed: exit 3, as for a fault.
    assert_eq!(status.code(), Some(3));
}

/// Waits until process `pid` has a handler for SIGINT (Linux: bit 2 of the
/// `SigCgt` mask in its /proc status).
fn wait_until_it_catches_sigint(pid: u32) {
    let started = Instant::now();
    loop {
        let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
        let caught = status
            .lines()
            .find_map(|l| l.strip_prefix("SigCgt:"))
            .and_then(|mask| u64::from_str_radix(mask.trim(), 16).ok());
        if caught.is_some_and(|mask| mask & (1 << (libc::SIGINT - 1)) != 0) {
            return;
        }
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "pmo never started to execute"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}
