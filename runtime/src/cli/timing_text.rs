//! The real-time figures as the summary prints them (`pmo run --card pcl832`, `pmo latency`).

use crate::exec::{LatencyHistogram, Lateness, TimingSource};

/// The timing lines of a real-time run, each starting with a 13-column label.
pub(crate) fn lateness_text(l: &Lateness) -> String {
    let mut s = String::new();
    let source = match l.source {
        TimingSource::Interrupt => "the card's DDA interrupt",
        TimingSource::PcClock => "PC-clock deadlines",
        TimingSource::None => "nothing (no cycle timed)",
    };
    let rt = &l.realtime;
    let mut setup = vec![match rt.priority {
        Some(p) => format!("SCHED_FIFO {p}"),
        None => "default scheduling".into(),
    }];
    if rt.memory_locked {
        setup.push("memory locked".into());
    }
    if rt.idle_states_limited {
        setup.push("no deep idle states".into());
    }
    if let Some(cpu) = rt.cpu {
        setup.push(format!("on CPU {cpu}"));
    }
    s.push_str(&format!(
        "timing       {} cycles on {source}, {}\n",
        l.cycles,
        setup.join(", ")
    ));
    s.push_str(&format!("wake-up      {}\n", histogram_text(&l.wake)));
    s.push_str(&format!(
        "slack        {}, min {}\n",
        histogram_text(&l.slack),
        duration_text(l.min_margin_s)
    ));
    s.push_str(&format!("missed       {} cycles\n", l.late_count));
    match (l.drift_ppm, l.drift_s, l.drift_budget_s) {
        (Some(ppm), Some(d), _) => s.push_str(&format!(
            "drift        card against PC clock {ppm:+.1} ppm, {:+.3} ms over the run\n",
            d * 1e3
        )),
        (_, _, Some(budget)) => s.push_str(&format!(
            "drift        not measurable on the PC clock; {} of drift would be absorbed\n",
            duration_text(budget)
        )),
        _ => {}
    }
    for w in &rt.warnings {
        s.push_str(&format!("warning      {w}\n"));
    }
    s
}

fn histogram_text(h: &LatencyHistogram) -> String {
    format!(
        "p50 {}  p99 {}  p99.9 {}  max {}",
        duration_text(h.p50_s),
        duration_text(h.p99_s),
        duration_text(h.p999_s),
        duration_text(h.max_s)
    )
}

/// A duration in µs below 10 ms, in ms above.
pub(crate) fn duration_text(s: f64) -> String {
    if s.abs() < 10e-3 {
        format!("{:.1} µs", s * 1e6)
    } else {
        format!("{:.3} ms", s * 1e3)
    }
}
