//! The `pmo` command; see [`pmo_runtime::cli`].

/// Counts heap bytes so the sandbox can bound a script's memory without
/// Rhai's per-change walks (see `pmo_runtime::engine::memory`).
#[global_allocator]
static ALLOCATOR: pmo_runtime::engine::memory::CountingAllocator =
    pmo_runtime::engine::memory::CountingAllocator;

fn main() {
    // A file size limit (`ulimit -f`) then makes a write fail with an error
    // pmo reports, instead of killing it halfway through writing a file.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to "ignore" before any thread starts.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
    let code = std::panic::catch_unwind(pmo_runtime::cli::main).unwrap_or_else(|_| {
        eprintln!("error[E0999]: internal error: pmo panicked; please report it with the script that caused it");
        pmo_runtime::cli::EXIT_SCRIPT
    });
    std::process::exit(code);
}
