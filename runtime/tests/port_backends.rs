//! Both host port backends against the emulator's exact port trace: the driver's traffic for a
//! program, recorded over the emulator, replayed through `/dev/port`'s code (on a file standing
//! in for the port space) and through `ioperm` (where this test may use it).

use std::io::Read;

use pmo_runtime::card::CardError;
use pmo_runtime::driver::{
    DevPort, IopermPort, Pcl832, Pcl832Config, Pcl832Emulator, PortIo, PortOp, RecordingPort,
};
use pmo_runtime::exec::{ExecOptions, execute};
use pmo_runtime::sim::demo::{FIG3_START, fig3_header, trapezoid_program};
use pmo_runtime::sim::{Pcl832Model, SimParams};

/// The driver's port traffic for a short move, as the emulator saw it.
fn emulator_trace() -> Vec<PortOp> {
    let program = trapezoid_program(fig3_header(8), FIG3_START, [0.0, 0.01, -0.01], 0.5, 1.0);
    let model = Pcl832Model::new(SimParams::default(), &program.header, FIG3_START);
    let port = RecordingPort::new(Pcl832Emulator::new(0x240, model));
    let cycles = port.record_waits(port.inner.stepped_cycles());
    let mut card = Pcl832::new(port, Pcl832Config::emulated(), cycles);
    let options = ExecOptions {
        settle_cycles: 2,
        ..ExecOptions::default()
    };
    assert!(execute(&mut card, &program, &options).unwrap().completed());
    card.io().ops()
}

/// Replays `ops` through `io`; every access must go through.
fn replay(io: &mut impl PortIo, ops: &[PortOp]) {
    for op in ops {
        match *op {
            PortOp::Inb(p) => drop(io.inb(p).unwrap()),
            PortOp::Outb(p, v) => io.outb(p, v).unwrap(),
            PortOp::Inw(p) => drop(io.inw(p).unwrap()),
            PortOp::Outw(p, v) => io.outw(p, v).unwrap(),
            PortOp::Wait => {}
        }
    }
}

#[test]
fn dev_port_writes_the_trace_low_byte_first() {
    let ops = emulator_trace();
    let dir = std::env::temp_dir().join(format!("pmo-devport-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let space = dir.join("port");
    std::fs::write(&space, vec![0u8; 0x400]).unwrap();
    let mut io = DevPort::open_path(space.to_str().unwrap()).unwrap();
    replay(&mut io, &ops);
    // What the bus would hold: each byte the last one written there, a word as two bytes.
    let mut expected = vec![0u8; 0x400];
    for op in &ops {
        match *op {
            PortOp::Outb(p, v) => expected[usize::from(p)] = v,
            PortOp::Outw(p, v) => {
                expected[usize::from(p)..usize::from(p) + 2].copy_from_slice(&v.to_le_bytes())
            }
            _ => {}
        }
    }
    let mut written = Vec::new();
    std::fs::File::open(&space)
        .unwrap()
        .read_to_end(&mut written)
        .unwrap();
    assert_eq!(written, expected);
    // A word reads back as it was written (low byte at the port, high byte above it).
    io.outw(0x248, 0x8A0F).unwrap();
    assert_eq!(io.inw(0x248).unwrap(), 0x8A0F);
    assert_eq!(io.inb(0x249).unwrap(), 0x8A);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ioperm_replays_the_trace_word_wide() {
    let mut io = match IopermPort::open(0x240) {
        Ok(io) => io,
        Err(CardError::NotPermitted { what, hint }) => {
            println!("skipped: ioperm is not available here: {what} ({hint})");
            return;
        }
        Err(other) => panic!("{other}"),
    };
    // Only what cannot move an arm, should a card sit at 0x240: reset, gains, the DDA word,
    // zero pulses and the reads; never a non-zero pulse word or the enable strobe.
    let safe: Vec<PortOp> = emulator_trace()
        .into_iter()
        .filter(|op| match *op {
            PortOp::Outw(p, v) => p == 0x244 || v & 0x0FFF == 0,
            PortOp::Outb(p, _) => p != 0x258,
            _ => true,
        })
        .collect();
    replay(&mut io, &safe);
    io.outb(0x25A, 0).unwrap(); // leave it reset
    // Outside the granted 32 ports: an error, not a fault of the process.
    assert!(io.outb(0x260, 0).is_err());
    assert!(
        io.inw(0x25F).is_err(),
        "a word at +0x1F reaches past the grant"
    );
    assert!(io.inb(0x23F).is_err());
}

#[test]
fn ioperm_refusal_says_why() {
    match IopermPort::open(0x240) {
        Ok(_) => println!("ioperm is permitted here; the refusal path is not reachable"),
        Err(CardError::NotPermitted { what, hint }) => {
            assert!(what.contains("ioperm"), "{what}");
            assert!(
                hint.contains("dev-port") || hint.contains("CAP_SYS_RAWIO"),
                "{hint}"
            );
        }
        Err(other) => panic!("{other}"),
    }
}
