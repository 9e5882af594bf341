//! `gridlore bench`: measurements users can run on their own machine.

mod io;

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    what: What,
}

#[derive(clap::Subcommand)]
enum What {
    /// Load, fuse, categorize and write a generated size × size mass map,
    /// against a plain read of the same file.
    Io(io::Args),
}

pub fn run(args: Args) -> miette::Result<()> {
    match args.what {
        What::Io(a) => io::run(a),
    }
}
