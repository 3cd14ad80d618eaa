//! `pmo latency` and the real-time flags: a short test on the emulated card, and clear usage
//! errors for bad values (exit 2). No timing figure is asserted here (benchmark scripts do that:
//! runtime/scripts/latency_compare.sh).

mod common;

fn pmo(args: &[&str]) -> (i32, String, String) {
    common::run(common::pmo_command().args(args))
}

#[test]
fn a_short_latency_test_reports_histograms_and_a_verdict() {
    let dir = std::env::temp_dir().join(format!("pmo-latency-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plot = dir.join("latency.svg");
    let (code, out, err) = pmo(&[
        "latency",
        "--dda",
        "5ms",
        "--duration",
        "0.3",
        "--json",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(code == 0 || code == 3, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["divisor"], 10);
    assert_eq!(v["source"], "interrupt");
    let l = &v["execution"]["lateness"];
    assert_eq!(l["source"], "interrupt");
    for h in ["wake", "slack"] {
        for field in ["p50_s", "p99_s", "p999_s", "max_s", "count", "bins"] {
            assert!(!l[h][field].is_null(), "{h}.{field} in {l}");
        }
    }
    assert!(v["verdict"].is_string());
    assert!(v["execution"].get("traces").is_none());
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.contains("wake-up lateness"), "the plot's caption");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_text_report_has_the_percentiles_and_the_verdict() {
    let (code, out, err) = pmo(&[
        "latency",
        "--dda",
        "5ms",
        "--duration",
        "0.2",
        "--source",
        "pc-clock",
    ]);
    assert!(code == 0 || code == 3, "{err}");
    for line in ["timing", "wake-up", "p99.9", "slack", "missed", "verdict"] {
        assert!(out.contains(line), "{line} in\n{out}");
    }
}

#[test]
fn bad_values_are_usage_errors_that_say_why() {
    for (args, says) in [
        (vec!["latency", "--dda", "fast"], "not a DDA period"),
        (vec!["latency", "--dda", "5s"], "DDA"),
        (vec!["latency", "--duration=-3"], "not a duration"),
        (vec!["latency", "--rt-priority", "100"], "100"),
        (vec!["latency", "--cpu", "4096"], "not a CPU"),
    ] {
        let (code, _, err) = pmo(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn bad_card_flags_of_run_are_usage_errors() {
    let fig3 = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/fig3.pmo");
    for (flag, value, says) in [
        ("--cycle-source", "/dev/tty", "neither a UIO device"),
        ("--port-io", "mmap", "mmap"),
        ("--clock-tolerance", "0", "not a drift"),
    ] {
        let (code, _, err) = pmo(&["run", fig3, "--card", "pcl832", flag, value]);
        assert_eq!(code, 2, "{flag} {value}: {err}");
        assert!(err.contains(says), "{flag} {value}: {err}");
    }
}

#[test]
fn the_real_card_without_its_ports_says_what_to_do() {
    // Without a PCL-832 the run must stop before anything moves, saying why. A machine set up
    // for the card would move the arm: not in a test.
    let name = std::fs::read_to_string("/sys/class/uio/uio0/name").unwrap_or_default();
    if name.trim() == "pcl832" {
        println!("skipped: this machine has a PCL-832 at /dev/uio0");
        return;
    }
    let fig3 = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/fig3.pmo");
    let (code, _, err) = pmo(&["run", fig3, "--card", "pcl832", "--no-plots"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("ioperm") || err.contains("uio") || err.contains("/dev/port"),
        "{err}"
    );
}
