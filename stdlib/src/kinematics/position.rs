//! Joints 1–3 from the wrist centre: the closed form of eqs (4)–(22), in 3-D,
//! in the paper's plane (θ1 = π/2, px = −d2) and in `auto` mode.

use super::{Arm, Elbow, ElbowSide, KinematicsError, Point, Puma560};
use std::f64::consts::{FRAC_PI_2, TAU};

/// How far the cosine of eq (16) (equivalently cos β of eq (10)) may leave
/// [−1, 1] by rounding and still be clamped: at full reach R = a2 + L3 a
/// point computed by eq (3) gives cos φ = −1 ± a few ulp. Beyond this the
/// point is out of reach (1e-12 in the cosine is ~2e-13 m in R).
const COS_TOLERANCE: f64 = 1e-12;

/// The link lengths the closed form uses, and β of eqs (18)–(19).
pub(super) struct Links {
    pub a2: f64,
    pub d2: f64,
    pub a3: f64,
    pub d4: f64,
    /// √(d4² + a3²): distance from the elbow axis to the wrist centre.
    pub l3: f64,
    /// Eqs (18)–(19), the angle of the forearm offset: sin β = d4 / L3,
    /// cos β = −a3 / L3 (= |a3| / L3 as the paper writes it, a3 < 0 in Table 1;
    /// keeping the sign makes the formula right for either sign of a3).
    pub sin_beta: f64,
    pub cos_beta: f64,
}

impl Links {
    pub(super) fn of(robot: &Puma560) -> Self {
        let (a2, d2) = (robot.dh[1].a, robot.dh[1].d);
        let (a3, d4) = (robot.dh[2].a, robot.dh[3].d);
        let l3 = (a3 * a3 + d4 * d4).sqrt();
        let (sin_beta, cos_beta) = if l3 > 0.0 {
            (d4 / l3, -a3 / l3)
        } else {
            (0.0, 1.0)
        };
        Links {
            a2,
            d2,
            a3,
            d4,
            l3,
            sin_beta,
            cos_beta,
        }
    }

    /// β of eqs (18)–(19) as an angle.
    pub(super) fn beta(&self) -> f64 {
        self.sin_beta.atan2(self.cos_beta)
    }

    /// R for a given cos φ (eq (16) solved for R).
    pub(super) fn distance(&self, cos_phi: f64) -> f64 {
        (self.a2 * self.a2 + self.l3 * self.l3 - 2.0 * self.a2 * self.l3 * cos_phi)
            .max(0.0)
            .sqrt()
    }

    /// Eqs (16)–(17): cos φ and |sin φ| of the elbow angle for R², or `None`
    /// when no triangle a2, L3, R exists (beyond rounding).
    fn elbow_angle(&self, big_r2: f64) -> Option<(f64, f64)> {
        let c = (self.a2 * self.a2 + self.l3 * self.l3 - big_r2) / (2.0 * self.a2 * self.l3);
        if c.is_nan() || c.abs() > 1.0 + COS_TOLERANCE {
            return None;
        }
        let c = c.clamp(-1.0, 1.0);
        // (1 − c)(1 + c) rather than 1 − c²: no cancellation near c = ±1.
        Some((c, ((1.0 - c) * (1.0 + c)).sqrt()))
    }
}

/// The wrist centre seen from the shoulder: everything the four solutions
/// share.
struct Shoulder {
    point: Point,
    /// Eq (7): distance of the wrist centre from the shoulder's vertical line in
    /// the arm plane.
    r: f64,
    /// Eq (6) squared.
    big_r2: f64,
    /// Eqs (16)–(17): cos φ and |sin φ|.
    cos_phi: f64,
    sin_phi: f64,
    /// The paper's plane: θ1 = π/2 fixed, r = |py|.
    planar: bool,
}

impl Shoulder {
    /// Eq (4), θ1 for an ARM (π/2 in the plane: eq (4) gives it for the ARM
    /// the sign of py implies).
    fn theta1(&self, l: &Links, arm: Arm) -> f64 {
        if self.planar {
            return FRAC_PI_2;
        }
        let (px, py) = (self.point.x, self.point.y);
        let ar = arm.sign() * self.r;
        (-ar * py - px * l.d2).atan2(-ar * px + py * l.d2)
    }

    /// Eqs (20)–(22): θ3 = φ − β, with sin φ = K·|sin φ| (eq (17)).
    fn theta3(&self, l: &Links, k: f64) -> f64 {
        let (c, s) = (self.cos_phi, k * self.sin_phi);
        let s3 = s * l.cos_beta - c * l.sin_beta;
        let c3 = c * l.cos_beta + s * l.sin_beta;
        s3.atan2(c3)
    }

    /// Eq (12): θ2 = α + K·β, as the addition formulas (13)–(14).
    ///
    /// α from eqs (8)–(9): R sin α = −pz, R cos α = −ARM · r. The sine and
    /// cosine of K·β are taken from the same shoulder–elbow–wrist triangle as θ3
    /// (R cos β = a2 − L3 cos φ, which is eq (10); R sin Kβ = L3 sin φ) rather than
    /// from eq (11)'s √(1 − cos²β), which loses half the digits near full reach.
    /// That keeps θ2 consistent with θ3, so FK(IK(p)) = p to rounding.
    fn theta2(&self, l: &Links, arm: Arm, k: f64) -> f64 {
        let u = -arm.sign() * self.r; // R cos α
        let w = self.point.z; //        −R sin α
        let x = l.a2 - l.l3 * self.cos_phi; // R cos β
        let y = k * l.l3 * self.sin_phi; //   R sin(Kβ)
        (u * y - w * x).atan2(u * x + w * y)
    }

    /// The three angles of one configuration, principal values (−π, π].
    fn solve(&self, l: &Links, arm: Arm, k: f64) -> [f64; 3] {
        [
            self.theta1(l, arm),
            self.theta2(l, arm, k),
            self.theta3(l, k),
        ]
    }
}

/// One configuration for `auto`, θ2 not yet solved.
struct Candidate<T> {
    arm: Arm,
    k: f64,
    t1: f64,
    t3: f64,
    tag: T,
}

/// K = ARM · ELBOW of eqs (12)–(17).
fn k_of(arm: Arm, elbow: Elbow) -> f64 {
    arm.sign() * elbow.sign()
}

const ALL: [(Arm, Elbow); 4] = [
    (Arm::Right, Elbow::Upper),
    (Arm::Right, Elbow::Lower),
    (Arm::Left, Elbow::Upper),
    (Arm::Left, Elbow::Lower),
];

/// A joint that did not fit: index (0-based) and the angle to quote.
type Misfit = (usize, f64);

impl Puma560 {
    /// θ1..θ3 for the wrist centre `p` in the configuration (ARM, ELBOW):
    /// eqs (4)–(22), each angle taken modulo 2π into its joint's range.
    ///
    /// Errors: `NonFinite`; `OutOfReach` when no triangle a2, L3, R exists
    /// (eq (16)'s cosine outside [−1, 1] beyond 1e-12), when joint 3's travel
    /// allows neither elbow ([`reach`](Self::reach)), or when the point is
    /// closer to the axis of joint 1 than d2 (eq (7) has no real root);
    /// `Singular` at r = 0 (the left and right arm solutions meet and joint 1
    /// cannot move the wrist out of the arm plane); `JointLimit` with a
    /// configuration that would fit, if any.
    pub fn inverse_position(
        &self,
        p: &Point,
        arm: Arm,
        elbow: Elbow,
    ) -> Result<[f64; 3], KinematicsError> {
        let l = Links::of(self);
        let shoulder = self.shoulder(&l, p)?;
        let raw = shoulder.solve(&l, arm, k_of(arm, elbow));
        self.fit(&raw, &raw).map_err(|misfit| {
            let others = [
                (arm, elbow.other()),
                (arm.other(), elbow),
                (arm.other(), elbow.other()),
            ];
            self.failure(&l, &shoulder, misfit, &others)
        })
    }

    /// The paper's planar mode: θ1 = π/2, wrist centre (−d2, y, z); ARM from the
    /// sign of y (py ≥ 0: ARM = −1, as eq (4) requires for θ1 = π/2), ELBOW from
    /// the geometric `side`. Returns θ1..θ3.
    ///
    /// Check: (y, z) = (150, 350) mm, `Up` → θ2 = −130.93°, θ3 = 220.47°.
    pub fn inverse_planar(
        &self,
        y: f64,
        z: f64,
        side: ElbowSide,
    ) -> Result<[f64; 3], KinematicsError> {
        let l = Links::of(self);
        let shoulder = self.planar_shoulder(&l, y, z)?;
        let (arm, elbow) = self.planar_indicators(y, side);
        let raw = shoulder.solve(&l, arm, side.k());
        self.fit(&raw, &raw)
            .map_err(|misfit| self.failure(&l, &shoulder, misfit, &[(arm, elbow.other())]))
    }

    /// FGL's indicators for a planar point: ARM = −1 for y ≥ 0, +1 for y < 0
    /// (the paper, after eq (23)); ELBOW such that ARM · ELBOW = −1 for `Up`,
    /// +1 for `Down` (sin φ of eq (17) < 0 puts the elbow counter-clockwise of
    /// the shoulder→wrist line). For y > 0, `Up` is (Left, Upper).
    pub fn planar_indicators(&self, y: f64, side: ElbowSide) -> (Arm, Elbow) {
        let arm = if y >= 0.0 { Arm::Left } else { Arm::Right };
        let elbow = if side.k() * arm.sign() > 0.0 {
            Elbow::Upper
        } else {
            Elbow::Lower
        };
        (arm, elbow)
    }

    /// `auto`: of the four configurations inside the limits, the one nearest
    /// (max-norm over θ1..θ3) to `previous`, each angle taken modulo 2π nearest
    /// to its previous value. Errors as
    /// [`inverse_position`](Self::inverse_position); `JointLimit` (of the
    /// configuration nearest to `previous`) when none fits.
    pub fn inverse_auto(
        &self,
        p: &Point,
        previous: &[f64; 3],
    ) -> Result<([f64; 3], Arm, Elbow), KinematicsError> {
        if !previous.iter().all(|v| v.is_finite()) {
            return Err(KinematicsError::NonFinite);
        }
        let l = Links::of(self);
        let shoulder = self.shoulder(&l, p)?;
        // θ1 depends on ARM only, θ3 on K only: four solutions from two of each.
        let t1 = [
            shoulder.theta1(&l, Arm::Right),
            shoulder.theta1(&l, Arm::Left),
        ];
        let t3 = [shoulder.theta3(&l, 1.0), shoulder.theta3(&l, -1.0)];
        let candidates = ALL.map(|(arm, elbow)| {
            let k = k_of(arm, elbow);
            Candidate {
                arm,
                k,
                t1: t1[(arm == Arm::Left) as usize],
                t3: t3[(k < 0.0) as usize],
                tag: (arm, elbow),
            }
        });
        self.nearest(&l, &shoulder, &candidates, previous)
            .map(|(q, (arm, elbow))| (q, arm, elbow))
    }

    /// `auto` in the plane: of the two elbow sides inside the limits, the one
    /// nearest (max-norm) to `previous`. The side (ARM · ELBOW) only changes
    /// at a singular point, which this never forces: the nearest side is the
    /// continuous one.
    pub fn inverse_planar_auto(
        &self,
        y: f64,
        z: f64,
        previous: &[f64; 3],
    ) -> Result<([f64; 3], ElbowSide), KinematicsError> {
        if !previous.iter().all(|v| v.is_finite()) {
            return Err(KinematicsError::NonFinite);
        }
        let l = Links::of(self);
        let shoulder = self.planar_shoulder(&l, y, z)?;
        let candidates = [ElbowSide::Up, ElbowSide::Down].map(|side| {
            let (arm, _) = self.planar_indicators(y, side);
            Candidate {
                arm,
                k: side.k(),
                t1: FRAC_PI_2,
                t3: shoulder.theta3(&l, side.k()),
                tag: side,
            }
        });
        self.nearest(&l, &shoulder, &candidates, previous)
    }

    /// Eqs (6), (7), (16), (17) for a 3-D wrist centre, with the checks that
    /// no configuration can pass.
    fn shoulder(&self, l: &Links, p: &Point) -> Result<Shoulder, KinematicsError> {
        if !p.iter().all(|v| v.is_finite()) {
            return Err(KinematicsError::NonFinite);
        }
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        let d2 = l.d2.abs();
        // Eq (7) under the root, px² + py² − d2², factored against cancellation.
        let r2 = (rho - d2) * (rho + d2);
        let big_r2 = r2 + p.z * p.z; // eq (6) squared
        let (cos_phi, sin_phi) = l
            .elbow_angle(big_r2)
            .ok_or_else(|| self.out_of_reach(p, big_r2))?;
        // The rounding of r² is a few ulp of (ρ + d2)²: within it, r = 0.
        let r2_rounding = 8.0 * f64::EPSILON * (rho + d2) * (rho + d2);
        if r2 < -r2_rounding {
            // Closer to joint 1's axis than the shoulder offset d2: no θ1.
            return Err(self.out_of_reach(p, big_r2));
        }
        if r2 <= r2_rounding {
            return Err(KinematicsError::Singular {
                joint: 1,
                reason: "the wrist centre is on the line where the left and right arm solutions \
                         meet (r = 0 in eq (7)), where joint 1 cannot move it out of the arm's plane",
            });
        }
        Ok(Shoulder {
            point: *p,
            r: r2.sqrt(),
            big_r2,
            cos_phi,
            sin_phi,
            planar: false,
        })
    }

    /// The same in the plane x = −d2: r = |y| exactly, θ1 fixed, so the
    /// shoulder line y = 0 is not singular here.
    fn planar_shoulder(&self, l: &Links, y: f64, z: f64) -> Result<Shoulder, KinematicsError> {
        if !(y.is_finite() && z.is_finite()) {
            return Err(KinematicsError::NonFinite);
        }
        let point = Point::new(-l.d2, y, z);
        let big_r2 = y * y + z * z;
        let (cos_phi, sin_phi) = l
            .elbow_angle(big_r2)
            .ok_or_else(|| self.out_of_reach(&point, big_r2))?;
        Ok(Shoulder {
            point,
            r: y.abs(),
            big_r2,
            cos_phi,
            sin_phi,
            planar: true,
        })
    }

    /// Takes θ1..θ3 into their ranges, each nearest to `near`.
    fn fit(&self, raw: &[f64; 3], near: &[f64; 3]) -> Result<[f64; 3], Misfit> {
        let mut q = [0.0; 3];
        for i in 0..3 {
            let range = &self.limits[i];
            q[i] = range
                .fit(raw[i], near[i])
                .ok_or_else(|| (i, range.nearest_outside(raw[i])))?;
        }
        Ok(q)
    }

    /// The error for a configuration that does not fit: `OutOfReach` when
    /// joint 3 fits for neither K (the point is beyond [`reach`](Self::reach)),
    /// else `JointLimit` naming the first of `others` that fits.
    fn failure(
        &self,
        l: &Links,
        shoulder: &Shoulder,
        (joint, angle): Misfit,
        others: &[(Arm, Elbow)],
    ) -> KinematicsError {
        let theta3_fits = [1.0, -1.0].iter().any(|&k| {
            let t3 = shoulder.theta3(l, k);
            self.limits[2].fit(t3, t3).is_some()
        });
        if !theta3_fits {
            return self.out_of_reach(&shoulder.point, shoulder.big_r2);
        }
        let other_configuration = others.iter().copied().find(|&(arm, elbow)| {
            let raw = shoulder.solve(l, arm, k_of(arm, elbow));
            self.fit(&raw, &raw).is_ok()
        });
        let range = &self.limits[joint];
        KinematicsError::JointLimit {
            joint: joint as u8 + 1,
            angle,
            min: range.min,
            max: range.max,
            other_configuration,
        }
    }

    /// Of `candidates`, the one inside the limits nearest to `previous`; else
    /// the failure of the one nearest to it.
    ///
    /// θ1 and θ3 bound a candidate's max-norm distance from below, so θ2 (one
    /// atan2 each) is only solved for candidates that could still be nearer
    /// than the best so far: along a path, usually just the continuous one.
    fn nearest<T: Copy>(
        &self,
        l: &Links,
        shoulder: &Shoulder,
        candidates: &[Candidate<T>],
        previous: &[f64; 3],
    ) -> Result<([f64; 3], T), KinematicsError> {
        let mut bounded = [(f64::INFINITY, 0usize, 0.0, 0.0); 4];
        let mut n = 0;
        for (i, c) in candidates.iter().enumerate().take(bounded.len()) {
            let q1 = self.limits[0].fit(c.t1, previous[0]);
            let q3 = self.limits[2].fit(c.t3, previous[2]);
            if let (Some(q1), Some(q3)) = (q1, q3) {
                let bound = (q1 - previous[0]).abs().max((q3 - previous[2]).abs());
                bounded[n] = (bound, i, q1, q3);
                n += 1;
            }
        }
        let bounded = &mut bounded[..n];
        bounded.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let mut best: Option<(f64, [f64; 3], T)> = None;
        for &(bound, i, q1, q3) in bounded.iter() {
            if best.is_some_and(|(d, ..)| d <= bound) {
                break;
            }
            let c = &candidates[i];
            let t2 = shoulder.theta2(l, c.arm, c.k);
            if let Some(q2) = self.limits[1].fit(t2, previous[1]) {
                let d = bound.max((q2 - previous[1]).abs());
                if best.is_none_or(|(bd, ..)| d < bd) {
                    best = Some((d, [q1, q2, q3], c.tag));
                }
            }
        }
        if let Some((_, q, tag)) = best {
            return Ok((q, tag));
        }
        // None fits: report the candidate nearest to `previous`.
        let closest = candidates
            .iter()
            .filter_map(|c| {
                let raw = [c.t1, shoulder.theta2(l, c.arm, c.k), c.t3];
                let misfit = self.fit(&raw, previous).err()?;
                Some((wrapped_step(&raw, previous), misfit))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match closest {
            Some((_, misfit)) => Err(self.failure(l, shoulder, misfit, &[])),
            // Only with no candidates at all, which the callers never pass.
            None => Err(KinematicsError::NonFinite),
        }
    }

    fn out_of_reach(&self, p: &Point, big_r2: f64) -> KinematicsError {
        let (min_reach, max_reach) = self.reach();
        KinematicsError::OutOfReach {
            point: [p.x, p.y, p.z],
            distance: big_r2.max(0.0).sqrt(),
            min_reach,
            max_reach,
        }
    }
}

/// Max-norm distance with each angle taken modulo 2π nearest to `previous`.
fn wrapped_step(q: &[f64; 3], previous: &[f64; 3]) -> f64 {
    q.iter()
        .zip(previous)
        .map(|(a, b)| {
            let d = a - b;
            (d - TAU * (d / TAU).round()).abs()
        })
        .fold(0.0, f64::max)
}
