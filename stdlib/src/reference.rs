//! The paper's experiment as data (Sokolov 1999, §6 and Table 2; DESIGN.md §2):
//! the Fig. 3 path, the robot with 0.5 rad/s joint limits and the PCL-832 with
//! the drives of Table 2. Tests, benchmarks, the toppra comparison and the
//! examples all use the same figures from here.

use crate::compiler::CardSetup;
use crate::dda;
use crate::geometry::{ArcSpec, GeometryError, Path, PathBuilder, Point, Turn};
use crate::program::AxisHeader;
use crate::robot::Robot;

/// The plane of the paper's experiment: x = −d2 of Table 1, metres.
pub const PLANE_X: f64 = -0.14909;

/// A point (y, z) in millimetres in the experiment's plane.
pub fn planar_mm(y: f64, z: f64) -> Point {
    Point::new(PLANE_X, y * 1e-3, z * 1e-3)
}

/// Fig. 3: horizontal line, big radius arc, sloping line, small radius arc.
pub fn fig3_path() -> Result<Path, GeometryError> {
    let cw = |radius_mm: f64| ArcSpec::Radius {
        radius: radius_mm * 1e-3,
        turn: Turn::Cw,
    };
    let mut b = PathBuilder::new(planar_mm(150.0, 350.0));
    b.line_to(planar_mm(450.0, 350.0))?;
    b.arc_to(planar_mm(666.506, 225.0), cw(250.0))?;
    b.line_to(planar_mm(766.506, 51.795))?;
    b.arc_to(planar_mm(723.205, -23.205), cw(50.0))?;
    b.build()
}

/// The robot of the experiment: planar, elbow up, 0.5 rad/s on joints 2 and 3,
/// no acceleration limit (the paper's cruise assumption).
pub fn paper_robot() -> Robot {
    Robot::default()
}

/// The card of the experiment: PCL-832, 15 ms asked, axes 2 and 3 on joints 2
/// and 3 with Table 2's gears and encoders, gain 8.
pub fn paper_card() -> CardSetup {
    let axis = |n: u8, gear: f64, encoder: u32| AxisHeader {
        axis: n,
        joint: n,
        gear,
        encoder,
        sign: 1,
        gain: 8,
    };
    CardSetup {
        model: "pcl832".into(),
        tick: dda::PCL832_TICK,
        requested_period: 15e-3,
        max_pulses_per_cycle: dda::PCL832_MAX_PULSES,
        axes: vec![axis(2, 107.36, 800), axis(3, 53.69, 1000)],
    }
}

/// The paper's card with joint 1 on axis 1 too, for motion in space
/// (examples/space.pmo's axis 1).
pub fn space_card() -> CardSetup {
    let mut card = paper_card();
    let axis1 = AxisHeader {
        axis: 1,
        joint: 1,
        gear: 62.61,
        encoder: 1000,
        sign: 1,
        gain: 8,
    };
    card.axes.insert(0, axis1);
    card
}
