//! The `gridlore` command line: a thin layer over the library.

mod cli;

/// mimalloc rather than the system allocator: formula nodes and clauses are millions of
/// small allocations (see the allocator row of docs/BENCHMARKS.md).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    sigpipe::reset();
    cli::main()
}
