//! Joint-space rigid-body dynamics of the PUMA 560, in the paper's joint frames.
//!
//! The paper gives kinematics only, so the inertial and drive parameters are the
//! consensus set of Corke & Armstrong-Hélouvry, "A search for consensus among
//! model parameters reported for the PUMA 560 robot" (ICRA 1994), which builds on
//! Armstrong, Khatib & Burdick, "The explicit dynamic model and inertial
//! parameters of the PUMA 560 arm" (ICRA 1986), exactly as Corke's Robotics
//! Toolbox carries them in its `Puma560` model (standard DH, SI units). The table
//! and the check values are in `shared/puma560-dynamics.md`.
//!
//! # Frames
//!
//! Every public function takes the **paper's** joint angles. The parameters live in
//! the model's own (Paul's) frames, so each call first maps the pose with
//! [`paper_to_model`]: (θ1 − 180°, θ2 + 180°, θ3 + 180°, θ4, θ5, θ6). The joint
//! senses of both conventions agree (checked numerically on random poses, see the
//! shared note), so joint velocities, accelerations and torques need no mapping.
//!
//! # Method
//!
//! - [`Puma560Dynamics::inverse_dynamics`] and [`Puma560Dynamics::coriolis`] use the
//!   recursive Newton–Euler algorithm (Luh, Walker & Paul 1980), written with every
//!   vector in base coordinates so that it shares one forward-kinematics pass with the
//!   inertia matrix ([`Puma560Dynamics::forward_dynamics`] needs both). Gravity enters
//!   as an upward acceleration of the base, as in Corke's `rne`.
//! - [`Puma560Dynamics::inertia`] uses the composite-rigid-body algorithm (Walker &
//!   Orin 1982), cheaper than six RNE passes with unit accelerations, and
//!   [`Puma560Dynamics::gravity`] the composite centres of mass, cheaper than an RNE
//!   pass at rest; the tests check both against the RNE.
//! - The motor rotors add `Jm·G²` on the diagonal only (the toolbox's model: the
//!   gyroscopic coupling of the fast rotors is neglected, as in both papers).
//! - The `*3` variants are the arm (joints 1–3) with the wrist locked at
//!   θ4 = θ5 = θ6 = 0: links 3–6 then form one rigid body in link 3's frame. They are
//!   what the planner (`constant_energy`) and the joint 2–3 simulator need. Each call
//!   lumps the wrist anew (about a third of its cost); a loop builds
//!   [`LockedWristArm`] once with [`Puma560Dynamics::locked_wrist_arm`] and calls that.
//!
//! Nothing here allocates: all state is in fixed-size arrays on the stack, so the
//! functions can run inside a 10 kHz simulation loop.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use serde::Serialize;
use std::f64::consts::{FRAC_PI_2, PI};

/// Joint angles (rad), velocities (rad/s), accelerations (rad/s²) or torques (N·m)
/// of the six joints, joint 1 first.
pub type Joints = [f64; 6];

/// Added to a paper pose to give the model pose (rad): (−180°, +180°, +180°, 0, 0, 0).
///
/// Source: `shared/puma560-dynamics.md`, "Mapping the paper's joint angles onto this
/// model": the paper uses Fu–Gonzalez–Lee's frames, the model Paul's; the two agree
/// link direction for link direction to 1e-6° on 200 random poses with this offset,
/// and the model's joint limits then map exactly onto the paper's Table 1. The wrist
/// needs no offset.
pub const PAPER_TO_MODEL_OFFSET: Joints = [-PI, PI, PI, 0.0, 0.0, 0.0];

/// Standard gravity used by the toolbox model, m/s² (Corke's `Puma560`:
/// `gravity = [0 0 9.81]`, z up in the base frame).
pub const STANDARD_GRAVITY: f64 = 9.81;

/// The model pose (Corke's `Puma560` frames) of a paper pose. See
/// [`PAPER_TO_MODEL_OFFSET`].
pub fn paper_to_model(q: &Joints) -> Joints {
    std::array::from_fn(|j| q[j] + PAPER_TO_MODEL_OFFSET[j])
}

/// One link of the model: its standard-DH geometry, its rigid-body parameters and
/// the drive (motor and gear) that moves its joint.
///
/// Lengths in m, angles in rad, masses in kg, inertias in kg·m²; the drive's
/// friction figures are at the motor, as the papers report them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LinkParams {
    /// DH link length aᵢ (m), along xᵢ.
    pub a: f64,
    /// DH link twist αᵢ (rad), about xᵢ.
    pub alpha: f64,
    /// DH link offset dᵢ (m), along zᵢ₋₁.
    pub d: f64,
    /// Link mass (kg).
    pub mass: f64,
    /// Centre of mass in the link's own DH frame i (m).
    pub com: [f64; 3],
    /// Principal moments (Ixx, Iyy, Izz) about the centre of mass, along frame i's
    /// axes (kg·m²); the papers give the products of inertia as zero.
    pub inertia: [f64; 3],
    /// Motor rotor inertia Jm (kg·m²), at the motor side of the gear.
    pub motor_inertia: f64,
    /// Gear ratio G = motor angle / joint angle, signed (a negative G means the
    /// motor turns against the joint).
    pub gear: f64,
    /// Viscous friction B at the motor (N·m·s/rad).
    pub viscous: f64,
    /// Coulomb friction at the motor (N·m): (Tc⁺ for positive joint velocity,
    /// Tc⁻ for negative joint velocity; Tc⁻ is negative).
    pub coulomb: (f64, f64),
}

impl LinkParams {
    /// The rotor's inertia seen at the joint, Jm·G² (kg·m²): a rotor turning G times
    /// faster stores G² times the kinetic energy.
    pub fn reflected_motor_inertia(&self) -> f64 {
        self.motor_inertia * self.gear * self.gear
    }

    /// Joint-side friction torque (N·m) at joint velocity `qd` (rad/s): the torque
    /// the drive must supply to overcome friction, so it has the sign of the motion
    /// and the friction acting on the joint is its negative. It is zero at rest
    /// (static friction is not modelled).
    ///
    /// Viscous: B·G²·q̇ (the motor turns G·q̇ and its torque is multiplied by G at
    /// the joint). Coulomb: |G|·Tc⁺ when q̇ > 0 and |G|·Tc⁻ when q̇ < 0, Tc chosen by
    /// the sign of the **joint** velocity, not the motor's. This is the convention of
    /// Corke's toolbox (`Link.friction`, which returns the same figure negated), and
    /// the (+, −) values of Corke & Armstrong-Hélouvry 1994 were tabulated with it.
    pub fn friction(&self, qd: f64) -> f64 {
        let g = self.gear.abs();
        let coulomb = if qd > 0.0 {
            self.coulomb.0
        } else if qd < 0.0 {
            self.coulomb.1
        } else {
            0.0
        };
        g * (self.viscous * g * qd + coulomb)
    }
}

/// The consensus PUMA 560 table (Corke's `Puma560`, standard DH), joint 1 first.
///
/// Sources, for every number below:
/// - Geometry (a, α, d): the model's own DH table, Corke's toolbox `Puma560` as given in
///   `shared/puma560-dynamics.md` (a₂ = d₄ = 0.4318 m, a₃ = 0.0203 m, d₃ = 0.15005 m from
///   Armstrong, Khatib & Burdick 1986; d₁ = 0.6718 m is the pedestal height, which only
///   shifts the potential energy by a constant).
/// - Masses, centres of mass and inertias of links 2–6: Armstrong, Khatib & Burdick 1986
///   (measured on a disassembled arm), as adopted by Corke & Armstrong-Hélouvry 1994.
///   Link 1's mass is not needed (it only rotates about a vertical axis through itself);
///   its 0.35 kg·m² about the joint axis (y₁ in Paul's frames) is the same source's.
/// - Motor inertias Jm, gear ratios G, viscous B and Coulomb Tc friction at the motor:
///   Corke & Armstrong-Hélouvry 1994, the consensus of the published drive figures, as
///   carried by the toolbox.
pub const PUMA560_LINKS: [LinkParams; 6] = [
    // Joint 1 (waist).
    LinkParams {
        a: 0.0,
        alpha: FRAC_PI_2,
        d: 0.6718,
        mass: 0.0,
        com: [0.0, 0.0, 0.0],
        inertia: [0.0, 0.35, 0.0],
        motor_inertia: 200e-6,
        gear: -62.6111,
        viscous: 1.48e-3,
        coulomb: (0.395, -0.435),
    },
    // Joint 2 (shoulder).
    LinkParams {
        a: 0.4318,
        alpha: 0.0,
        d: 0.0,
        mass: 17.4,
        com: [-0.3638, 0.006, 0.2275],
        inertia: [0.13, 0.524, 0.539],
        motor_inertia: 200e-6,
        gear: 107.815,
        viscous: 0.817e-3,
        coulomb: (0.126, -0.071),
    },
    // Joint 3 (elbow).
    LinkParams {
        a: 0.0203,
        alpha: -FRAC_PI_2,
        d: 0.15005,
        mass: 4.8,
        com: [-0.0203, -0.0141, 0.070],
        inertia: [0.066, 0.086, 0.0125],
        motor_inertia: 200e-6,
        gear: -53.7063,
        viscous: 1.38e-3,
        coulomb: (0.132, -0.105),
    },
    // Joint 4 (wrist roll).
    LinkParams {
        a: 0.0,
        alpha: FRAC_PI_2,
        d: 0.4318,
        mass: 0.82,
        com: [0.0, 0.019, 0.0],
        inertia: [1.8e-3, 1.3e-3, 1.8e-3],
        motor_inertia: 33e-6,
        gear: 76.0364,
        viscous: 71.2e-6,
        coulomb: (11.2e-3, -16.9e-3),
    },
    // Joint 5 (wrist bend).
    LinkParams {
        a: 0.0,
        alpha: -FRAC_PI_2,
        d: 0.0,
        mass: 0.34,
        com: [0.0, 0.0, 0.0],
        inertia: [0.3e-3, 0.4e-3, 0.3e-3],
        motor_inertia: 33e-6,
        gear: 71.923,
        viscous: 82.6e-6,
        coulomb: (9.26e-3, -14.5e-3),
    },
    // Joint 6 (flange roll).
    LinkParams {
        a: 0.0,
        alpha: 0.0,
        d: 0.0,
        mass: 0.09,
        com: [0.0, 0.0, 0.032],
        inertia: [0.15e-3, 0.15e-3, 0.04e-3],
        motor_inertia: 33e-6,
        gear: 76.686,
        viscous: 36.7e-6,
        coulomb: (3.96e-3, -10.5e-3),
    },
];

/// The PUMA 560's joint-space dynamics: τ = M(q) q̈ + C(q, q̇) q̇ + g(q), with the
/// rotors' Jm·G² in M and friction kept apart ([`Self::friction`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Puma560Dynamics {
    /// The six links, joint 1 first, in the model's (Paul's) frames.
    pub links: [LinkParams; 6],
    /// Magnitude of gravity (m/s²), acting along −z of the model's base frame.
    pub gravity: f64,
}

impl Default for Puma560Dynamics {
    /// The consensus table [`PUMA560_LINKS`] under [`STANDARD_GRAVITY`].
    fn default() -> Self {
        Self {
            links: PUMA560_LINKS,
            gravity: STANDARD_GRAVITY,
        }
    }
}

/// The wrist angles the `*3` functions lock the wrist at (rad, model = paper).
const WRIST_LOCKED: [f64; 3] = [0.0, 0.0, 0.0];

impl Puma560Dynamics {
    /// The joint-space inertia matrix M(q) (kg·m²) at the paper pose `q`, rotor
    /// inertia Jm·G² included on the diagonal. Symmetric positive definite.
    pub fn inertia(&self, q: &Joints) -> Matrix6<f64> {
        let bodies = self.bodies();
        let frames = Frames::new(&bodies, &paper_to_model(q), true);
        Matrix6::from_fn(crba(&bodies, &frames).as_fn())
    }

    /// The joints 1–3 block of M(q) with the wrist locked at θ4 = θ5 = θ6 = 0 (kg·m²),
    /// at the paper's (θ1, θ2, θ3). Equal to the upper-left block of
    /// [`Self::inertia`] at (θ1, θ2, θ3, 0, 0, 0). A loop calling it many times with
    /// the same parameters saves the lumping of the wrist (about a third of the cost) by
    /// calling [`LockedWristArm::inertia`] on [`Self::locked_wrist_arm`] instead.
    pub fn inertia3(&self, q: &[f64; 3]) -> Matrix3<f64> {
        self.locked_wrist_arm().inertia(q)
    }

    /// g(q): the joint torques (N·m) that hold the arm still at the paper pose `q`
    /// against gravity.
    pub fn gravity(&self, q: &Joints) -> Vector6<f64> {
        let bodies = self.bodies();
        let frames = Frames::new(&bodies, &paper_to_model(q), false);
        Vector6::from(gravity_torques(&bodies, &frames, self.gravity))
    }

    /// C(q, q̇) q̇: the centrifugal and Coriolis torques (N·m) at the paper pose `q`
    /// and joint velocities `qd` (rad/s).
    pub fn coriolis(&self, q: &Joints, qd: &Joints) -> Vector6<f64> {
        let bodies = self.bodies();
        let frames = Frames::new(&bodies, &paper_to_model(q), true);
        Vector6::from(rne(&bodies, &frames, qd, &[0.0; 6], 0.0))
    }

    /// τ = M(q) q̈ + C(q, q̇) q̇ + g(q) (N·m), friction excluded (add
    /// [`Self::friction`] for the drive torque).
    pub fn inverse_dynamics(&self, q: &Joints, qd: &Joints, qdd: &Joints) -> Vector6<f64> {
        let bodies = self.bodies();
        let frames = Frames::new(&bodies, &paper_to_model(q), true);
        Vector6::from(rne(&bodies, &frames, qd, qdd, self.gravity))
    }

    /// Joint-side friction torques (N·m) at joint velocities `qd`: per joint
    /// B·G²·q̇ + |G|·Tc(sign q̇), the torque the drives must supply to overcome
    /// friction (sign of the motion, zero at rest). See [`LinkParams::friction`].
    pub fn friction(&self, qd: &Joints) -> Vector6<f64> {
        Vector6::from_fn(|j, _| self.links[j].friction(qd[j]))
    }

    /// q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q)) (rad/s²) for joint torques `tau` (N·m),
    /// friction excluded (subtract [`Self::friction`] from `tau` to include it).
    pub fn forward_dynamics(&self, q: &Joints, qd: &Joints, tau: &Joints) -> Vector6<f64> {
        let bodies = self.bodies();
        let frames = Frames::new(&bodies, &paper_to_model(q), true);
        Vector6::from(solve_forward(&bodies, &frames, qd, tau, self.gravity))
    }

    /// ½ q̇ᵀ M(q) q̇ (J), rotors included.
    pub fn kinetic_energy(&self, q: &Joints, qd: &Joints) -> f64 {
        let m = self.inertia(q);
        let v = Vector6::from(*qd);
        0.5 * v.dot(&(m * v))
    }

    /// Gravitational potential energy of the links (J), zero with every centre of mass
    /// at the height of the model's base frame. Its gradient is [`Self::gravity`].
    pub fn potential_energy(&self, q: &Joints) -> f64 {
        let bodies = self.bodies();
        let frames = Frames::new(&bodies, &paper_to_model(q), false);
        potential(&bodies, &frames, self.gravity)
    }

    /// g(q) of joints 1–3 with the wrist locked at zero (N·m), see
    /// [`LockedWristArm::gravity`].
    pub fn gravity3(&self, q: &[f64; 3]) -> [f64; 3] {
        self.locked_wrist_arm().gravity(q)
    }

    /// Inverse dynamics of joints 1–3 with the wrist locked at zero (N·m), see
    /// [`LockedWristArm::inverse_dynamics`].
    pub fn inverse_dynamics3(&self, q: &[f64; 3], qd: &[f64; 3], qdd: &[f64; 3]) -> [f64; 3] {
        self.locked_wrist_arm().inverse_dynamics(q, qd, qdd)
    }

    /// Forward dynamics of joints 1–3 with the wrist locked at zero (rad/s²), see
    /// [`LockedWristArm::forward_dynamics`].
    pub fn forward_dynamics3(&self, q: &[f64; 3], qd: &[f64; 3], tau: &[f64; 3]) -> [f64; 3] {
        self.locked_wrist_arm().forward_dynamics(q, qd, tau)
    }

    /// ½ q̇ᵀ M₃ q̇ (J) of joints 1–3, wrist locked at zero.
    pub fn kinetic_energy3(&self, q: &[f64; 3], qd: &[f64; 3]) -> f64 {
        self.locked_wrist_arm().kinetic_energy(q, qd)
    }

    /// The arm with the wrist locked at θ4 = θ5 = θ6 = 0: links 3–6 lumped once into
    /// one rigid body in link 3's frame (link 3's joint, DH and rotor). Build it once
    /// outside a loop; its calls then cost about two-thirds of the `*3` methods here.
    pub fn locked_wrist_arm(&self) -> LockedWristArm {
        let l = &self.links;
        let mut lumped = Body::from_link(&l[2]);
        // Accumulate mass, first moment and inertia about frame 3's origin, then move
        // the inertia to the lumped centre of mass.
        let mut mass = lumped.mass;
        let mut first = lumped.com * lumped.mass;
        let mut inertia_o = lumped.inertia + parallel_axis(lumped.mass, &lumped.com);
        // Frame k relative to frame 3 with the wrist joints at their locked angles.
        let mut r = Matrix3::identity();
        let mut o = Vector3::zeros();
        for (link, angle) in l[3..].iter().zip(WRIST_LOCKED) {
            let b = Body::from_link(link);
            let (s, c) = sin_cos_exact(angle);
            b.advance(&mut r, &mut o, s, c);
            let com = o + r * b.com;
            mass += b.mass;
            first += com * b.mass;
            inertia_o += rotate_inertia(&r, &b.inertia) + parallel_axis(b.mass, &com);
        }
        if mass > 0.0 {
            lumped.com = first / mass;
        }
        lumped.inertia = inertia_o - parallel_axis(mass, &lumped.com);
        lumped.mass = mass;
        LockedWristArm {
            bodies: [Body::from_link(&l[0]), Body::from_link(&l[1]), lumped],
            gravity: self.gravity,
        }
    }

    /// The six links as rigid bodies.
    fn bodies(&self) -> [Body; 6] {
        std::array::from_fn(|j| Body::from_link(&self.links[j]))
    }
}

/// The PUMA 560's arm (joints 1–3) with the wrist held rigid (by its servos or
/// brakes) at θ4 = θ5 = θ6 = 0, from [`Puma560Dynamics::locked_wrist_arm`]. Joint
/// angles are the paper's (θ1, θ2, θ3); velocities, accelerations and torques are
/// joint-side, SI. This is the model the planner's `constant_energy` and the joint 2–3
/// simulator need; everything is on the stack.
#[derive(Clone, Debug)]
pub struct LockedWristArm {
    bodies: [Body; 3],
    gravity: f64,
}

impl LockedWristArm {
    /// The joints 1–3 inertia matrix (kg·m²), rotors included: the upper-left block
    /// of [`Puma560Dynamics::inertia`] at (θ1, θ2, θ3, 0, 0, 0).
    pub fn inertia(&self, q: &[f64; 3]) -> Matrix3<f64> {
        let frames = Frames::new(&self.bodies, &paper_to_model3(q), true);
        Matrix3::from_fn(crba(&self.bodies, &frames).as_fn())
    }

    /// The torques (N·m) that hold the arm still: the first three entries of
    /// [`Puma560Dynamics::gravity`] at (θ1, θ2, θ3, 0, 0, 0).
    pub fn gravity(&self, q: &[f64; 3]) -> [f64; 3] {
        let frames = Frames::new(&self.bodies, &paper_to_model3(q), false);
        gravity_torques(&self.bodies, &frames, self.gravity)
    }

    /// τ = M q̈ + C q̇ + g (N·m), friction excluded: the first three entries of
    /// [`Puma560Dynamics::inverse_dynamics`] when the wrist does not move.
    pub fn inverse_dynamics(&self, q: &[f64; 3], qd: &[f64; 3], qdd: &[f64; 3]) -> [f64; 3] {
        let frames = Frames::new(&self.bodies, &paper_to_model3(q), true);
        rne(&self.bodies, &frames, qd, qdd, self.gravity)
    }

    /// q̈ = M⁻¹ (τ − C q̇ − g) (rad/s²) for joint torques `tau` (N·m), friction
    /// excluded. This is not the six-joint [`Puma560Dynamics::forward_dynamics`] with
    /// zero wrist torque, in which the wrist would start to swing.
    pub fn forward_dynamics(&self, q: &[f64; 3], qd: &[f64; 3], tau: &[f64; 3]) -> [f64; 3] {
        let frames = Frames::new(&self.bodies, &paper_to_model3(q), true);
        solve_forward(&self.bodies, &frames, qd, tau, self.gravity)
    }

    /// ½ q̇ᵀ M q̇ (J), rotors included.
    pub fn kinetic_energy(&self, q: &[f64; 3], qd: &[f64; 3]) -> f64 {
        let v = Vector3::from(*qd);
        0.5 * v.dot(&(self.inertia(q) * v))
    }

    /// Potential energy (J), as [`Puma560Dynamics::potential_energy`] at
    /// (θ1, θ2, θ3, 0, 0, 0).
    pub fn potential_energy(&self, q: &[f64; 3]) -> f64 {
        let frames = Frames::new(&self.bodies, &paper_to_model3(q), false);
        potential(&self.bodies, &frames, self.gravity)
    }
}

/// Paper (θ1, θ2, θ3) to model, see [`PAPER_TO_MODEL_OFFSET`].
fn paper_to_model3(q: &[f64; 3]) -> [f64; 3] {
    std::array::from_fn(|j| q[j] + PAPER_TO_MODEL_OFFSET[j])
}

/// The inertia a point mass `m` at offset `r` adds about the origin (kg·m²):
/// m (|r|² E − r rᵀ), Steiner's theorem.
fn parallel_axis(m: f64, r: &Vector3<f64>) -> Matrix3<f64> {
    let (x, y, z) = (r.x, r.y, r.z);
    let (xy, xz, yz) = (-m * x * y, -m * x * z, -m * y * z);
    #[rustfmt::skip]
    let i = Matrix3::new(
        m * (y * y + z * z), xy, xz,
        xy, m * (x * x + z * z), yz,
        xz, yz, m * (x * x + y * y),
    );
    i
}

/// R I Rᵀ, an inertia tensor `i` given along a frame's axes re-expressed along the
/// axes that `r` maps it to. Written out on the raw (column-major) arrays: nalgebra's
/// generic 3×3 products cost twice as much here, and only the upper triangle of the
/// symmetric result is needed.
fn rotate_inertia(r: &Matrix3<f64>, i: &Matrix3<f64>) -> Matrix3<f64> {
    let (r, i) = (&r.data.0, &i.data.0);
    // ri[j][k] = (R I)ⱼₖ; r[l][j] = Rⱼₗ and i[k][l] = Iₗₖ (columns first).
    let ri: [[f64; 3]; 3] = std::array::from_fn(|j| {
        std::array::from_fn(|k| r[0][j] * i[k][0] + r[1][j] * i[k][1] + r[2][j] * i[k][2])
    });
    let e = |j: usize, k: usize| ri[j][0] * r[0][k] + ri[j][1] * r[1][k] + ri[j][2] * r[2][k];
    let (xx, xy, xz, yy, yz, zz) = (e(0, 0), e(0, 1), e(0, 2), e(1, 1), e(1, 2), e(2, 2));
    #[rustfmt::skip]
    let out = Matrix3::new(
        xx, xy, xz,
        xy, yy, yz,
        xz, yz, zz,
    );
    out
}

/// sin and cos of a constant angle (a DH twist, a locked wrist angle), exact for the
/// PUMA's 0 and ±90°: cos(π/2) would otherwise be 6e-17 rather than 0, and this
/// saves the trigonometry on every call.
fn sin_cos_exact(angle: f64) -> (f64, f64) {
    if angle == 0.0 {
        (0.0, 1.0)
    } else if angle == FRAC_PI_2 {
        (1.0, 0.0)
    } else if angle == -FRAC_PI_2 {
        (-1.0, 0.0)
    } else {
        angle.sin_cos()
    }
}

/// One link as a rigid body on a revolute joint, the form the algorithms use.
#[derive(Clone, Copy, Debug)]
struct Body {
    a: f64,
    d: f64,
    sin_alpha: f64,
    cos_alpha: f64,
    mass: f64,
    /// Centre of mass in the link frame (m).
    com: Vector3<f64>,
    /// Inertia about the centre of mass, link-frame axes (kg·m²).
    inertia: Matrix3<f64>,
    /// Jm·G² (kg·m²).
    armature: f64,
}

impl Body {
    fn from_link(l: &LinkParams) -> Self {
        let (sin_alpha, cos_alpha) = sin_cos_exact(l.alpha);
        Self {
            a: l.a,
            d: l.d,
            sin_alpha,
            cos_alpha,
            mass: l.mass,
            com: Vector3::from(l.com),
            inertia: Matrix3::from_diagonal(&Vector3::from(l.inertia)),
            armature: l.reflected_motor_inertia(),
        }
    }

    /// Moves frame i−1 (rotation `r`, origin `o`) on to frame i at joint angle θ
    /// given as (sin θ, cos θ), by the standard DH transform Rz(θ)·Tz(d)·Tx(a)·Rx(α).
    /// Done on the columns (x, y, z) of `r`, which costs half a 3×3 product:
    /// Rz(θ) gives x' = c x + s y, y' = c y − s x; Rx(α) then y'' = cα y' + sα z,
    /// z'' = cα z − sα y'; the origin moves by d z + a x'.
    fn advance(&self, r: &mut Matrix3<f64>, o: &mut Vector3<f64>, s: f64, c: f64) {
        let (sa, ca) = (self.sin_alpha, self.cos_alpha);
        let x = r.column(0).into_owned();
        let y = r.column(1).into_owned();
        let z = r.column(2).into_owned();
        let x1 = x * c + y * s;
        let y1 = y * c - x * s;
        *o += z * self.d + x1 * self.a;
        r.set_column(0, &x1);
        r.set_column(1, &(y1 * ca + z * sa));
        r.set_column(2, &(z * ca - y1 * sa));
    }
}

/// Forward kinematics of a chain, everything in base coordinates.
struct Frames<const N: usize> {
    /// Axis of joint i (zᵢ₋₁).
    axis: [Vector3<f64>; N],
    /// Origin of frame i−1, a point on joint i's axis.
    pivot: [Vector3<f64>; N],
    /// Origin of frame i (where link i's outboard joint sits).
    origin: [Vector3<f64>; N],
    /// Centre of mass of link i.
    com: [Vector3<f64>; N],
    /// Inertia of link i about its centre of mass, base axes (left zero when not
    /// asked for).
    inertia: [Matrix3<f64>; N],
}

impl<const N: usize> Frames<N> {
    /// `q` are model joint angles; `with_inertia` = false skips the inertia
    /// rotations, which gravity and potential energy do not need.
    fn new(bodies: &[Body; N], q: &[f64; N], with_inertia: bool) -> Self {
        let mut f = Self {
            axis: [Vector3::zeros(); N],
            pivot: [Vector3::zeros(); N],
            origin: [Vector3::zeros(); N],
            com: [Vector3::zeros(); N],
            inertia: [Matrix3::zeros(); N],
        };
        let mut r = Matrix3::identity();
        let mut o = Vector3::zeros();
        for i in 0..N {
            let b = &bodies[i];
            f.axis[i] = r.column(2).into_owned();
            f.pivot[i] = o;
            let (s, c) = q[i].sin_cos();
            b.advance(&mut r, &mut o, s, c);
            f.origin[i] = o;
            f.com[i] = o + r * b.com;
            if with_inertia {
                f.inertia[i] = rotate_inertia(&r, &b.inertia);
            }
        }
        f
    }
}

/// A small dense matrix on the stack.
struct Square<const N: usize>([[f64; N]; N]);

impl<const N: usize> Square<N> {
    fn as_fn(&self) -> impl Fn(usize, usize) -> f64 + '_ {
        |i, j| self.0[i][j]
    }

    /// Solves `self · x = b` for symmetric positive definite `self` by Cholesky
    /// (LLᵀ), in place of a copy.
    // Index loops: they read like the textbook recurrences they are.
    #[allow(clippy::needless_range_loop)]
    fn cholesky_solve(&self, b: &[f64; N]) -> [f64; N] {
        let mut l = self.0;
        for j in 0..N {
            let mut diag = l[j][j];
            for k in 0..j {
                diag -= l[j][k] * l[j][k];
            }
            let diag = diag.sqrt();
            l[j][j] = diag;
            for i in j + 1..N {
                let mut v = l[i][j];
                for k in 0..j {
                    v -= l[i][k] * l[j][k];
                }
                l[i][j] = v / diag;
            }
        }
        let mut x = *b;
        for i in 0..N {
            for k in 0..i {
                x[i] -= l[i][k] * x[k];
            }
            x[i] /= l[i][i];
        }
        for i in (0..N).rev() {
            for k in i + 1..N {
                x[i] -= l[k][i] * x[k];
            }
            x[i] /= l[i][i];
        }
        x
    }
}

/// Composite-rigid-body algorithm: M(q) of the chain, armatures on the diagonal.
///
/// For each joint j the bodies j..N move as one rigid body; the wrench (force f,
/// moment n₀ about the base origin) that gives it unit angular acceleration about
/// joint j's axis zⱼ₋₁ through pⱼ₋₁, from rest, is f = u × (h − m p) and
/// n₀ = I₀ u − h × (u × p), where m, h = Σ mₖ cₖ and I₀ are the composite's mass,
/// first moment and inertia about the base origin. Joint i ≤ j feels
/// Mᵢⱼ = zᵢ₋₁ · (n₀ − pᵢ₋₁ × f).
// Index loops: i and j are joint numbers in both M and the frames.
#[allow(clippy::needless_range_loop)]
fn crba<const N: usize>(bodies: &[Body; N], frames: &Frames<N>) -> Square<N> {
    let mut m = [[0.0; N]; N];
    let mut mass = 0.0;
    let mut first = Vector3::zeros();
    let mut inertia0 = Matrix3::zeros();
    for j in (0..N).rev() {
        let b = &bodies[j];
        let c = &frames.com[j];
        mass += b.mass;
        first += c * b.mass;
        inertia0 += frames.inertia[j] + parallel_axis(b.mass, c);
        let u = &frames.axis[j];
        let p = &frames.pivot[j];
        let f = u.cross(&(first - p * mass));
        let n0 = inertia0 * u - first.cross(&u.cross(p));
        for i in 0..=j {
            let v = frames.axis[i].dot(&(n0 - frames.pivot[i].cross(&f)));
            m[i][j] = v;
            m[j][i] = v;
        }
        m[j][j] += b.armature;
    }
    Square(m)
}

/// Recursive Newton–Euler inverse dynamics in base coordinates: the joint torques
/// for velocities `qd` and accelerations `qdd` under gravity `g` (m/s², along −z),
/// armature torques Jm·G²·q̈ included.
fn rne<const N: usize>(
    bodies: &[Body; N],
    frames: &Frames<N>,
    qd: &[f64; N],
    qdd: &[f64; N],
    g: f64,
) -> [f64; N] {
    // Outward: velocities and accelerations of each link; the base accelerates
    // upward at g, which puts gravity on every link (Luh, Walker & Paul; Corke's rne).
    let mut w = Vector3::zeros();
    let mut wd = Vector3::zeros();
    let mut acc = Vector3::new(0.0, 0.0, g);
    let mut force = [Vector3::zeros(); N];
    let mut moment = [Vector3::zeros(); N];
    for i in 0..N {
        let b = &bodies[i];
        let z = &frames.axis[i];
        let w_in = w;
        w += z * qd[i];
        wd += z * qdd[i] + w_in.cross(&(z * qd[i]));
        let r = frames.origin[i] - frames.pivot[i];
        acc += wd.cross(&r) + w.cross(&w.cross(&r));
        let rc = frames.com[i] - frames.origin[i];
        let acc_c = acc + wd.cross(&rc) + w.cross(&w.cross(&rc));
        let inertia = &frames.inertia[i];
        force[i] = acc_c * b.mass;
        moment[i] = inertia * wd + w.cross(&(inertia * w));
    }
    // Inward: the wrench each joint transmits, moments about the joint's pivot.
    let mut tau = [0.0; N];
    let mut f = Vector3::zeros();
    let mut n = Vector3::zeros();
    for i in (0..N).rev() {
        let pivot = &frames.pivot[i];
        // n was about origin i (pivot of joint i+1); move it to pivot i.
        n += (frames.origin[i] - pivot).cross(&f)
            + (frames.com[i] - pivot).cross(&force[i])
            + moment[i];
        f += force[i];
        tau[i] = frames.axis[i].dot(&n) + bodies[i].armature * qdd[i];
    }
    tau
}

/// g(q) from the composite centres of mass: joint i holds the weight of links i..N,
/// τᵢ = zᵢ₋₁ · ((hᵢ − mᵢ pᵢ₋₁) × (0, 0, g)) with mᵢ their mass and hᵢ = Σ mₖ cₖ their
/// first moment. Equal to the RNE at rest, in O(N) cross products.
fn gravity_torques<const N: usize>(bodies: &[Body; N], frames: &Frames<N>, g: f64) -> [f64; N] {
    let up = Vector3::new(0.0, 0.0, g);
    let mut mass = 0.0;
    let mut first = Vector3::zeros();
    let mut tau = [0.0; N];
    for i in (0..N).rev() {
        mass += bodies[i].mass;
        first += frames.com[i] * bodies[i].mass;
        tau[i] = frames.axis[i].dot(&(first - frames.pivot[i] * mass).cross(&up));
    }
    tau
}

/// q̈ = M⁻¹ (τ − C q̇ − g) from one kinematics pass.
fn solve_forward<const N: usize>(
    bodies: &[Body; N],
    frames: &Frames<N>,
    qd: &[f64; N],
    tau: &[f64; N],
    g: f64,
) -> [f64; N] {
    let bias = rne(bodies, frames, qd, &[0.0; N], g);
    let rhs = std::array::from_fn(|j| tau[j] - bias[j]);
    crba(bodies, frames).cholesky_solve(&rhs)
}

/// Σ mₖ g zₖ over the links' centres of mass (J).
fn potential<const N: usize>(bodies: &[Body; N], frames: &Frames<N>, g: f64) -> f64 {
    bodies
        .iter()
        .zip(&frames.com)
        .map(|(b, c)| b.mass * g * c.z)
        .sum()
}
