//! Points and paths as script values.
//!
//! `__pt(y, z)` is a planar point, placed in the robot's plane when it is
//! used (so a `plane` setting applies to every point); `__pt(x, y, z)` is a
//! point in space. A `path` block builds a `PathDraft` segment by segment
//! and finishes it into a [`ScriptPath`], which remembers the span id of each
//! segment's statement so planner errors point at the segment.

use std::sync::Arc;

use pmo_stdlib::geometry::{ArcSpec, Path, PathBuilder, Point, Turn};
use pmo_stdlib::units::{Dim, Quantity};
use rhai::{Dynamic, ImmutableString, Module, NativeCallContext};

use pmo_lang::codes;

use super::error::{Res, ScriptError, type_mismatch};
use super::quantity::as_quantity;
use super::state::{MotionState, StateHandle};

/// A point literal: two coordinates (y, z) in the robot's plane, or (x, y, z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScriptPoint {
    /// x, y, z as written (quantities; lengths when it is resolved); x is unused when planar.
    pub coords: [Quantity; 3],
    /// Written as (y, z): the point lies in the robot's plane `plane_x`.
    pub planar: bool,
}

impl ScriptPoint {
    fn from_point(p: &Point) -> Self {
        let l = |v: f64| Quantity::new(v, Dim::LENGTH);
        ScriptPoint {
            coords: [l(p.x), l(p.y), l(p.z)],
            planar: false,
        }
    }

    /// The point in metres in the base frame.
    pub fn resolve(&self, state: &MotionState) -> Result<Point, ScriptError> {
        let names = ["x", "y", "z"];
        // Static, not formatted per point: a raster's points are most of
        // its script's time.
        let what = [
            "the x coordinate of a point",
            "the y coordinate of a point",
            "the z coordinate of a point",
        ];
        let mut v = [0.0; 3];
        for (i, c) in self.coords.iter().enumerate() {
            if self.planar && i == 0 {
                v[0] = state.plane_x;
                continue;
            }
            if c.dim != Dim::LENGTH {
                return Err(ScriptError::new(
                    &codes::POINT_NOT_LENGTH,
                    &[names[i], &c.dim.described()],
                ));
            }
            v[i] = c.expect(Dim::LENGTH, what[i]).map_err(ScriptError::unit)?;
        }
        if self.planar && state.in_space() {
            return Err(ScriptError::new(
                &codes::POINT_DIMENSION,
                &[
                    "2",
                    "space (joint 1 is on a card axis)",
                    "write the point as (x, y, z)",
                ],
            ));
        }
        Ok(Point::new(v[0], v[1], v[2]))
    }

    /// The point as an offset from where something is, in metres: a planar
    /// (Δy, Δz) moves in the robot's plane (Δx = 0).
    pub fn resolve_offset(&self, state: &MotionState) -> Result<Point, ScriptError> {
        let p = self.resolve(state)?;
        Ok(if self.planar {
            Point::new(0.0, p.y, p.z)
        } else {
            p
        })
    }

    /// Joint angles, if all three coordinates are angles (`home (90 deg, -90 deg, 180 deg)`).
    pub fn as_angles(&self) -> Option<[f64; 3]> {
        (!self.planar && self.coords.iter().all(|c| c.dim == Dim::ANGLE))
            .then(|| self.coords.map(|c| c.value))
    }
}

fn coord(v: &Dynamic, which: &str) -> Result<Quantity, ScriptError> {
    as_quantity(v).ok_or_else(|| {
        ScriptError::new(
            &codes::POINT_NOT_LENGTH,
            &[which, &format!("a {}", short_type(v))],
        )
    })
}

pub(crate) fn short_type(v: &Dynamic) -> String {
    if v.is::<ScriptPath>() {
        "path".into()
    } else if v.is::<ScriptPoint>() {
        "point".into()
    } else if v.is::<Quantity>() {
        "quantity".into()
    } else if v.is_int() || v.is_float() {
        "number".into()
    } else if v.is_string() {
        "string".into()
    } else if v.is_unit() {
        "nothing (`()`)".into()
    } else if v.is_bool() {
        "bool".into()
    } else if v.is_array() {
        "array".into()
    } else if v.is_map() {
        "object map".into()
    } else if v.is_fnptr() {
        "function".into()
    } else {
        v.type_name().rsplit("::").next().unwrap_or("?").into()
    }
}

/// A finished path with the span id of each segment's statement.
#[derive(Debug, Clone)]
pub struct ScriptPath {
    /// The name the `path` block gave it.
    pub name: ImmutableString,
    /// The geometry: segments with their arc length λ, metres.
    pub path: Arc<Path>,
    /// Span id of the statement of each segment, for diagnostics that point at it.
    pub segment_ids: Arc<[i64]>,
}

/// A path being built by its `path` block.
#[derive(Debug, Clone)]
pub(crate) struct PathDraft {
    name: ImmutableString,
    builder: Option<PathBuilder>,
    segment_ids: Vec<i64>,
}

fn turn(word: &str) -> Result<Turn, ScriptError> {
    match word {
        "cw" => Ok(Turn::Cw),
        "ccw" => Ok(Turn::Ccw),
        other => Err(type_mismatch(
            "the turning direction of an arc",
            "`cw` or `ccw`",
            &format!("`{other}`"),
        )),
    }
}

fn point_arg(v: &Dynamic, what: &str) -> Result<ScriptPoint, ScriptError> {
    v.clone().try_cast::<ScriptPoint>().ok_or_else(|| {
        type_mismatch(
            what,
            "a point like (150 mm, 350 mm)",
            &format!("a {}", short_type(v)),
        )
    })
}

impl PathDraft {
    fn builder(&mut self) -> Result<&mut PathBuilder, ScriptError> {
        self.builder
            .as_mut()
            .ok_or_else(|| ScriptError::new(&codes::SEGMENT_BEFORE_FROM, &[]))
    }

    fn segment(
        &mut self,
        ctx: &NativeCallContext,
        id: i64,
        end: &Dynamic,
        spec: impl FnOnce(&MotionState) -> Result<Option<ArcSpec>, ScriptError>,
    ) -> Result<(), ScriptError> {
        let (end, spec) = StateHandle::with(ctx, |s| {
            Ok((
                point_arg(end, "the end of a segment")?.resolve(s)?,
                spec(s)?,
            ))
        })
        .map_err(|e| e.at(id))?;
        self.segment_to(id, end, spec)
    }

    /// `line by D;`: a line from where the path is to there plus D.
    fn line_by(
        &mut self,
        ctx: &NativeCallContext,
        id: i64,
        by: &Dynamic,
    ) -> Result<(), ScriptError> {
        let offset = StateHandle::with(ctx, |s| {
            point_arg(by, "the offset of `line by`")?.resolve_offset(s)
        })
        .map_err(|e| e.at(id))?;
        let start = self.builder().map_err(|e| e.at(id))?.current();
        self.segment_to(id, start + offset, None)
    }

    fn segment_to(
        &mut self,
        id: i64,
        end: Point,
        spec: Option<ArcSpec>,
    ) -> Result<(), ScriptError> {
        let b = self.builder().map_err(|e| e.at(id))?;
        let r = match spec {
            None => b.line_to(end),
            Some(spec) => b.arc_to(end, spec),
        };
        r.map_err(|e| ScriptError::motion(&e.into()).at(id))?;
        self.segment_ids.push(id);
        Ok(())
    }
}

fn pt(coords: &[&Dynamic]) -> Res<ScriptPoint> {
    let planar = coords.len() == 2;
    let names: &[&str] = if planar {
        &["y", "z"]
    } else {
        &["x", "y", "z"]
    };
    let mut c = [Quantity::new(0.0, Dim::LENGTH); 3];
    for (i, v) in coords.iter().enumerate() {
        c[if planar { i + 1 } else { i }] = coord(v, names[i])?;
    }
    Ok(ScriptPoint { coords: c, planar })
}

/// Registers points, path building and path properties.
pub(crate) fn register(m: &mut Module) {
    m.set_custom_type::<ScriptPoint>("Point");
    m.set_custom_type::<ScriptPath>("Path");
    m.set_custom_type::<PathDraft>("PathDraft");
    reg!(m, "__pt", |a: Dynamic, b: Dynamic| pt(&[&a, &b]));
    reg!(m, "__pt", |a: Dynamic, b: Dynamic, c: Dynamic| pt(&[
        &a, &b, &c
    ]));
    m.set_getter_fn("x", |p: &mut ScriptPoint| -> Res<Quantity> {
        Ok(p.coords[0])
    });
    m.set_getter_fn("y", |p: &mut ScriptPoint| -> Res<Quantity> {
        Ok(p.coords[1])
    });
    m.set_getter_fn("z", |p: &mut ScriptPoint| -> Res<Quantity> {
        Ok(p.coords[2])
    });
    reg!(m, "to_string", |p: &mut ScriptPoint| -> ImmutableString {
        show_point(p).into()
    });
    reg!(m, "to_debug", |p: &mut ScriptPoint| -> ImmutableString {
        show_point(p).into()
    });

    reg!(m, "__path_new", |_id: i64, name: ImmutableString| {
        PathDraft {
            name,
            builder: None,
            segment_ids: Vec::new(),
        }
    });
    reg!(m, "__from", |ctx: NativeCallContext,
                       d: &mut PathDraft,
                       id: i64,
                       p: Dynamic|
     -> Res<()> {
        if d.builder.is_some() {
            let end = d.builder.as_ref().map(|b| b.current()).unwrap_or_default();
            let start =
                StateHandle::with(&ctx, |s| point_arg(&p, "the start of a path")?.resolve(s))
                    .map_err(|e| e.at(id))?;
            return Err(ScriptError::new(
                &codes::PATH_NOT_CONTINUOUS,
                &[&show_mm(&start), &show_mm(&end)],
            )
            .at(id)
            .into());
        }
        let start = StateHandle::with(&ctx, |s| point_arg(&p, "the start of a path")?.resolve(s))
            .map_err(|e| e.at(id))?;
        if !start.iter().all(|c| c.is_finite()) {
            return Err(ScriptError::say(
                &codes::NON_FINITE,
                "a coordinate of the start point is not a finite number",
            )
            .at(id)
            .into());
        }
        d.builder = Some(PathBuilder::new(start));
        Ok(())
    });
    reg!(m, "__line", |ctx: NativeCallContext,
                       d: &mut PathDraft,
                       id: i64,
                       p: Dynamic|
     -> Res<()> {
        Ok(d.segment(&ctx, id, &p, |_| Ok(None))?)
    });
    reg!(m, "__line_by", |ctx: NativeCallContext,
                          d: &mut PathDraft,
                          id: i64,
                          p: Dynamic|
     -> Res<()> {
        Ok(d.line_by(&ctx, id, &p)?)
    });
    reg!(m, "__arc_radius", |ctx: NativeCallContext,
                             d: &mut PathDraft,
                             id: i64,
                             p: Dynamic,
                             r: Dynamic,
                             t: ImmutableString|
     -> Res<()> {
        Ok(d.segment(&ctx, id, &p, |_| {
            let radius = super::quantity::expect(&r, Dim::LENGTH, "the radius of an arc")?;
            Ok(Some(ArcSpec::Radius {
                radius,
                turn: turn(&t)?,
            }))
        })?)
    });
    reg!(m, "__arc_center", |ctx: NativeCallContext,
                             d: &mut PathDraft,
                             id: i64,
                             p: Dynamic,
                             c: Dynamic,
                             t: ImmutableString|
     -> Res<()> {
        Ok(d.segment(&ctx, id, &p, |s| {
            let center = point_arg(&c, "the centre of an arc")?.resolve(s)?;
            Ok(Some(ArcSpec::Center {
                center,
                turn: turn(&t)?,
            }))
        })?)
    });
    reg!(m, "__arc_via", |ctx: NativeCallContext,
                          d: &mut PathDraft,
                          id: i64,
                          p: Dynamic,
                          v: Dynamic|
     -> Res<()> {
        Ok(d.segment(&ctx, id, &p, |s| {
            let via = point_arg(&v, "the via point of an arc")?.resolve(s)?;
            Ok(Some(ArcSpec::Via { via }))
        })?)
    });
    reg!(m, "__finish", |d: &mut PathDraft,
                         id: i64|
     -> Res<ScriptPath> {
        let b = d
            .builder
            .clone()
            .ok_or_else(|| ScriptError::new(&codes::EMPTY_PATH, &[&d.name]).at(id))?;
        let path = b.build().map_err(|e| match e {
            pmo_stdlib::geometry::GeometryError::EmptyPath => {
                ScriptError::new(&codes::EMPTY_PATH, &[&d.name]).at(id)
            }
            e => ScriptError::motion(&e.into()).at(id),
        })?;
        Ok(ScriptPath {
            name: d.name.clone(),
            path: Arc::new(path),
            segment_ids: d.segment_ids.clone().into(),
        })
    });
    m.set_getter_fn("start", |p: &mut ScriptPath| -> Res<ScriptPoint> {
        Ok(ScriptPoint::from_point(&p.path.start()))
    });
    m.set_getter_fn("end", |p: &mut ScriptPath| -> Res<ScriptPoint> {
        Ok(ScriptPoint::from_point(&p.path.end()))
    });
    m.set_getter_fn("length", |p: &mut ScriptPath| -> Res<Quantity> {
        Ok(Quantity::new(p.path.length(), Dim::LENGTH))
    });
    m.set_getter_fn("segments", |p: &mut ScriptPath| -> Res<i64> {
        Ok(p.path.segments().len() as i64)
    });
    m.set_getter_fn("name", |p: &mut ScriptPath| -> Res<ImmutableString> {
        Ok(p.name.clone())
    });
    reg!(m, "to_string", |p: &mut ScriptPath| -> ImmutableString {
        show_path(p).into()
    });
    reg!(m, "to_debug", |p: &mut ScriptPath| -> ImmutableString {
        show_path(p).into()
    });
}

fn show_mm(p: &Point) -> String {
    format!(
        "({:.3} mm, {:.3} mm, {:.3} mm)",
        p.x * 1e3,
        p.y * 1e3,
        p.z * 1e3
    )
}

pub(crate) fn show_point(p: &ScriptPoint) -> String {
    if p.planar {
        format!("({}, {})", p.coords[1], p.coords[2])
    } else {
        format!("({}, {}, {})", p.coords[0], p.coords[1], p.coords[2])
    }
}

pub(crate) fn show_path(p: &ScriptPath) -> String {
    format!(
        "path {} ({} segments, {})",
        p.name,
        p.path.segments().len(),
        Quantity::new(p.path.length(), Dim::LENGTH)
    )
}
