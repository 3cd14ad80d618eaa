//! Motion statements: `__move`, `__goto`, `__goto_by`, `__wait`, `__home`,
//! `__segment_path` (a top-level `line to P` or `line by D`).
//!
//! A `speed |s| ...` closure is evaluated from Rust through [`SpeedLaw`]:
//! each sample calls the function pointer within the `__move` call's context
//! (no re-run of the script's top level), with s as a length quantity, and
//! the result must be a velocity.

use std::sync::Arc;

use pmo_stdlib::error::Located;
use pmo_stdlib::geometry::PathBuilder;
use pmo_stdlib::profile::{ConstantSpeed, EnergyLevel, Profile, SpeedLaw};
use pmo_stdlib::units::{Dim, Quantity};
use rhai::{Dynamic, EvalAltResult, FnPtr, ImmutableString, Module, NativeCallContext};

use pmo_lang::codes;

use super::error::{Res, ScriptError, number, type_mismatch};
use super::path::{ScriptPath, ScriptPoint, short_type};
use super::quantity::{as_quantity, expect};
use super::settings::MAX_BLEND;
use super::state::{MotionState, StateHandle};

/// The motion profiles a `move` accepts, for messages and completion.
pub const PROFILES: &[&str] = &["cruise", "time_optimal", "constant_energy", "speed"];

/// A script closure as a speed law. The first failure is kept whole (a
/// dimension error, a throw, a sandbox limit) so the move reports it instead
/// of the planner's summary.
struct ClosureLaw<'a, 'c> {
    ctx: &'a NativeCallContext<'c>,
    f: &'a FnPtr,
    failure: Option<Box<EvalAltResult>>,
}

impl SpeedLaw for ClosureLaw<'_, '_> {
    fn speed_at(&mut self, lambda: f64) -> Result<f64, String> {
        let arg = Dynamic::from(Quantity::new(lambda, Dim::LENGTH));
        let out = self.f.call_raw(self.ctx, None, [arg]).and_then(|v| {
            let q = as_quantity(&v).ok_or_else(|| {
                ScriptError::new(
                    &codes::DIMENSION_MISMATCH,
                    &[
                        "the speed law's result",
                        "velocity",
                        &format!("a {}", short_type(&v)),
                        "return a path speed like `40 mm/s`",
                    ],
                )
                .into_rhai()
            })?;
            q.expect(Dim::VELOCITY, "the speed law's result")
                .map_err(|e| ScriptError::unit(e).into_rhai())
        });
        out.map_err(|e| {
            let msg = match ScriptError::from_rhai(&e) {
                Some(s) => s.message(),
                None => e.to_string(),
            };
            self.failure.get_or_insert(e);
            msg
        })
    }
}

fn motion_error(e: &Located, id: i64, path: Option<&ScriptPath>) -> ScriptError {
    let ids: &[i64] = path.map(|p| &*p.segment_ids).unwrap_or(&[]);
    let mut err = ScriptError::located(e, id, ids);
    if err.code.code == codes::MOVE_NOT_AT_START.code {
        // The robot is elsewhere: the fix is a goto before the move.
        err.span_id = usize::try_from(id).ok();
        if let Some(p) = path.filter(|p| !p.name.is_empty() && p.name.as_str() != "__segment") {
            err.args[2] = p.name.to_string();
        }
    }
    err
}

/// The tolerance of a move's `blend T` (`()` when the move has none: the
/// robot's `blend` applies), in metres, checked before anything is planned.
fn move_blend(blend: &Dynamic) -> Result<Option<f64>, ScriptError> {
    if blend.is_unit() {
        return Ok(None);
    }
    let t = expect(blend, Dim::LENGTH, "the blending tolerance")?;
    if !(0.0..=MAX_BLEND).contains(&t) {
        return Err(ScriptError::new(
            &codes::BAD_PROFILE_ARGUMENT,
            &[
                "blend",
                "a tolerance from 0 mm to 100 mm",
                &format!("{} mm", number(t * 1e3)),
                "for example `blend 0.5 mm`; `blend 0 mm` stops exactly at the corners",
            ],
        ));
    }
    Ok(Some(t))
}

fn do_move(
    ctx: &NativeCallContext,
    id: i64,
    path: &Dynamic,
    profile: &str,
    arg: &Dynamic,
    clamp: bool,
    blend: &Dynamic,
) -> Result<(), Box<EvalAltResult>> {
    let p = path.clone().try_cast::<ScriptPath>().ok_or_else(|| {
        type_mismatch(
            "the target of `move`",
            "a path",
            &format!("a {}", short_type(path)),
        )
        .at(id)
    })?;
    let blend = move_blend(blend).map_err(|e| e.at(id))?;
    let mut failure = None;
    let result = StateHandle::motion(ctx, id, |s| {
        let c = s.compiler()?;
        let r = match profile {
            "cruise" => c
                .move_path_with(&p.path, Profile::Cruise, blend)
                .map(|_| ()),
            "time_optimal" => c
                .move_path_with(&p.path, Profile::TimeOptimal, blend)
                .map(|_| ()),
            "constant_energy" => {
                let energy = if arg
                    .clone()
                    .into_immutable_string()
                    .is_ok_and(|s| s == "max")
                {
                    EnergyLevel::Max
                } else {
                    EnergyLevel::Joules(expect(arg, Dim::ENERGY, "the energy of constant_energy")?)
                };
                c.move_path_with(&p.path, Profile::ConstantEnergy { energy, clamp }, blend)
                    .map(|_| ())
            }
            "speed" => {
                if let Some(f) = arg.read_lock::<FnPtr>() {
                    let mut law = ClosureLaw {
                        ctx,
                        f: &f,
                        failure: None,
                    };
                    let r = c
                        .move_path_with(
                            &p.path,
                            Profile::Speed {
                                law: &mut law,
                                clamp,
                            },
                            blend,
                        )
                        .map(|_| ());
                    failure = law.failure;
                    r
                } else {
                    let v = expect(arg, Dim::VELOCITY, "the path speed")?;
                    let mut law = ConstantSpeed(v);
                    c.move_path_with(
                        &p.path,
                        Profile::Speed {
                            law: &mut law,
                            clamp,
                        },
                        blend,
                    )
                    .map(|_| ())
                }
            }
            other => {
                return Err(ScriptError::new(
                    &codes::UNKNOWN_PROFILE,
                    &[other, &format!("the profiles are {}", PROFILES.join(", "))],
                ));
            }
        };
        r.map_err(|e| motion_error(&e, id, Some(&p)))
    });
    if let Some(f) = failure {
        // The closure's own error, located at the move.
        return Err(match ScriptError::from_rhai(&f) {
            Some(mut e) => {
                e.span_id = usize::try_from(id).ok();
                e.into_rhai()
            }
            None => match *f {
                EvalAltResult::ErrorRuntime(ref v, _) => {
                    ScriptError::say(&codes::SCRIPT_ERROR, format!("the speed law threw: {v}"))
                        .at(id)
                        .into_rhai()
                }
                _ => f,
            },
        });
    }
    result.map_err(|e| e.at(id).into_rhai())
}

fn goto(s: &mut MotionState, target: &Dynamic) -> Result<(), ScriptError> {
    if let Some(p) = target.clone().try_cast::<ScriptPath>() {
        let start = p.path.start();
        s.compiler()?
            .goto_point(&start)
            .map_err(|e| ScriptError::motion(&e.error))?;
        return Ok(());
    }
    let p = target.clone().try_cast::<ScriptPoint>().ok_or_else(|| {
        type_mismatch(
            "the target of `goto`",
            "a point or joint angles",
            &format!("a {}", short_type(target)),
        )
    })?;
    match p.as_angles() {
        Some(q) => s.compiler()?.goto_joints(q).map(|_| ()),
        None => {
            let point = p.resolve(s)?;
            s.compiler()?.goto_point(&point).map(|_| ())
        }
    }
    .map_err(|e| ScriptError::motion(&e.error))
}

/// `goto by D`: three angles are joint increments, a point an offset of
/// the wrist centre (planar or in space, as points are).
fn goto_by(s: &mut MotionState, by: &Dynamic) -> Result<(), ScriptError> {
    let what = "the increment of `goto by`";
    let expected = "joint increments (Δθ1, Δθ2, Δθ3) or a wrist-centre offset";
    let p = by
        .clone()
        .try_cast::<ScriptPoint>()
        .ok_or_else(|| type_mismatch(what, expected, &format!("a {}", short_type(by))))?;
    if let Some(dq) = p.as_angles() {
        let q = s.compiler()?.position();
        let target = [q[0] + dq[0], q[1] + dq[1], q[2] + dq[2]];
        return s
            .compiler()?
            .goto_joints(target)
            .map(|_| ())
            .map_err(|e| ScriptError::motion(&e.error));
    }
    if p.planar && p.coords[1..].iter().all(|c| c.dim == Dim::ANGLE) {
        return Err(type_mismatch(what, expected, "two angles"));
    }
    let offset = p.resolve_offset(s)?;
    let c = s.compiler()?;
    let target = c.wrist_centre() + offset;
    c.goto_point(&target)
        .map(|_| ())
        .map_err(|e| ScriptError::motion(&e.error))
}

pub fn register(m: &mut Module) {
    reg!(m, "__move", |ctx: NativeCallContext,
                       id: i64,
                       path: Dynamic,
                       profile: ImmutableString,
                       arg: Dynamic,
                       clamp: bool,
                       blend: Dynamic|
     -> Res<()> {
        do_move(&ctx, id, &path, &profile, &arg, clamp, &blend)
    });
    reg!(m, "__goto", |ctx: NativeCallContext,
                       id: i64,
                       target: Dynamic|
     -> Res<()> {
        Ok(StateHandle::motion(&ctx, id, |s| goto(s, &target)).map_err(|e| e.at(id))?)
    });
    reg!(m, "__goto_by", |ctx: NativeCallContext,
                          id: i64,
                          by: Dynamic|
     -> Res<()> {
        Ok(StateHandle::motion(&ctx, id, |s| goto_by(s, &by)).map_err(|e| e.at(id))?)
    });
    reg!(m, "__wait", |ctx: NativeCallContext,
                       id: i64,
                       t: Dynamic|
     -> Res<()> {
        Ok(StateHandle::motion(&ctx, id, |s| {
            let t = expect(&t, Dim::TIME, "the time of a wait")?;
            s.compiler()?
                .wait(t)
                .map(|_| ())
                .map_err(|e| ScriptError::motion(&e.error))
        })
        .map_err(|e| e.at(id))?)
    });
    reg!(m, "__home", |ctx: NativeCallContext, id: i64| -> Res<()> {
        Ok(StateHandle::motion(&ctx, id, |s| {
            let home = s.robot.home;
            s.compiler()?
                .goto_joints(home)
                .map(|_| ())
                .map_err(|e| ScriptError::motion(&e.error))
        })
        .map_err(|e| e.at(id))?)
    });
    reg!(m, "__segment_path", |ctx: NativeCallContext,
                               id: i64,
                               kind: ImmutableString,
                               p: Dynamic|
     -> Res<ScriptPath> {
        Ok(StateHandle::with(&ctx, |s| {
            let relative = match kind.as_str() {
                "line" => false,
                "line_by" => true,
                _ => {
                    return Err(type_mismatch(
                        "a one-segment move",
                        "`line`",
                        &format!("`{kind}`"),
                    ));
                }
            };
            let what = if relative {
                "the offset of `line by`"
            } else {
                "the end of `line to`"
            };
            let point = p
                .clone()
                .try_cast::<ScriptPoint>()
                .ok_or_else(|| type_mismatch(what, "a point", &format!("a {}", short_type(&p))))?;
            let end = if relative {
                point.resolve_offset(s)?
            } else {
                point.resolve(s)?
            };
            let start = s.compiler()?.wrist_centre();
            let end = if relative { start + end } else { end };
            let mut b = PathBuilder::new(start);
            b.line_to(end).map_err(|e| ScriptError::motion(&e.into()))?;
            let path = b.build().map_err(|e| ScriptError::motion(&e.into()))?;
            Ok(ScriptPath {
                name: "__segment".into(),
                path: Arc::new(path),
                segment_ids: vec![id].into(),
            })
        })
        .map_err(|e| e.at(id))?)
    });
}
