//! Where the REPL keeps its history: `$XDG_DATA_HOME/pmo/history`, else the
//! platform's data directory (`~/.local/share/pmo/history` on Linux).

use std::path::PathBuf;

/// The history file; `None` when no data directory is known.
pub fn path() -> Option<PathBuf> {
    let data = std::env::var_os("XDG_DATA_HOME")
        .filter(|d| !d.is_empty())
        .map(PathBuf::from)
        .or_else(dirs::data_dir)?;
    Some(data.join("pmo").join("history"))
}
