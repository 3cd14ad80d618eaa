//! The physical simulator: card + amplifier + motor + arm, behind the [`Card`] trait.
//!
//! [`SimCard`] is the typed face of [`model::Pcl832Model`]; it checks arguments exactly as the
//! driver does and advances simulated time by one DDA period per [`Card::wait_cycle`].
//! Everything is deterministic: the same program and parameters give the same trace, bit for bit.

pub mod arm;
// Test and bench fixtures, not API.
#[doc(hidden)]
pub mod demo;
pub mod model;
pub mod params;

pub use arm::{ArmModel, Puma560Arm, SimpleArm};
pub use model::{CycleEnd, Pcl832Model};
pub use params::{ArmKind, CardParams, DriveParams, SimParams};

use crate::card::{AxisStatus, Card, CardError, MAX_DIVISOR, MAX_GAIN, check_axis, check_pulses};
use pmo_stdlib::program::PulseProgram;

/// The simulated PCL-832 with its servo and the arm.
pub struct SimCard {
    model: Pcl832Model,
}

impl SimCard {
    /// A simulator wired as `program`'s header says, the arm at rest at the program's start pose.
    pub fn for_program(program: &PulseProgram, params: SimParams) -> Self {
        let q0 = program.trajectory.first().map(|s| s.q).unwrap_or([0.0; 3]);
        SimCard {
            model: Pcl832Model::new(params, &program.header, q0),
        }
    }

    /// A simulator over a model set up by the caller.
    pub fn from_model(model: Pcl832Model) -> Self {
        SimCard { model }
    }

    /// The model of card, servos and arm.
    pub fn model(&self) -> &Pcl832Model {
        &self.model
    }

    /// The model, mutably (e.g. to disturb the arm in a test).
    pub fn model_mut(&mut self) -> &mut Pcl832Model {
        &mut self.model
    }
}

impl Card for SimCard {
    fn reset(&mut self) -> Result<(), CardError> {
        self.model.reset();
        Ok(())
    }

    fn set_gain(&mut self, axis: u8, gain: u8) -> Result<(), CardError> {
        let a = check_axis(axis)?;
        if gain > MAX_GAIN {
            return Err(CardError::GainOutOfRange { axis, gain });
        }
        self.model.set_gain(a, gain);
        Ok(())
    }

    fn set_dda_time(&mut self, divisor: u16) -> Result<(), CardError> {
        if divisor == 0 || divisor > MAX_DIVISOR {
            return Err(CardError::DivisorOutOfRange {
                divisor: u32::from(divisor),
            });
        }
        self.model.set_divisor(divisor);
        Ok(())
    }

    fn period_s(&self) -> f64 {
        self.model.period_s()
    }

    fn load_pulses(&mut self, axis: u8, pulses: i32) -> Result<(), CardError> {
        let a = check_axis(axis)?;
        check_pulses(axis, pulses)?;
        self.model.write_pulses(a, pulses);
        Ok(())
    }

    fn enable_dda(&mut self) -> Result<(), CardError> {
        if self.model.enable() {
            Ok(())
        } else {
            Err(CardError::NotReady("DDA time not set".into()))
        }
    }

    fn read_error_counter(&mut self, axis: u8) -> Result<i32, CardError> {
        Ok(self.model.error_counter(check_axis(axis)?))
    }

    fn axis_status(&mut self, axis: u8) -> Result<AxisStatus, CardError> {
        Ok(self.model.status(check_axis(axis)?))
    }

    fn wait_cycle(&mut self) -> Result<u64, CardError> {
        match self.model.run_cycle() {
            CycleEnd::Done(c) => Ok(c),
            CycleEnd::Overflow { axis, cycle } => Err(CardError::Overflow { axis, cycle }),
            CycleEnd::Idle => Err(CardError::NotReady(
                "DDA not running: no cycle to wait for".into(),
            )),
        }
    }

    fn joint_angles(&self) -> Option<[f64; 3]> {
        Some(self.model.joint_angles())
    }

    fn is_simulated(&self) -> bool {
        true
    }
}
