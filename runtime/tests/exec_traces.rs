//! Traces thinned as they are recorded (`ExecOptions::trace_buckets`, what
//! `pmo run` uses): a bounded number of samples whatever the run's length,
//! with every axis's peak following error and the executed rates of the
//! cycles kept, taken over consecutive cycles.

use pmo_runtime::exec::{ExecOptions, Outcome, simulate};
use pmo_runtime::sim::SimParams;
use pmo_runtime::sim::demo::{FIG3_START, fig3_header, trapezoid_program};

#[test]
fn a_thinned_trace_is_bounded_and_keeps_every_peak() {
    // 0.6 rad on joint 2 and −0.6 on joint 3: about a hundred cycles.
    let program = trapezoid_program(fig3_header(8), FIG3_START, [0.0, 0.6, -0.6], 0.5, 1.0);
    let every = simulate(&program, SimParams::default(), &ExecOptions::default()).unwrap();
    let options = ExecOptions {
        trace_buckets: Some(8),
        ..ExecOptions::default()
    };
    let thinned = simulate(&program, SimParams::default(), &options).unwrap();
    assert_eq!(thinned.outcome, Outcome::Completed);
    assert_eq!(thinned.axes, every.axes, "thinning changes no figure");

    let (t, all) = (&thinned.traces, &every.traces);
    assert!(all.error.len() > 100, "{}", all.error.len());
    // At most 8 buckets of (first, last, lowest and highest of 12 channels).
    assert!(
        t.error.len() <= 8 * 26 && t.error.len() < all.error.len(),
        "{}",
        t.error.len()
    );
    assert_eq!(
        (t.cycles.len(), t.joint_angles.len(), t.joint_rates.len()),
        (t.error.len(), t.error.len(), t.error.len())
    );
    assert!(t.cycles.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(t.cycles.first(), Some(&0));
    assert_eq!(t.cycles.last(), Some(&(all.error.len() as u64 - 1)));
    for (i, &k) in t.cycles.iter().enumerate() {
        assert_eq!(t.error[i], all.error[k as usize], "cycle {k}");
        assert_eq!(t.joint_angles[i], all.joint_angles[k as usize], "cycle {k}");
    }
    for axis in &every.axes {
        let a = usize::from(axis.axis - 1);
        let peak = t.error.iter().map(|e| e[a].unsigned_abs()).max();
        assert_eq!(peak, Some(axis.max_abs_error), "axis {}", axis.axis);
    }
    // The rates are differences of consecutive cycles, not of kept samples.
    let period = every.period_s;
    let k = t.cycles[t.cycles.len() / 2] as usize;
    let i = t.cycles.len() / 2;
    let q = &all.joint_angles;
    let v = (q[k][1] - q[k - 1][1]) / period;
    assert!(
        (t.joint_rates[i][0][1] - v).abs() < 1e-9,
        "{} {v}",
        t.joint_rates[i][0][1]
    );
}
