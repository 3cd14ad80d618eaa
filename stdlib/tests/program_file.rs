//! The program's file forms: JSON and binary read back to the same program,
//! a file without its trajectory reads with the one its pulses command, and
//! a damaged binary file is refused with a reason (never a panic, never an
//! allocation of what a corrupt length claims).

use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::profile::Profile;
use pmo_stdlib::program::{BinaryError, FORMAT_VERSION, PulseProgram};
use pmo_stdlib::reference::{fig3_path, paper_card, paper_robot};

/// fig3 after a goto: a path move (with λ) and a joint move.
fn fig3() -> PulseProgram {
    let mut c = MotionCompiler::new(paper_robot(), paper_card()).unwrap();
    let path = fig3_path().unwrap();
    c.goto_point(&path.start()).unwrap();
    c.move_path(&path, Profile::TimeOptimal).unwrap();
    c.finish()
}

fn binary(p: &PulseProgram, with_trajectory: bool) -> Vec<u8> {
    let mut bytes = Vec::new();
    p.write_binary(&mut bytes, with_trajectory).unwrap();
    bytes
}

fn read_binary(bytes: &[u8]) -> Result<PulseProgram, BinaryError> {
    PulseProgram::read_binary(bytes, bytes.len() as u64)
}

fn json(p: &PulseProgram, with_trajectory: bool) -> Vec<u8> {
    let mut text = Vec::new();
    p.write_json(&mut text, with_trajectory).unwrap();
    text
}

#[test]
fn binary_and_json_read_back_the_same_program() {
    let p = fig3();
    for with_trajectory in [true, false] {
        let from_json = PulseProgram::read_json(&json(&p, with_trajectory)[..]).unwrap();
        let from_binary = read_binary(&binary(&p, with_trajectory)).unwrap();
        // (Not assert_eq: a difference would print two whole programs.)
        assert!(from_binary == from_json, "trajectory: {with_trajectory}");
    }
    assert!(read_binary(&binary(&p, true)).unwrap() == p);
}

#[test]
fn the_streamed_json_is_what_to_json_gives() {
    let p = fig3();
    assert_eq!(String::from_utf8(json(&p, true)).unwrap(), p.to_json());
    let mut csv = Vec::new();
    p.write_csv(&mut csv).unwrap();
    assert_eq!(String::from_utf8(csv).unwrap(), p.to_csv());
}

#[test]
fn without_a_trajectory_the_pulses_give_the_plan_within_a_pulse() {
    let p = fig3();
    let text = json(&p, false);
    assert!(!String::from_utf8_lossy(&text).contains("\"trajectory\""));
    let back = PulseProgram::read_json(&text[..]).unwrap();
    assert_eq!(
        (back.runs.clone(), back.cycles()),
        (p.runs.clone(), p.cycles())
    );
    assert_eq!(back.trajectory.len(), p.trajectory.len());
    // One pulse of the coarsest axis, in radians.
    let pulse = p
        .header
        .axes
        .iter()
        .map(|a| 1.0 / a.pulses_per_rad().abs())
        .fold(0.0, f64::max);
    for (planned, rebuilt) in p.trajectory.iter().zip(&back.trajectory) {
        assert!(
            (planned.t - rebuilt.t).abs() < 1e-9,
            "{} {}",
            planned.t,
            rebuilt.t
        );
        for j in 0..3 {
            assert!(
                (planned.q[j] - rebuilt.q[j]).abs() <= pulse,
                "{planned:?} {rebuilt:?}"
            );
        }
        assert_eq!(rebuilt.lambda, None);
    }
}

#[test]
fn a_truncated_binary_file_is_refused_at_every_length() {
    let bytes = binary(&fig3(), true);
    // Every cut through the fixed part, then a sample of the rest.
    let cuts = (0..64).chain((64..bytes.len()).step_by(997));
    for cut in cuts {
        match read_binary(&bytes[..cut]) {
            Err(BinaryError::Truncated(_) | BinaryError::Length { .. }) => {}
            other => panic!("cut at {cut}: {other:?}"),
        }
    }
}

#[test]
fn a_corrupt_binary_file_says_what_is_wrong() {
    let good = binary(&fig3(), true);
    let with = |at: usize, patch: &[u8]| {
        let mut b = good.clone();
        b[at..at + patch.len()].copy_from_slice(patch);
        read_binary(&b).unwrap_err()
    };
    assert!(matches!(with(0, b"{\"summ"), BinaryError::Magic));
    let newer = with(8, &(FORMAT_VERSION + 1).to_le_bytes()).to_string();
    assert!(newer.contains("use a newer pmo"), "{newer}");
    assert!(matches!(with(12, &[2, 0, 0, 0]), BinaryError::Flags(2)));
    // A settings length of 2⁶⁴ − 1: refused against the file size, not allocated.
    let huge = with(16, &u64::MAX.to_le_bytes());
    assert!(matches!(huge, BinaryError::Length { .. }), "{huge}");
    assert!(matches!(with(24, b"[[["), BinaryError::Meta(_)));
    let mut trailing = good.clone();
    trailing.push(0);
    assert!(matches!(
        read_binary(&trailing),
        Err(BinaryError::Trailing(1))
    ));
}

#[test]
fn a_binary_run_count_past_the_file_is_not_allocated() {
    let good = binary(&fig3(), false);
    let meta_len = u64::from_le_bytes(good[16..24].try_into().unwrap()) as usize;
    let runs_at = 24 + meta_len;
    let mut b = good.clone();
    b[runs_at..runs_at + 8].copy_from_slice(&(u64::MAX / 16).to_le_bytes());
    let e = read_binary(&b).unwrap_err();
    assert!(e.to_string().contains("corrupt"), "{e}");
}
