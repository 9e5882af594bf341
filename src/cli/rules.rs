//! `gridlore rules`: print the built-in rule program, to copy and adapt.

#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> miette::Result<()> {
    print!("{}", gridlore::OFFICE_RULES);
    Ok(())
}
