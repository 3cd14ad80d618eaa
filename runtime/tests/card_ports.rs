//! The driver's exact port traffic, its word formats and its refusals.

use pmo_runtime::card::{Card, CardError};
use pmo_runtime::driver::regs::{decode_error, decode_pulses, encode_error, encode_pulses};
use pmo_runtime::driver::{
    DevPort, Immediate, NullPort, Pcl832, Pcl832Config, PortOp, RecordingPort,
};
use pmo_runtime::exec::{ExecOptions, execute};
use pmo_runtime::sim::demo::{FIG3_START, fig3_header};
use pmo_stdlib::program::{PulseProgram, TrajectorySample};

/// The driver over a recorder, its waits in the same log.
fn recorded(config: Pcl832Config) -> Pcl832<RecordingPort> {
    let port = RecordingPort::new(NullPort);
    let cycles = port.record_waits(Immediate::default());
    Pcl832::new(port, config, cycles)
}

fn three_cycles() -> PulseProgram {
    let mut p = PulseProgram::new(
        fig3_header(8),
        TrajectorySample {
            t: 0.0,
            q: FIG3_START,
            lambda: None,
        },
    );
    for pulses in [[0, 10, -5], [0, 20, -10], [0, 10, -5]] {
        p.push_cycle(pulses);
    }
    p
}

#[test]
fn three_cycle_program_writes_exactly_this() {
    use PortOp::*;
    let mut card = recorded(Pcl832Config::default());
    let options = ExecOptions {
        settle_cycles: 0,
        ..ExecOptions::default()
    };
    let report = execute(&mut card, &three_cycles(), &options).unwrap();
    assert!(report.completed(), "{}", report.summary());
    let expected = vec![
        // configure: reset, gains of axes 2 and 3, DDA word 29 (14.844 ms)
        Outb(0x25A, 0),
        Outb(0x24A, 8),
        Outb(0x252, 8),
        Outw(0x244, 29),
        // prime cycle 0 and start the DDA
        Outw(0x248, 10),
        Outw(0x250, 0x8005),
        Outb(0x258, 0),
        // cycle 0 runs: latch cycle 1, wait, read the error counters
        Outw(0x248, 20),
        Outw(0x250, 0x800A),
        Outb(0x258, 0),
        Wait,
        Inw(0x248),
        Inw(0x250),
        // cycle 1 runs: latch cycle 2
        Outw(0x248, 10),
        Outw(0x250, 0x8005),
        Outb(0x258, 0),
        Wait,
        Inw(0x248),
        Inw(0x250),
        // cycle 2, the last: zero the registers, latch nothing, so the DDA stops after it
        Outw(0x248, 0),
        Outw(0x250, 0),
        Wait,
        Inw(0x248),
        Inw(0x250),
        // leave the card safe: zero pulses, reset
        Outw(0x248, 0),
        Outw(0x250, 0),
        Outb(0x25A, 0),
    ];
    assert_eq!(card.io().ops(), expected);
}

#[test]
fn base_address_is_configurable() {
    let mut card = recorded(Pcl832Config {
        base: 0x300,
        ..Pcl832Config::default()
    });
    card.reset().unwrap();
    card.set_gain(1, 63).unwrap();
    card.load_pulses(1, -4095).unwrap();
    assert_eq!(
        card.io().ops(),
        vec![
            PortOp::Outb(0x31A, 0),
            PortOp::Outb(0x302, 63),
            PortOp::Outw(0x300, 0x8FFF)
        ]
    );
}

#[test]
fn refused_arguments_never_reach_a_port() {
    let mut card = recorded(Pcl832Config::default());
    assert!(matches!(
        card.load_pulses(2, 4096),
        Err(CardError::PulsesOutOfRange {
            axis: 2,
            pulses: 4096,
            max: 4095
        })
    ));
    assert!(card.load_pulses(2, -5000).is_err());
    assert!(matches!(
        card.set_gain(3, 64),
        Err(CardError::GainOutOfRange { .. })
    ));
    assert!(matches!(
        card.set_gain(4, 1),
        Err(CardError::NoSuchAxis { axis: 4 })
    ));
    assert!(card.set_dda_time(0).is_err());
    assert!(matches!(card.enable_dda(), Err(CardError::NotReady(_))));
    assert!(matches!(card.wait_cycle(), Err(CardError::NotReady(_))));
    assert!(card.io().ops().is_empty(), "{:?}", card.io().ops());
}

#[test]
fn pulse_and_error_words() {
    assert_eq!(encode_pulses(0), Some(0));
    assert_eq!(encode_pulses(4095), Some(0x0FFF));
    assert_eq!(encode_pulses(-1), Some(0x8001));
    assert_eq!(encode_pulses(4096), None);
    for p in [-4095, -1, 0, 1, 77, 4095] {
        assert_eq!(decode_pulses(encode_pulses(p).unwrap()), p);
    }
    for e in -2048..=2047 {
        assert_eq!(decode_error(encode_error(e)), e);
    }
    // The public driver's decoding: bit 15 is the sign, bits 0–11 the two's complement value.
    assert_eq!(decode_error(0x8FFB), -5);
    assert_eq!(decode_error(0x0005), 5);
    assert_eq!(decode_error(0x07FF), 2047);
}

#[test]
fn missing_dev_port_is_a_clear_error() {
    let err = DevPort::open_path("/nonexistent/port").err().unwrap();
    match &err {
        CardError::NotPermitted { what, hint } => {
            assert!(what.contains("does not exist"));
            assert!(hint.contains("simulator"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn unprivileged_dev_port_says_what_to_do() {
    // As root (or where /dev/port is missing) this says something else; both are clear errors.
    match DevPort::open() {
        Ok(_) => {}
        Err(CardError::NotPermitted { hint, .. }) => {
            assert!(
                hint.contains("root") || hint.contains("simulator"),
                "{hint}"
            )
        }
        Err(other) => panic!("unexpected {other:?}"),
    }
}
