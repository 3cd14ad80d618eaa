//! Writing outputs without losing data: a file is written beside its target
//! under a temporary name and renamed over it only once complete, so a
//! failed write (disk full, file size limit) leaves the old file whole and no
//! half-written one; and no output may replace the script it came from.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A name beside `target` no other process of pmo uses at the same time.
fn temporary_beside(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "pmo".into());
    target.with_file_name(format!(".{name}.pmo-{}.tmp", std::process::id()))
}

/// The file a write to `path` lands in: a symbolic link's target.
fn resolved(path: &Path) -> PathBuf {
    fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// Streams what `write` produces to `path` through a buffer (nothing but
/// the buffer is held in memory), atomically: into a temporary file renamed
/// over `path` once complete. A path that is not a regular file
/// (`/dev/stdout`, a pipe) is written directly.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    if fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        let mut w = BufWriter::new(File::create(path)?);
        write(&mut w)?;
        return w.flush();
    }
    let target = resolved(path);
    let tmp = temporary_beside(&target);
    let written = (|| {
        let f: File = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        let mut w = BufWriter::with_capacity(1 << 16, f);
        write(&mut w)?;
        close(w.into_inner().map_err(io::IntoInnerError::into_error)?)?;
        fs::rename(&tmp, &target)
    })();
    if written.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    written
}

/// Closes `f`, reporting what closing reports: a network file system sends
/// the data at the close and only then knows the quota is exceeded, an error
/// that dropping the file ignores. Not an fsync: a compiled program is made
/// again from its script, as a compiler's output is, and a file a power cut
/// left short is refused when read (every length in it is checked); the
/// fsync was 12 ms of the 0.43 s of compiling a 2·10⁶-sample raster.
fn close(f: File) -> io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::fd::IntoRawFd;
        // SAFETY: the descriptor is owned here (taken from the File) and closed once.
        if unsafe { libc::close(f.into_raw_fd()) } != 0 {
            return Err(io::Error::last_os_error());
        }
        Ok(())
    }
    #[cfg(not(unix))]
    {
        f.sync_all()
    }
}

/// Whether `a` and `b` name the same existing file (through links, other
/// spellings or hard links).
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (fs::metadata(a), fs::metadata(b)) {
        (Ok(ma), Ok(mb)) => {
            #[cfg(unix)]
            {
                use std::os::unix::fs::MetadataExt;
                ma.dev() == mb.dev() && ma.ino() == mb.ino()
            }
            #[cfg(not(unix))]
            {
                let _ = (ma, mb);
                resolved(a) == resolved(b)
            }
        }
        _ => false,
    }
}

/// A folder beside `dir` to write a set of files into before they are moved
/// to `dir` ([`Staging::publish`]); removed with what it holds if dropped.
pub struct Staging {
    pub path: PathBuf,
}

impl Staging {
    pub fn beside(dir: &Path) -> io::Result<Staging> {
        let path = temporary_beside(dir);
        let _ = fs::remove_dir_all(&path);
        fs::create_dir_all(&path)?;
        Ok(Staging { path })
    }

    /// Moves `files` (inside the staging folder) into `dir`, keeping their
    /// names; returns their new paths.
    pub fn publish(self, files: &[PathBuf], dir: &Path) -> io::Result<Vec<PathBuf>> {
        fs::create_dir_all(dir)?;
        files
            .iter()
            .map(|f| {
                let to = dir.join(f.file_name().unwrap_or_default());
                fs::rename(f, &to).map(|()| to)
            })
            .collect()
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.path);
    }
}
