//! `gridlore lsp`: the language server for editors, over standard input and
//! output (editors/README.md says what it provides).

use std::process::ExitCode;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Accepted for clients that pass it (as VS Code's does); standard input and output are the only transport.
    #[arg(long)]
    stdio: bool,
}

/// Exit code 0 when the client sent `shutdown` before `exit`, 1 otherwise (as the protocol asks).
pub fn run(args: Args) -> miette::Result<ExitCode> {
    let _ = args.stdio;
    match gridlore::lsp::serve_stdio() {
        Ok(true) => Ok(ExitCode::SUCCESS),
        Ok(false) => Ok(ExitCode::from(1)),
        Err(e) => Err(miette::miette!("the language server's standard input or output failed: {e}")),
    }
}
