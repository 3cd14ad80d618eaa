//! Settings that change between moves: a later `card` or `robot` block (or an
//! assignment) after motion began.
//!
//! What the card executes — a gain, the DDA period — and what a reader of the
//! program must know — the joint limits the next moves were planned with — is
//! recorded as a [`SettingChange`] at the first cycle it applies to; what only
//! steers planning (configuration choices, the sampling resolution) is simply
//! used from the next move on. What fixes how joint angles become pulses (an
//! axis's joint, gear, encoder or sign), the robot's geometry and where it
//! started cannot change: the pulses already sent were counted with them.

use super::{CardSetup, MotionCompiler};
use crate::dda::DdaClock;
use crate::error::Located;
use crate::program::{Setting, SettingChange};
use crate::robot::Robot;

/// A setting that cannot change once motion began, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what} cannot change after the first motion: {why}")]
pub struct FixedSetting {
    /// The setting, e.g. "the gear ratio of axis 2".
    pub what: String,
    pub why: &'static str,
}

/// Why an axis setting is fixed.
pub const COUNTS_PULSES: &str = "the pulses already sent were counted with it";
/// Why the robot's geometry and home are fixed.
pub const FIXES_POSE: &str = "the robot's pose so far was computed with it";

impl FixedSetting {
    fn new(what: impl Into<String>, why: &'static str) -> Self {
        FixedSetting {
            what: what.into(),
            why,
        }
    }
}

/// The first difference between `old` and `new` that may not change after
/// motion began, if any.
pub fn fixed_difference(
    old_robot: &Robot,
    new_robot: &Robot,
    old_card: &CardSetup,
    new_card: &CardSetup,
) -> Option<FixedSetting> {
    if old_robot.kinematics != new_robot.kinematics {
        return Some(FixedSetting::new("the robot's geometry", FIXES_POSE));
    }
    if old_robot.home != new_robot.home {
        return Some(FixedSetting::new("the robot's home", FIXES_POSE));
    }
    if old_card.model != new_card.model || old_card.tick != new_card.tick {
        return Some(FixedSetting::new("the card", COUNTS_PULSES));
    }
    if old_card.axes.len() != new_card.axes.len() {
        return Some(FixedSetting::new("the card's axes", COUNTS_PULSES));
    }
    for (a, b) in old_card.axes.iter().zip(&new_card.axes) {
        let what = |w: &str| format!("the {w} of axis {}", a.axis);
        if a.axis != b.axis || a.joint != b.joint {
            return Some(FixedSetting::new(what("joint"), COUNTS_PULSES));
        }
        if a.gear != b.gear {
            return Some(FixedSetting::new(what("gear ratio"), COUNTS_PULSES));
        }
        if a.encoder != b.encoder {
            return Some(FixedSetting::new(what("encoder"), COUNTS_PULSES));
        }
        if a.sign != b.sign {
            return Some(FixedSetting::new(what("direction (invert)"), COUNTS_PULSES));
        }
    }
    None
}

impl MotionCompiler {
    /// The card settings in force (the header's, with the changes so far).
    pub fn card(&self) -> &CardSetup {
        &self.card
    }

    /// Takes `robot` and `card` from the next move on, recording what the
    /// card or a reader must know at the current cycle. Only settings that
    /// [`fixed_difference`] allows may differ; the robot's workspace stays
    /// the one motion began in.
    pub fn apply_settings(&mut self, robot: &Robot, card: &CardSetup) -> Result<(), Located> {
        if let Some(fixed) = fixed_difference(&self.robot, robot, &self.card, card) {
            return Err(fixed.into());
        }
        let cycle = self.program.cycles();
        let mut changes = Vec::new();
        if card.requested_period != self.card.requested_period {
            let clock = DdaClock::new(card.tick, card.requested_period)?;
            if clock.divisor != self.clock.divisor {
                changes.push(Setting::Dda {
                    divisor: clock.divisor,
                    period_s: clock.period,
                    requested_period_s: clock.requested,
                });
            }
            self.clock = clock;
        }
        for (old, new) in self.card.axes.iter().zip(&card.axes) {
            if old.gain != new.gain {
                changes.push(Setting::Gain {
                    axis: new.axis,
                    gain: new.gain,
                });
            }
        }
        if card.max_pulses_per_cycle != self.card.max_pulses_per_cycle {
            self.encoder.set_max(card.max_pulses_per_cycle);
            changes.push(Setting::MaxPulses {
                max: card.max_pulses_per_cycle,
            });
        }
        if robot.limits != self.robot.limits {
            changes.push(Setting::Limits {
                limits: robot.limits,
            });
        }
        let workspace = self.robot.workspace;
        self.robot = Robot {
            workspace,
            ..robot.clone()
        };
        self.card = card.clone();
        // A later change at the same cycle replaces an earlier one of the same setting.
        for setting in changes {
            let same = |c: &SettingChange| {
                c.cycle == cycle
                    && std::mem::discriminant(&c.setting) == std::mem::discriminant(&setting)
                    && match (&c.setting, &setting) {
                        (Setting::Gain { axis: a, .. }, Setting::Gain { axis: b, .. }) => a == b,
                        _ => true,
                    }
            };
            self.program.changes.retain(|c| !same(c));
            self.program.changes.push(SettingChange { cycle, setting });
        }
        Ok(())
    }
}
