//! `gridlore solve`: derive a map with the exact MaxSAT optimum of the rules.

use super::frame_args::FrameArgs;
use super::memory::MemoryArgs;
use super::outputs::{ensure_outputs, print_warnings};
use super::outputs::{errln, out, outln};
use super::program::RulesArgs;
use gridlore::derive::{self, Certify, Derivation, DeriveOptions};
use gridlore::explain::strength;
use gridlore::format;
use gridlore::lower::encode::card::CardEncoding;
use gridlore::map::evidence::Evidence;
use gridlore::map::{CategoricalMap, Mass};
use gridlore::solve::sat::Backend;
use gridlore::solve::SolveOptions;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub rules: RulesArgs,
    /// The fused map (any map format; a mass map is categorized first).
    pub map: PathBuf,
    /// Write the derived map here (format by extension: .map, .png, .yaml, .npy). A `.npy`
    /// gets masses: unchanged cells keep their fused masses, changed cells masses from how
    /// much weight going back would lose (SEMANTICS §3.10).
    #[arg(short, long, value_name = "DERIVED")]
    pub output: Option<PathBuf>,
    /// Also draw the derived map as a picture to look at (`.png`, `--scale` pixels per cell, a
    /// legend under it); `-o X.png` writes the map itself, one pixel per cell, to be read back.
    #[arg(long, value_name = "PNG")]
    pub picture: Option<PathBuf>,
    /// Pixels per cell side in `--picture`.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub scale: u32,
    /// In a derived `.npy`, the keep cost at which a changed cell's state gets mass 3/4.
    #[arg(long, value_name = "K", default_value_t = gridlore::explain::strength::DEFAULT_MASS_SCALE)]
    pub mass_scale: u64,
    #[command(flatten)]
    pub frame: FrameArgs,
    #[command(flatten)]
    pub solver: SolverArgs,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Derive tile by tile, N × N cells a tile, in parallel (the result is the same as without);
    /// a `.npy` map is then read, and a `.npy` output written (as uint8 state codes), a window
    /// at a time, so that neither has to fit in memory. `auto`: the side whose tiles keep the
    /// threads busiest, or the whole map below a million cells, on one thread, or for rules over
    /// regions.
    #[arg(long, value_name = "N|auto", conflicts_with = "no_decompose", value_parser = parse_tile)]
    pub tile: Option<TileSide>,
    #[command(flatten)]
    pub bag: BagSolveArgs,
}

/// Which maps of a bag to derive, and where the derived maps go.
#[derive(clap::Args)]
pub struct BagSolveArgs {
    /// In a bag: the `nav_msgs/OccupancyGrid` topic whose messages are derived [default: /map].
    #[arg(long, value_name = "TOPIC")]
    pub topic: Option<String>,
    /// In a bag: only the last message stamped at or before TIME (seconds, as its header stamp).
    #[arg(long, value_name = "TIME", conflicts_with = "every")]
    pub at: Option<f64>,
    /// In a bag: every Nth message (the 1st, N+1st, ...) and the last.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub every: Option<u64>,
    /// In the bag `-o X.mcap` writes: the topic of the derived maps.
    #[arg(long, value_name = "TOPIC", default_value = "/map_derived")]
    pub output_topic: String,
    /// In the bag `-o X.mcap` writes: also the derived masses (belief and plausibility of occupied
    /// and empty, conflict) as a `foxglove_msgs/msg/Grid` on this topic, for Foxglove's 3D panel.
    #[arg(long, value_name = "TOPIC")]
    pub masses_topic: Option<String>,
}

/// What `--tile` asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TileSide {
    /// Tiles of this many cells a side.
    Cells(u32),
    /// The side `gridlore::tile::Plan::balanced` picks, or none.
    Auto,
}

fn parse_tile(text: &str) -> Result<TileSide, String> {
    if text == "auto" {
        return Ok(TileSide::Auto);
    }
    text.parse()
        .map(TileSide::Cells)
        .map_err(|_| format!("give a tile side in cells (e.g. 2048) or `auto`, not `{text}`"))
}

#[derive(clap::Args, Clone, Debug)]
pub struct SolverArgs {
    /// Stop after this many seconds and keep the best solution found (marked not proven).
    #[arg(long, value_name = "S")]
    pub timeout: Option<f64>,
    /// Worker threads (0: one per core). The result does not depend on it.
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub threads: usize,
    /// Cardinality encoding for count thresholds.
    #[arg(long, value_enum, default_value_t = CardEncoding::SeqCounter)]
    pub encoding: CardEncoding,
    /// Solve the whole map as one problem instead of independent components (slower; same optimum).
    #[arg(long)]
    pub no_decompose: bool,
    /// Also check the result by judging every rule at every cell of the derived map
    /// from the rules themselves, independently of grounding (slower on long windows).
    #[arg(long)]
    pub certify_rules: bool,
    /// The SAT solver under the MaxSAT loop (same optimum).
    #[arg(long, value_name = "BACKEND", default_value = "cadical", value_parser = parse_backend)]
    pub sat: Backend,
    #[command(flatten)]
    pub memory: MemoryArgs,
}

pub fn parse_backend(name: &str) -> Result<Backend, String> {
    Backend::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Backend::all().iter().map(|b| b.name()).collect();
        format!("this build has the SAT back-ends {} (BatSat needs the `batsat` feature)", names.join(", "))
    })
}

/// A number of seconds as a timeout: `None` for no timeout, also when the
/// value is beyond what the clock can add (more than about 10^11 years).
pub fn timeout_of(flag: &str, seconds: Option<f64>) -> miette::Result<Option<Duration>> {
    match seconds {
        None => Ok(None),
        Some(s) if s.is_nan() || s < 0.0 => {
            Err(miette::miette!(help = "give a number of seconds ≥ 0", "invalid {flag} `{s}`"))
        }
        Some(s) => Ok(Duration::try_from_secs_f64(s).ok()),
    }
}

/// `requested` worker threads capped at the machine's parallelism (0: one per core).
pub fn capped_threads(requested: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if requested > cores {
        errln!("warning: --threads {requested} is more than the {cores} cores here; using {cores}");
        cores
    } else {
        requested
    }
}

impl SolverArgs {
    pub fn options(&self) -> miette::Result<DeriveOptions> {
        let timeout = timeout_of("--timeout", self.timeout)?;
        Ok(DeriveOptions {
            solve: SolveOptions {
                threads: capped_threads(self.threads),
                timeout,
                decompose: !self.no_decompose,
                backend: self.sat,
            },
            encoding: self.encoding,
            memory_limit: Some(self.memory.limit()),
            certify: if self.certify_rules { Certify::Rules } else { Certify::Formulas },
            evidence: None,
        })
    }
}

pub fn run(args: Args) -> miette::Result<()> {
    let program = args.rules.load()?;
    if gridlore::format::bag::is_bag(&args.map) {
        return super::solve_bag::run(&args, program);
    }
    if args.bag.topic.is_some() || args.bag.at.is_some() || args.bag.every.is_some() {
        return Err(miette::miette!(
            help = "give a bag: a ROS 2 .mcap, .db3 or bag folder, or a ROS 1 .bag",
            "`--topic`, `--at` and `--every` choose messages of a bag, and `{}` is not one",
            args.map.display()
        ));
    }
    if let Some(out) = &args.output {
        format::Format::of(out)?;
    }
    check_picture(&args)?;
    args.frame.check()?;
    let any = match args.tile {
        None => super::mapfile::read_any(&args.map)?,
        Some(tile) => match super::solve_tiled::run(&args, &program, tile)? {
            None => return Ok(()),
            // `--tile auto` chose the whole map.
            Some(any) => any,
        },
    };
    let (map, masses) = match any {
        format::AnyMap::Categorical(m) => (m, None),
        format::AnyMap::Mass(m) => (gridlore::map::categorize(&m), Some(m)),
    };
    let frame = args.frame.frame_for(format::read_frame(&args.map, map.width(), map.height())?)?;
    derive_and_write(&args, &program, map, masses, frame, &args.map.display().to_string())
}

/// Checks `-o` and `--picture` before any work: a `.png` picture, and outputs that are none of the inputs nor one
/// file in two spellings.
pub fn check_picture(args: &Args) -> miette::Result<()> {
    let mut inputs: Vec<&Path> = vec![&args.map];
    inputs.extend(args.rules.paths());
    if let Some(picture) = &args.picture {
        super::render::ensure_png(picture)?;
    }
    let outputs: Vec<&Path> = args.output.iter().chain(&args.picture).map(PathBuf::as_path).collect();
    ensure_outputs(&outputs, &inputs)?;
    Ok(())
}

/// Derives a read map and writes what `args` ask for; `name` names the map in the summary.
pub fn derive_and_write(
    args: &Args,
    program: &gridlore::ir::Program,
    map: CategoricalMap,
    masses: Option<gridlore::map::MassMap>,
    frame: Option<gridlore::map::MapFrame>,
    name: &str,
) -> miette::Result<()> {
    let mut options = args.solver.options()?;
    options.evidence = masses.as_ref().map(|m| std::sync::Arc::new(Evidence::of_masses(m)));
    let run = with_spinner(&map, || derive::run(program, &map, &options))?;
    let d = &run.derivation;
    let t = Instant::now();
    match &args.output {
        Some(out) if format::Format::of(out)? == format::Format::Npy => {
            let fused = masses.unwrap_or_else(|| map.map(|s| Mass::categorical(*s)));
            let derived = strength::derived_masses(program, &fused, &map, &run, args.mass_scale);
            format::write_mass(out, &derived, frame.as_ref())?;
        }
        Some(out) => print_warnings(&format::write_categorical(out, &d.derived, frame.as_ref())?),
        None => {}
    }
    if let Some(picture) = &args.picture {
        super::render::write_picture(picture, &format::AnyMap::Categorical(d.derived.clone()), args.scale, true)?;
    }
    let write = t.elapsed().as_secs_f64();
    if args.json {
        outln!("{}", summary_json(&map, d, write))?;
    } else {
        out!("{}", summary_text(name, &map, d, write))?;
        for out in args.output.iter().chain(&args.picture) {
            outln!("wrote {}", out.display())?;
        }
    }
    Ok(())
}

/// A spinner on a terminal while `work` runs; nothing when stderr is piped.
pub fn with_spinner<T>(map: &CategoricalMap, work: impl FnOnce() -> T) -> T {
    let bar = super::progress::spinner("{spinner} {msg} {elapsed}").with_message(format!(
        "solving {} × {} cells",
        map.width(),
        map.height()
    ));
    let out = work();
    bar.finish_and_clear();
    out
}

pub fn summary_json(map: &CategoricalMap, d: &Derivation, write: f64) -> String {
    gridlore::report::solve_json(map, d, write)
}

pub fn summary_text(name: &str, map: &CategoricalMap, d: &Derivation, write: f64) -> String {
    gridlore::report::solve_text(name, map, d, write)
}
