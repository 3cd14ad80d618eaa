//! A move cut short where the arm really stopped: by a feed hold, or by a
//! fault that stopped the card.
//!
//! The compiler must stand where the arm stands, or the next move would
//! start from a place the arm never reached. The program keeps the cycles
//! that were sent, then the stop's own cycles; what was planned after them
//! is dropped, moves and setting changes included.

use super::MotionCompiler;
use crate::program::{PulseProgram, PulseTriple, TrajectorySample};

impl MotionCompiler {
    /// Keeps the first `sent` cycles, then appends `tail` (pulses with the
    /// planned angles at the end of each of its cycles) to the move in
    /// progress, and stands at the end. Moves and changes after the cut go.
    pub fn cut(&mut self, sent: u64, tail: &[(PulseTriple, [f64; 3])]) {
        let sent = sent.min(self.program.cycles());
        truncate_runs(&mut self.program, sent);
        self.program.trajectory.truncate(sent as usize + 1);
        self.program.changes.retain(|c| c.cycle <= sent);
        self.program
            .moves
            .retain(|m| m.start_cycle < sent || (m.start_cycle == sent && !tail.is_empty()));
        let period = self.clock.period;
        let mut t = self.program.end_time();
        let lambda = self.program.trajectory.last().and_then(|s| s.lambda);
        for (p, q) in tail {
            t += period;
            self.program.push_cycle(*p);
            self.program
                .trajectory
                .push(TrajectorySample { t, q: *q, lambda });
        }
        let end = self.program.cycles();
        let counts = self.program.net_pulses();
        let last_start = self.program.moves.last().map(|m| m.start_cycle);
        let mut net = [0i64; 3];
        for p in self
            .program
            .pulses()
            .skip(last_start.unwrap_or(end) as usize)
        {
            for a in 0..3 {
                net[a] += i64::from(p[a]);
            }
        }
        if let Some(m) = self.program.moves.last_mut()
            && m.start_cycle + m.cycles > sent
        {
            m.cycles = end - m.start_cycle;
            m.duration_s = m.cycles as f64 * period;
            m.cut_short = true;
            m.net_pulses = net;
        }
        self.encoder.set_counts(counts);
        if let Some(s) = self.program.trajectory.last() {
            self.q = s.q;
        }
    }
}

/// Drops every cycle from `keep` on.
fn truncate_runs(program: &mut PulseProgram, keep: u64) {
    let mut left = keep;
    let mut n = 0;
    for run in &mut program.runs {
        if left == 0 {
            break;
        }
        let take = u64::from(run.repeat).min(left);
        run.repeat = take as u32;
        left -= take;
        n += 1;
    }
    program.runs.truncate(n);
}
