//! `gridlore rules`: print the built-in rule program, to copy and adapt.

use super::outputs::out;
#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> miette::Result<()> {
    out!("{}", gridlore::OFFICE_RULES)?;
    Ok(())
}
