//! The planned trajectory of a program stored without one, recovered from
//! its pulses: the angles the card is commanded to at the end of every cycle
//! are the start plus the pulses sent so far over pulses per radian (eq. 29),
//! within half a pulse of the plan; the times follow the DDA periods.

use super::{AXES, PulseProgram, TrajectorySample};

impl PulseProgram {
    /// The trajectory the pulses command from `start`: one sample at cycle 0
    /// and one at the end of every cycle. Arc lengths are not in the pulses:
    /// `lambda` is `None` throughout (the path-speed plot is then left out).
    /// A joint that no card axis drives stays where it started.
    pub fn planned_from_pulses(&self, start: TrajectorySample) -> Vec<TrajectorySample> {
        // Per card axis: the joint (0-based) it drives and its pulses per radian.
        let drives: Vec<(usize, usize, f64)> = self
            .header
            .axes
            .iter()
            .filter(|a| (1..=AXES as u8).contains(&a.axis) && (1..=3).contains(&a.joint))
            .map(|a| {
                (
                    usize::from(a.axis - 1),
                    usize::from(a.joint - 1),
                    a.pulses_per_rad(),
                )
            })
            .filter(|&(_, _, per_rad)| per_rad != 0.0 && per_rad.is_finite())
            .collect();
        let cycles = usize::try_from(self.cycles()).unwrap_or(usize::MAX);
        let mut out = Vec::with_capacity(cycles.saturating_add(1));
        out.push(TrajectorySample {
            lambda: None,
            ..start
        });
        let mut sent = [0i64; AXES];
        let mut changes = self.changes.iter().peekable();
        let mut period = self.header.period_s;
        let mut t = start.t;
        for (cycle, pulses) in self.pulses().enumerate() {
            while let Some(c) = changes.next_if(|c| c.cycle <= cycle as u64) {
                if let super::Setting::Dda { period_s, .. } = c.setting {
                    period = period_s;
                }
            }
            t += period;
            let mut q = start.q;
            for &(axis, joint, per_rad) in &drives {
                sent[axis] += i64::from(pulses[axis]);
                q[joint] = start.q[joint] + sent[axis] as f64 / per_rad;
            }
            out.push(TrajectorySample { t, q, lambda: None });
        }
        out
    }
}
