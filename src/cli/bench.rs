//! `gridlore bench`: measurements users can run on their own machine.

mod basic;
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
    /// 15 × 15 office structures with 5 %, 15 % and 25 % seeded uncertainty:
    /// every method on every map, as the paper's Table 2.
    Basic(basic::Args),
}

pub fn run(args: Args) -> miette::Result<()> {
    match args.what {
        What::Io(a) => io::run(a),
        What::Basic(a) => basic::run(a),
    }
}
