//! `gridlore bench`: measurements users can run on their own machine.

mod basic;

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    what: What,
}

#[derive(clap::Subcommand)]
enum What {
    /// 15 × 15 office structures with 5 %, 15 % and 25 % seeded uncertainty:
    /// every method on every map, as the paper's Table 2.
    Basic(basic::Args),
}

pub fn run(args: Args) -> miette::Result<()> {
    match args.what {
        What::Basic(a) => basic::run(a),
    }
}
