//! The `pmo` command; see [`pmo_runtime::cli`].

/// Counts heap bytes so the sandbox can bound a script's memory without
/// Rhai's per-change walks (see `pmo_runtime::engine::memory`).
#[global_allocator]
static ALLOCATOR: pmo_runtime::engine::memory::CountingAllocator =
    pmo_runtime::engine::memory::CountingAllocator;

fn main() {
    let code = std::panic::catch_unwind(pmo_runtime::cli::main).unwrap_or_else(|_| {
        eprintln!("error[E0999]: internal error: pmo panicked; please report it with the script that caused it");
        pmo_runtime::cli::EXIT_SCRIPT
    });
    std::process::exit(code);
}
