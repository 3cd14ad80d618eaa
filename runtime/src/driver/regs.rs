//! The PCL-832 I/O map and word formats.
//!
//! Source: a public PCL-832 driver (C, `PCL832.cpp`), the only description found; there is no
//! official manual, so the base and the assumed status register are configurable.
//!
//! | offset | access | meaning |
//! |---|---|---|
//! | +0x00 / +0x08 / +0x10 | word write | pulses of axis 1/2/3 for the next DDA cycle: magnitude 0–4095 in bits 0–11, bit 15 = direction |
//! | +0x00 / +0x08 / +0x10 | word read | error counter of axis 1/2/3: 12-bit two's complement, sign in bit 15 |
//! | +0x02 / +0x0A / +0x12 | byte write | gain of axis 1/2/3, 0–63 |
//! | +0x04 | word write | DDA cycle time word: period = value × 0.511875 ms |
//! | +0x18 | byte write | enable the DDA cycle (after loading each cycle's pulses) |
//! | +0x1A | byte write | reset the card |
//! | +0x1C | byte read | **assumption**, not in the public source: status, bit n−1 = axis n error counter overflowed, bit 3 = DDA running |
//!
//! **Direction (assumption):** the public driver sets bit 15 for `CCW`. pmo takes a negative
//! pulse number (joint angle decreasing, for an axis with `sign` +1) as `CCW`, bit 15 set, and a
//! positive one as `CW`, bit 15 clear. If a real axis runs the wrong way, `invert` the axis.

/// Default I/O base address.
pub const DEFAULT_BASE: u16 = 0x240;
/// Pulse (write) / error counter (read) word register of each axis, offset from base.
pub const PULSE_REGISTER: [u16; 3] = [0x00, 0x08, 0x10];
/// Gain byte register of each axis, offset from base.
pub const GAIN_REGISTER: [u16; 3] = [0x02, 0x0A, 0x12];
/// DDA cycle time word, offset from base.
pub const DDA_TIME_REGISTER: u16 = 0x04;
/// Enable-DDA-cycle strobe, offset from base.
pub const ENABLE_REGISTER: u16 = 0x18;
/// Reset strobe, offset from base.
pub const RESET_REGISTER: u16 = 0x1A;
/// Assumed status byte, offset from base (see the module docs).
pub const ASSUMED_STATUS_REGISTER: u16 = 0x1C;
/// Direction bit of a pulse word (set = CCW = negative pulses).
pub const DIRECTION_BIT: u16 = 0x8000;
/// Status bit: DDA running.
pub const STATUS_DDA_RUNNING: u8 = 0x08;

/// The pulse word for a signed pulse number; `None` when |pulses| > 4095 (never written).
pub fn encode_pulses(pulses: i32) -> Option<u16> {
    let mag = pulses.unsigned_abs();
    if mag > crate::card::MAX_PULSES_PER_CYCLE {
        return None;
    }
    let dir = if pulses < 0 { DIRECTION_BIT } else { 0 };
    Some(mag as u16 | dir)
}

/// The signed pulse number of a pulse word (what the card does with it).
pub fn decode_pulses(word: u16) -> i32 {
    let mag = i32::from(word & 0x0FFF);
    if word & DIRECTION_BIT != 0 { -mag } else { mag }
}

/// The word the card returns for an error counter value (−2048..=2047): 12-bit two's
/// complement with the sign copied into bits 12–15.
pub fn encode_error(error: i32) -> u16 {
    let e = error.clamp(-2048, 2047) as i16;
    e as u16
}

/// The error counter value of a read word, as the public driver decodes it: bit 15 is the sign.
pub fn decode_error(word: u16) -> i32 {
    if word & 0x8000 != 0 {
        i32::from((word | 0xF000) as i16)
    } else {
        i32::from(word & 0x0FFF)
    }
}
