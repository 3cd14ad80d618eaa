//! `pmo completions SHELL` and `pmo man`: generated from the same clap
//! definition the command parses with, so they cannot drift from it.

use clap::CommandFactory;

use super::{Cli, EXIT_USAGE, Output};

/// The completion script for `shell` on standard output.
pub fn completions(shell: clap_complete::Shell, out: &mut Output) -> i32 {
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut Cli::command(), "pmo", &mut script);
    out.stdout.push_str(&String::from_utf8_lossy(&script));
    0
}

/// The man page, roff, on standard output.
pub fn man_page(out: &mut Output) -> i32 {
    let mut page = Vec::new();
    match clap_mangen::Man::new(Cli::command()).render(&mut page) {
        Ok(()) => {
            out.stdout.push_str(&String::from_utf8_lossy(&page));
            0
        }
        Err(e) => {
            out.stderr
                .push_str(&format!("error: cannot render the man page: {e}\n"));
            EXIT_USAGE
        }
    }
}
