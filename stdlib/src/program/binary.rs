//! The binary program file (`pmo compile --format binary`): the same fields
//! as the JSON ([`super::stored`]), with the per-cycle arrays — the runs and
//! the trajectory, nearly all of a long program — as fixed-size
//! little-endian records, so that 10⁷ cycles write and read at disk speed.
//! docs/program-format.md gives the layout byte by byte.
//!
//! Reading trusts no length in the file: each is checked against the bytes
//! that remain before anything is allocated for it.

use super::stored::{Stored, StoredError};
use super::{AXES, Header, MoveRecord, PulseProgram, PulseRun, SettingChange, TrajectorySample};
use std::io::{self, Read, Write};

/// The first eight bytes of a binary program: not text (so no editor or
/// script loader mistakes it for one), and a CR-LF and a ^Z that show a
/// transfer that rewrote line ends.
pub const BINARY_MAGIC: [u8; 8] = *b"\x89PMO\r\n\x1a\n";

/// Flag bit: the trajectory follows the runs.
const HAS_TRAJECTORY: u32 = 1;

/// Bytes of one run: three `i32` pulse numbers and a `u32` repeat.
const RUN_BYTES: u64 = 16;
/// Bytes of one trajectory sample: `t`, θ1–θ3, `lambda` as `f64`.
const SAMPLE_BYTES: u64 = 40;
/// Records decoded per read: bounds the buffer whatever the file holds.
const CHUNK_RECORDS: usize = 4096;

/// Why a binary program could not be read.
#[derive(Debug, thiserror::Error)]
pub enum BinaryError {
    #[error("not a pmo binary program (its first bytes are not the pmo magic)")]
    Magic,
    #[error("the file ends early: it is truncated ({0})")]
    Truncated(&'static str),
    #[error(
        "{what} would take {claimed} bytes, but only {left} remain in the file: it is truncated or corrupt"
    )]
    Length {
        what: &'static str,
        claimed: u128,
        left: u64,
    },
    #[error("unknown flags {0:#x} (written by a newer pmo?)")]
    Flags(u32),
    #[error("{0} bytes follow the end of the program: the file is corrupt")]
    Trailing(u64),
    #[error("the program's settings are corrupt: {0}")]
    Meta(serde_json::Error),
    #[error(transparent)]
    Stored(#[from] StoredError),
    #[error("{0}")]
    Io(#[from] io::Error),
}

/// The small part of the file, as JSON: everything except runs and trajectory.
#[derive(serde::Serialize, serde::Deserialize)]
struct Meta<H, S, M, C> {
    header: H,
    start: S,
    moves: M,
    changes: C,
}

impl PulseProgram {
    /// Writes the binary form to `w` (a buffered writer: records go out one by one).
    pub fn write_binary(&self, mut w: impl Write, with_trajectory: bool) -> io::Result<()> {
        let view = self.written(with_trajectory);
        let meta = serde_json::to_vec(&Meta {
            header: view.header,
            start: view.start,
            moves: view.moves,
            changes: view.changes,
        })
        .map_err(io::Error::other)?;
        w.write_all(&BINARY_MAGIC)?;
        w.write_all(&view.format.to_le_bytes())?;
        let flags = if with_trajectory { HAS_TRAJECTORY } else { 0 };
        w.write_all(&flags.to_le_bytes())?;
        w.write_all(&(meta.len() as u64).to_le_bytes())?;
        w.write_all(&meta)?;
        w.write_all(&(self.runs.len() as u64).to_le_bytes())?;
        // One write per record: four through the buffer cost as much as
        // the file system on a long program.
        for run in &self.runs {
            let mut record = [0u8; RUN_BYTES as usize];
            for (i, word) in run
                .pulses
                .iter()
                .map(|p| p.to_le_bytes())
                .chain([run.repeat.to_le_bytes()])
                .enumerate()
            {
                record[4 * i..4 * i + 4].copy_from_slice(&word);
            }
            w.write_all(&record)?;
        }
        if let Some(trajectory) = view.trajectory {
            w.write_all(&(trajectory.len() as u64).to_le_bytes())?;
            for s in trajectory {
                let lambda = s.lambda.unwrap_or(f64::NAN);
                let mut record = [0u8; SAMPLE_BYTES as usize];
                for (i, v) in [s.t, s.q[0], s.q[1], s.q[2], lambda].iter().enumerate() {
                    record[8 * i..8 * i + 8].copy_from_slice(&v.to_le_bytes());
                }
                w.write_all(&record)?;
            }
        }
        Ok(())
    }

    /// Reads a binary program of `len` bytes from `r` (a file's size: every
    /// length in it is checked against what remains).
    pub fn read_binary(r: impl Read, len: u64) -> Result<PulseProgram, BinaryError> {
        let mut r = Bounded {
            inner: r,
            left: len,
        };
        let mut magic = [0u8; 8];
        r.exact(&mut magic, "the magic")?;
        if magic != BINARY_MAGIC {
            return Err(BinaryError::Magic);
        }
        let format = r.u32("the format version")?;
        if format > super::FORMAT_VERSION {
            return Err(StoredError::NewerFormat(format).into());
        }
        let flags = r.u32("the flags")?;
        if flags & !HAS_TRAJECTORY != 0 {
            return Err(BinaryError::Flags(flags));
        }
        let meta_len = r.length("the settings", 1)?;
        let mut meta = vec![0u8; meta_len];
        r.exact(&mut meta, "the settings")?;
        let meta: Meta<Header, TrajectorySample, Vec<MoveRecord>, Vec<SettingChange>> =
            serde_json::from_slice(&meta).map_err(BinaryError::Meta)?;
        let runs = r.records("the runs", RUN_BYTES, |b| PulseRun {
            pulses: std::array::from_fn(|i| i32::from_le_bytes(word(b, i))),
            repeat: u32::from_le_bytes(word(b, AXES)),
        })?;
        let trajectory = if flags & HAS_TRAJECTORY != 0 {
            Some(r.records("the trajectory", SAMPLE_BYTES, |b| {
                let v = |i: usize| f64::from_le_bytes(b[8 * i..8 * i + 8].try_into().expect("8"));
                TrajectorySample {
                    t: v(0),
                    q: [v(1), v(2), v(3)],
                    lambda: Some(v(4)).filter(|l| !l.is_nan()),
                }
            })?)
        } else {
            None
        };
        if r.left > 0 {
            return Err(BinaryError::Trailing(r.left));
        }
        let stored = Stored {
            format,
            header: meta.header,
            start: Some(meta.start),
            runs,
            moves: meta.moves,
            changes: meta.changes,
            trajectory,
        };
        Ok(PulseProgram::try_from(stored)?)
    }

    /// Whether `prefix` (a file's first bytes) starts a binary program.
    pub fn is_binary(prefix: &[u8]) -> bool {
        prefix.starts_with(&BINARY_MAGIC)
    }
}

/// The `i`-th little-endian 32-bit word of a record.
fn word(b: &[u8], i: usize) -> [u8; 4] {
    b[4 * i..4 * i + 4].try_into().expect("4 bytes")
}

/// A reader that knows how many bytes the file still holds.
struct Bounded<R> {
    inner: R,
    left: u64,
}

impl<R: Read> Bounded<R> {
    fn exact(&mut self, buf: &mut [u8], what: &'static str) -> Result<(), BinaryError> {
        if (buf.len() as u64) > self.left {
            return Err(BinaryError::Truncated(what));
        }
        self.inner.read_exact(buf).map_err(|e| match e.kind() {
            io::ErrorKind::UnexpectedEof => BinaryError::Truncated(what),
            _ => BinaryError::Io(e),
        })?;
        self.left -= buf.len() as u64;
        Ok(())
    }

    fn u32(&mut self, what: &'static str) -> Result<u32, BinaryError> {
        let mut b = [0u8; 4];
        self.exact(&mut b, what)?;
        Ok(u32::from_le_bytes(b))
    }

    /// A count of `size`-byte items, checked to fit in what remains.
    fn length(&mut self, what: &'static str, size: u64) -> Result<usize, BinaryError> {
        let mut b = [0u8; 8];
        self.exact(&mut b, what)?;
        let count = u64::from_le_bytes(b);
        let claimed = u128::from(count) * u128::from(size);
        if claimed > u128::from(self.left) {
            return Err(BinaryError::Length {
                what,
                claimed,
                left: self.left,
            });
        }
        Ok(count as usize)
    }

    /// A counted array of fixed-size records, decoded chunk by chunk.
    fn records<T>(
        &mut self,
        what: &'static str,
        size: u64,
        decode: impl Fn(&[u8]) -> T,
    ) -> Result<Vec<T>, BinaryError> {
        let count = self.length(what, size)?;
        let size = size as usize;
        let mut out = Vec::with_capacity(count);
        let mut buf = vec![0u8; CHUNK_RECORDS * size];
        let mut remaining = count;
        while remaining > 0 {
            let n = remaining.min(CHUNK_RECORDS);
            let chunk = &mut buf[..n * size];
            self.exact(chunk, what)?;
            out.extend(chunk.chunks_exact(size).map(&decode));
            remaining -= n;
        }
        Ok(out)
    }
}
