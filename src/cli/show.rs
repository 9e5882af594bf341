//! `gridlore show [RULES] [--set NAME=VALUE]...`: print the checked program
//! as the grounder sees it (parameters substituted, defaults spelt out).

use super::program::ProgramArgs;
use gridlore::check;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    program: ProgramArgs,
}

pub fn run(args: Args) -> miette::Result<()> {
    let source = args.program.read()?;
    let checked = check::load(&source.name, &source.text, &args.program.overrides)?;
    for w in checked.warnings.iter().cloned() {
        eprintln!("{:?}", source.report(w));
    }
    print!("{}", checked.program);
    Ok(())
}
