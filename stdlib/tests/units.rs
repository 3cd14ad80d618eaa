//! Units: parsing every unit name, dimension arithmetic, and the wording of
//! the errors a script author sees.

use std::cmp::Ordering;
use std::f64::consts::PI;

use pmo_stdlib::units::{Dim, Quantity, UNIT_NAMES, UnitError, parse_unit, simple_unit};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

#[track_caller]
fn unit(text: &str, value: f64, dim: Dim) {
    let q = parse_unit(text).unwrap_or_else(|e| panic!("{text}: {e}"));
    assert_eq!(q.dim, dim, "dimension of {text}");
    assert!(close(q.value, value), "{text}: {} vs {value}", q.value);
}

#[test]
fn simple_units() {
    unit("m", 1.0, Dim::LENGTH);
    unit("cm", 0.01, Dim::LENGTH);
    unit("mm", 0.001, Dim::LENGTH);
    unit("um", 1e-6, Dim::LENGTH);
    unit("µm", 1e-6, Dim::LENGTH);
    unit("μm", 1e-6, Dim::LENGTH);
    unit("in", 0.0254, Dim::LENGTH);
    unit("rad", 1.0, Dim::ANGLE);
    unit("mrad", 0.001, Dim::ANGLE);
    unit("deg", PI / 180.0, Dim::ANGLE);
    unit("°", PI / 180.0, Dim::ANGLE);
    unit("rev", 2.0 * PI, Dim::ANGLE);
    unit("s", 1.0, Dim::TIME);
    unit("ms", 0.001, Dim::TIME);
    unit("us", 1e-6, Dim::TIME);
    unit("µs", 1e-6, Dim::TIME);
    unit("min", 60.0, Dim::TIME);
    unit("kg", 1.0, Dim::MASS);
    unit("g", 0.001, Dim::MASS);
    unit("Hz", 1.0, Dim::FREQUENCY);
    unit("rpm", 2.0 * PI / 60.0, Dim::ANGULAR_VELOCITY);
    unit("J", 1.0, Dim::ENERGY);
    unit("N", 1.0, Dim::FORCE);
    unit("Nm", 1.0, Dim::TORQUE);
}

#[test]
fn compound_units() {
    unit("rad/s", 1.0, Dim::ANGULAR_VELOCITY);
    unit("rad/s^2", 1.0, Dim::ANGULAR_ACCELERATION);
    unit("rad/s²", 1.0, Dim::ANGULAR_ACCELERATION);
    unit("mm/s", 0.001, Dim::VELOCITY);
    unit("mm/s^2", 0.001, Dim::ACCELERATION);
    unit("deg/s", PI / 180.0, Dim::ANGULAR_VELOCITY);
    unit("m/s^2", 1.0, Dim::ACCELERATION);
    unit("m/s/s", 1.0, Dim::ACCELERATION);
    unit("m*s^-2", 1.0, Dim::ACCELERATION);
    unit("m·s⁻²", 1.0, Dim::ACCELERATION);
    unit("N*m", 1.0, Dim::TORQUE);
    unit("N·m", 1.0, Dim::TORQUE);
    unit("kg*m^2", 1.0, Dim::MOMENT_OF_INERTIA);
    unit("kg·m²/s²", 1.0, Dim::ENERGY);
    unit("mm^3", 1e-9, Dim::LENGTH.powi(3));
    unit("1/s", 1.0, Dim::FREQUENCY);
    unit(" rad / s^2 ", 1.0, Dim::ANGULAR_ACCELERATION);
    assert_eq!(Dim::TORQUE, Dim::ENERGY);
}

#[test]
fn every_listed_name_parses_and_is_simple() {
    for name in UNIT_NAMES {
        let q = parse_unit(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(Some(q), simple_unit(name), "{name}");
    }
    assert!(UNIT_NAMES.contains(&"mm") && UNIT_NAMES.contains(&"°"));
}

#[test]
fn angle_is_its_own_dimension() {
    let rad_s = parse_unit("rad/s").unwrap().dim;
    let mm_s = parse_unit("mm/s").unwrap().dim;
    let per_s = parse_unit("Hz").unwrap().dim;
    assert!(rad_s != mm_s && rad_s != per_s && mm_s != per_s);
}

#[test]
fn arithmetic_dimensions() {
    let len = Quantity::new(0.25, Dim::LENGTH);
    let t = Quantity::new(2.0, Dim::TIME);
    let v = len.div(t);
    assert_eq!(v.dim, Dim::VELOCITY);
    assert!(close(v.value, 0.125));
    assert_eq!(v.div(t).dim, Dim::ACCELERATION);
    assert_eq!((len * len).dim, Dim::AREA);
    assert_eq!(len.mul(t).div(t), len);
    assert_eq!(len.add(len).unwrap().value, 0.5);
    assert_eq!(len.sub(len).unwrap().value, 0.0);
    assert_eq!((-len).value, -0.25);
    assert_eq!(len.powi(2).unwrap().dim, Dim::AREA);
    assert_eq!(len.powi(-1).unwrap().dim, Dim::NONE.div(Dim::LENGTH));
    assert_eq!(len.powi(0).unwrap(), Quantity::dimensionless(1.0));
    assert_eq!(
        Quantity::new(4.0, Dim::AREA).sqrt().unwrap(),
        Quantity::new(2.0, Dim::LENGTH)
    );
    let e = Quantity::new(2.0, Dim::MASS).mul(v).mul(v);
    assert_eq!(e.dim, Dim::ENERGY);
    assert_eq!(
        len.partial_cmp_checked(len.scale(2.0)).unwrap(),
        Some(Ordering::Less)
    );
    assert_eq!(
        Dim::LENGTH.mul(Dim::ANGLE).div(Dim::TIME.powi(2)),
        Dim {
            length: 1,
            angle: 1,
            time: -2,
            mass: 0
        }
    );
}

#[test]
fn arithmetic_errors() {
    let len = Quantity::new(1.0, Dim::LENGTH);
    let t = Quantity::new(1.0, Dim::TIME);
    assert!(matches!(
        len.add(t),
        Err(UnitError::Mismatch {
            expected: Dim::LENGTH,
            found: Dim::TIME,
            ..
        })
    ));
    assert!(matches!(len.sub(t), Err(UnitError::Mismatch { .. })));
    assert!(matches!(
        len.partial_cmp_checked(t),
        Err(UnitError::Mismatch { .. })
    ));
    assert_eq!(
        Quantity::new(8.0, Dim::LENGTH.powi(3)).sqrt(),
        Err(UnitError::OddRoot {
            dim: Dim::LENGTH.powi(3)
        })
    );
    assert!(matches!(
        Quantity::new(-1.0, Dim::AREA).sqrt(),
        Err(UnitError::NegativeRoot { .. })
    ));
    assert!(matches!(
        len.powi(200),
        Err(UnitError::ExponentOverflow { .. })
    ));
    assert!(matches!(
        len.powi(i32::MIN),
        Err(UnitError::ExponentOverflow { .. })
    ));
    // Repeated squaring saturates instead of panicking; checked_mul reports it.
    let mut q = len;
    for _ in 0..10 {
        q = q * q;
    }
    assert_eq!(q.dim.length, 127);
    assert!(q.checked_mul(q).is_err());
    assert!(matches!(
        parse_unit("m^128"),
        Err(UnitError::ExponentOverflow { .. })
    ));
    assert!(matches!(
        parse_unit("m^99999999999999"),
        Err(UnitError::Syntax { .. })
    ));
}

#[test]
fn expect_and_in_unit() {
    let v = Quantity::new(0.5, Dim::ANGULAR_VELOCITY);
    assert_eq!(v.expect(Dim::ANGULAR_VELOCITY, "vmax of joint 2"), Ok(0.5));
    assert!(close(
        Quantity::new(0.25, Dim::LENGTH).in_unit("mm").unwrap(),
        250.0
    ));
    assert!(close(v.in_unit("deg/s").unwrap(), 0.5 * 180.0 / PI));
    assert!(close(
        Quantity::new(0.015, Dim::TIME).in_unit("ms").unwrap(),
        15.0
    ));
    assert!(matches!(v.in_unit("mm/s"), Err(UnitError::Mismatch { .. })));
    assert!(matches!(
        v.in_unit("furlong"),
        Err(UnitError::Unknown { .. })
    ));
    let nan = Quantity::new(f64::NAN, Dim::ANGULAR_VELOCITY);
    let err = nan
        .expect(Dim::ANGULAR_VELOCITY, "vmax of joint 2")
        .unwrap_err();
    assert!(matches!(err, UnitError::NonFinite { .. }));
    assert_eq!(
        err.to_string(),
        "vmax of joint 2 is not a number (NaN); it must be a finite number"
    );
    let inf = Quantity::new(f64::INFINITY, Dim::TIME);
    assert!(
        inf.expect(Dim::TIME, "dda")
            .unwrap_err()
            .to_string()
            .contains("infinite")
    );
}

#[test]
fn mismatch_message_names_both_dimensions() {
    let found = parse_unit("mm/s").unwrap().scale(0.5);
    let err = found
        .expect(Dim::ANGULAR_VELOCITY, "vmax of joint 2")
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "vmax of joint 2 must be an angular velocity (rad/s), found a velocity (m/s)"
    );
    let err = Quantity::new(1.0, Dim::TIME)
        .add(Quantity::new(1.0, Dim::LENGTH))
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "the right operand of `+` must be a time (s), found a length (m)"
    );
    let err = Quantity::dimensionless(3.0)
        .expect(Dim::LENGTH, "radius")
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "radius must be a length (m), found a plain number (no unit)"
    );
    let jerk = Dim::LENGTH.div(Dim::TIME.powi(3));
    let err = Quantity::new(1.0, jerk)
        .expect(Dim::ENERGY, "energy")
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "energy must be an energy or torque (J), found a quantity in m·s⁻³ (m/s^3)"
    );
}

#[test]
fn dimension_names() {
    assert_eq!(Dim::LENGTH.name(), "length");
    assert_eq!(Dim::ANGULAR_VELOCITY.name(), "angular velocity");
    assert_eq!(
        Dim::ANGULAR_ACCELERATION.to_string(),
        "angular acceleration"
    );
    assert_eq!(Dim::LENGTH.div(Dim::TIME.powi(3)).name(), "m·s⁻³");
    assert_eq!(Dim::ANGULAR_ACCELERATION.si_unit(), "rad/s^2");
    assert_eq!(Dim::ENERGY.si_unit(), "J");
    assert_eq!(Dim::NONE.div(Dim::LENGTH).si_unit(), "1/m");
    // Every si_unit spelling reads back as its dimension.
    let dims = [
        Dim::NONE,
        Dim::LENGTH,
        Dim::ANGLE,
        Dim::TIME,
        Dim::MASS,
        Dim::VELOCITY,
        Dim::ACCELERATION,
        Dim::ANGULAR_VELOCITY,
        Dim::ANGULAR_ACCELERATION,
        Dim::FREQUENCY,
        Dim::FORCE,
        Dim::ENERGY,
        Dim::MOMENT_OF_INERTIA,
        Dim::LENGTH.div(Dim::TIME.powi(3)),
        Dim::MASS.div(Dim::ANGLE).div(Dim::LENGTH.powi(2)),
        Dim {
            length: -1,
            angle: 2,
            time: 3,
            mass: -4,
        },
    ];
    for d in dims {
        let q = parse_unit(&d.si_unit()).unwrap_or_else(|e| panic!("{}: {e}", d.si_unit()));
        assert_eq!(q, Quantity::new(1.0, d), "{}", d.si_unit());
    }
}

#[test]
fn display_in_sensible_units() {
    let show = |v: f64, d: Dim| Quantity::new(v, d).to_string();
    assert_eq!(show(0.25, Dim::LENGTH), "250 mm");
    assert_eq!(show(0.666506, Dim::LENGTH), "666.506 mm");
    assert_eq!(show(0.5, Dim::ANGULAR_VELOCITY), "0.5 rad/s");
    assert_eq!(show(PI / 6.0, Dim::ANGLE), "30 deg");
    assert_eq!(show(0.015, Dim::TIME), "15 ms");
    assert_eq!(show(0.84, Dim::TIME), "840 ms");
    assert_eq!(show(2.5, Dim::TIME), "2.5 s");
    assert_eq!(show(0.04, Dim::VELOCITY), "40 mm/s");
    assert_eq!(show(2.0, Dim::ENERGY), "2 J");
    assert_eq!(show(1.0, Dim::ANGULAR_ACCELERATION), "1 rad/s^2");
    assert_eq!(show(3.0, Dim::NONE), "3");
    assert_eq!(show(0.1 + 0.2, Dim::NONE), "0.3");
    assert_eq!(show(f64::NAN, Dim::LENGTH), "NaN mm");
    assert_eq!(show(-1e-30, Dim::LENGTH), "-1e-27 mm");
    // What Display prints reads back.
    for (v, d) in [
        (0.25, Dim::LENGTH),
        (0.015, Dim::TIME),
        (0.5, Dim::ANGULAR_VELOCITY),
        (0.3, Dim::ANGLE),
    ] {
        let text = show(v, d);
        let (n, u) = text.split_once(' ').unwrap();
        let back = parse_unit(u).unwrap().scale(n.parse().unwrap());
        assert_eq!(back.dim, d);
        assert!((back.value - v).abs() < 1e-9, "{text}");
    }
}

#[test]
fn did_you_mean() {
    let suggestion = |text: &str| match parse_unit(text) {
        Err(UnitError::Unknown { suggestion, .. }) => suggestion,
        other => panic!("{text}: {other:?}"),
    };
    assert_eq!(suggestion("msec").as_deref(), Some("ms"));
    assert_eq!(suggestion("rad/sec").as_deref(), Some("s"));
    assert_eq!(suggestion("MM").as_deref(), Some("mm"));
    assert_eq!(suggestion("hz").as_deref(), Some("Hz"));
    assert_eq!(suggestion("degrees").as_deref(), Some("deg"));
    assert_eq!(suggestion("dge").as_deref(), Some("deg"));
    assert_eq!(suggestion("mmm").as_deref(), Some("mm"));
    assert_eq!(suggestion("m2").as_deref(), Some("m^2"));
    assert_eq!(suggestion("furlong"), None);
    let err = parse_unit("rad/sec").unwrap_err();
    assert_eq!(
        err,
        UnitError::Unknown {
            unit: "sec".into(),
            suggestion: Some("s".into())
        }
    );
    assert_eq!(err.to_string(), "unknown unit `sec`; did you mean `s`?");
    assert!(
        parse_unit("furlong")
            .unwrap_err()
            .to_string()
            .contains("known units include")
    );
}

#[test]
fn syntax_errors_never_panic() {
    for text in [
        "", "  ", "/", "mm/", "*s", "m^", "m^-", "m^x", "m s", "mm$", "2", "m⁻", "m//s", "^2",
        "m^2^2",
    ] {
        match parse_unit(text) {
            Err(UnitError::Syntax { .. }) => {}
            other => panic!("{text:?}: {other:?}"),
        }
    }
}

#[test]
fn serde_round_trip() {
    let q = Quantity::new(0.5, Dim::ANGULAR_VELOCITY);
    let json = serde_json::to_string(&q).unwrap();
    assert_eq!(serde_json::from_str::<Quantity>(&json).unwrap(), q);
}

proptest::proptest! {
    /// No spelling makes the unit parser panic.
    #[test]
    fn parse_never_panics(text in "[a-zA-Zµμ°0-9/*·^²³⁻ +-]{0,12}") {
        let _ = parse_unit(&text).map(|q| q.to_string());
    }

    #[test]
    fn display_never_panics(v in proptest::num::f64::ANY, l in -3i8..3, a in -3i8..3, t in -3i8..3, m in -3i8..3) {
        let q = Quantity::new(v, Dim { length: l, angle: a, time: t, mass: m });
        let _ = q.to_string();
        let _ = q.sqrt();
        let _ = q.dim.name();
    }
}
