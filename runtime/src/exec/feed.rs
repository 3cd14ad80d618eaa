//! The pulses the executor latches, cycle by cycle: the program's range, a
//! hold that replaces its rest, then the settling cycles.

use pmo_stdlib::hold::Hold;
use pmo_stdlib::program::{PulseProgram, PulseTriple};

/// Where a latched cycle came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Program cycle (0-based over the whole program).
    Program(u64),
    /// Cycle of a feed hold, counted from its start.
    Hold(u64),
    Settle,
}

/// A cycle source over a program range, RLE-expanded lazily.
pub struct Feed<'p> {
    planned: Box<dyn Iterator<Item = PulseTriple> + 'p>,
    /// The next program cycle `planned` yields, and the end of the range.
    next: u64,
    end: u64,
    hold: Option<(std::vec::IntoIter<PulseTriple>, u64)>,
    settle: u32,
}

impl<'p> Feed<'p> {
    pub fn new(program: &'p PulseProgram, range: std::ops::Range<u64>, settle: u32) -> Self {
        let skip = usize::try_from(range.start).unwrap_or(usize::MAX);
        Feed {
            planned: Box::new(program.pulses().skip(skip)),
            next: range.start,
            end: range.end.min(program.cycles()).max(range.start),
            hold: None,
            settle,
        }
    }

    /// The phase of the cycle [`Feed::next`] yields next, if any.
    pub fn peek(&self) -> Option<Phase> {
        if let Some((h, k)) = &self.hold {
            if h.len() > 0 {
                return Some(Phase::Hold(*k));
            }
        } else if self.next < self.end {
            return Some(Phase::Program(self.next));
        }
        (self.settle > 0).then_some(Phase::Settle)
    }

    /// The next program cycle (where a hold would start).
    pub fn next_program_cycle(&self) -> Option<u64> {
        (self.hold.is_none() && self.next < self.end).then_some(self.next)
    }

    /// Replaces the rest of the program range with `hold`.
    pub fn hold(&mut self, hold: Hold) {
        self.hold = Some((hold.pulses.into_iter(), 0));
    }

    pub fn next(&mut self) -> Option<(PulseTriple, Phase)> {
        let phase = self.peek()?;
        let pulses = match phase {
            Phase::Hold(_) => {
                let (h, k) = self.hold.as_mut()?;
                *k += 1;
                h.next()?
            }
            Phase::Program(_) => {
                self.next += 1;
                self.planned.next()?
            }
            Phase::Settle => {
                self.settle -= 1;
                [0; pmo_stdlib::program::AXES]
            }
        };
        Some((pulses, phase))
    }
}
