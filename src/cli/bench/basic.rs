//! `gridlore bench basic`: the paper's Table 2 on the basic office structures
//! ([`gridlore::bench::basic`]).

use crate::cli::outputs::{errln, out};
use gridlore::bench::basic::{self, artifacts, table};
use gridlore::generate::uncertainty;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Seeded repetitions per structure and level.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..))]
    seeds: u32,
    /// Folder for the table, JSON, maps, picture sheets and the plot (acc_cord.svg and .png).
    #[arg(short = 'o', long = "output", alias = "out", value_name = "DIR")]
    out: Option<PathBuf>,
    /// Rule parameter override for BK, `name=value` (repeatable); applied after the
    /// bench's default `wall_len` = half the grid width, rounded up (8 on 15 × 15).
    #[arg(long = "set", value_name = "K=V", value_parser = super::parse_override)]
    set: Vec<(String, String)>,
    /// Use the `.map` ground truths in this folder instead of the built-in structures.
    #[arg(long)]
    truth_dir: Option<PathBuf>,
}

pub fn run(args: Args) -> miette::Result<()> {
    let truths = basic::truths(args.truth_dir.as_deref())?;
    let wall_len = basic::default_wall_len(&truths);
    let overrides = basic::bk_overrides(wall_len, &args.set);
    let methods = basic::methods(&overrides)?;
    super::print_check_warnings(&methods.warnings);

    let base = uncertainty::Params::with_fraction(0.0);
    let cases = basic::cases(&truths, &uncertainty::LEVELS, args.seeds, &base);
    let bar = crate::cli::progress::bar(cases.len() as u64, "{bar:40} {pos}/{len} maps {elapsed}");
    let results = basic::run(cases, &methods.refs(), || bar.inc(1))?;
    bar.finish_and_clear();

    let rows = basic::summarise(&results);
    let text = table::report(&results, &rows, args.seeds, wall_len, &overrides);
    out!("{text}")?;
    if let Some(dir) = &args.out {
        let written = artifacts::write_all(dir, &results, &rows, &text)?;
        errln!("wrote {} files to `{}`", written.len(), dir.display());
    }
    Ok(())
}
