//! Hand-built pulse programs for tests and benches, before (and besides) the compiler.

use pmo_stdlib::program::{AxisHeader, Header, PulseProgram, TrajectorySample};

use crate::card::DDA_TICK_S;

/// The fig3 start pose, θ1–θ3 (rad): θ1 = 90° (plane x = −d2), θ2 = −130.93°, θ3 = 220.47°.
pub const FIG3_START: [f64; 3] = [
    std::f64::consts::FRAC_PI_2,
    -130.931_07 * std::f64::consts::PI / 180.0,
    220.473_768 * std::f64::consts::PI / 180.0,
];

/// The paper's card header: DDA word 29 (14.844 ms), axis 2 → joint 2 (gear 107.36, encoder 800),
/// axis 3 → joint 3 (gear 53.69, encoder 1000), both with `gain`.
pub fn fig3_header(gain: u8) -> Header {
    Header {
        card: "pcl832".into(),
        tick_s: DDA_TICK_S,
        requested_period_s: 15e-3,
        period_s: 29.0 * DDA_TICK_S,
        divisor: 29,
        max_pulses_per_cycle: 4095,
        axes: vec![
            AxisHeader {
                axis: 2,
                joint: 2,
                gear: 107.36,
                encoder: 800,
                sign: 1,
                gain,
            },
            AxisHeader {
                axis: 3,
                joint: 3,
                gear: 53.69,
                encoder: 1000,
                sign: 1,
                gain,
            },
        ],
        source_hash: None,
        robot: None,
    }
}

/// A synchronised trapezoid joint move from `start` by `delta` (rad, joints 1–3) under `vmax`
/// (rad/s) and `amax` (rad/s²), sampled every DDA period; pulses are differences of rounded
/// absolute counts (so they sum exactly).
pub fn trapezoid_program(
    header: Header,
    start: [f64; 3],
    delta: [f64; 3],
    vmax: f64,
    amax: f64,
) -> PulseProgram {
    let period = header.period_s;
    let dist = delta.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    // Profile of the largest displacement; the others scale with it.
    let (ta, tc) = if dist <= 0.0 {
        (0.0, 0.0)
    } else if dist * amax < vmax * vmax {
        ((dist / amax).sqrt(), 0.0)
    } else {
        (vmax / amax, dist / vmax - vmax / amax)
    };
    let v = amax * ta;
    let total = 2.0 * ta + tc;
    let s_of = |t: f64| -> f64 {
        if dist <= 0.0 {
            return 0.0;
        }
        let t = t.clamp(0.0, total);
        let s = if t < ta {
            0.5 * amax * t * t
        } else if t < ta + tc {
            0.5 * amax * ta * ta + v * (t - ta)
        } else {
            let r = total - t;
            dist - 0.5 * amax * r * r
        };
        s / dist
    };
    let cycles = (total / period).ceil().max(1.0) as u64;
    let mut program = PulseProgram::new(
        header.clone(),
        TrajectorySample {
            t: 0.0,
            q: start,
            lambda: None,
        },
    );
    let mut last_counts = [0i64; 3];
    for k in 1..=cycles {
        let t = k as f64 * period;
        let frac = if k == cycles { 1.0 } else { s_of(t) };
        let q: [f64; 3] = std::array::from_fn(|j| start[j] + delta[j] * frac);
        let mut pulses = [0i32; 3];
        for a in &header.axes {
            let j = usize::from(a.joint - 1);
            let i = usize::from(a.axis - 1);
            let counts = ((q[j] - start[j]) * a.pulses_per_rad()).round() as i64;
            pulses[i] = (counts - last_counts[i]) as i32;
            last_counts[i] = counts;
        }
        program.push_cycle(pulses);
        program
            .trajectory
            .push(TrajectorySample { t, q, lambda: None });
    }
    program
}

/// A constant-velocity program: `pulses` per cycle on every header axis for `cycles` cycles.
pub fn constant_pulses_program(
    header: Header,
    start: [f64; 3],
    pulses: i32,
    cycles: u64,
) -> PulseProgram {
    let mut program = PulseProgram::new(
        header.clone(),
        TrajectorySample {
            t: 0.0,
            q: start,
            lambda: None,
        },
    );
    let mut q = start;
    for k in 1..=cycles {
        let mut p = [0i32; 3];
        for a in &header.axes {
            p[usize::from(a.axis - 1)] = pulses;
            let j = usize::from(a.joint - 1);
            q[j] += f64::from(pulses) / a.pulses_per_rad();
        }
        program.push_cycle(p);
        program.trajectory.push(TrajectorySample {
            t: k as f64 * header.period_s,
            q,
            lambda: None,
        });
    }
    program
}
