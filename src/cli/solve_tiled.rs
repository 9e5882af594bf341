//! `gridlore solve --tile N`: the map derived tile by tile, with the whole-map
//! result. A `.npy` map is read a window at a time and a `.npy` output written
//! a window at a time (as state codes), so neither is ever whole in memory.

use super::outputs::{out, outln, print_warnings};
use super::solve::{Args, TileSide};
use gridlore::derive::DeriveError;
use gridlore::format::npy::NpyWindows;
use gridlore::format::{self, AnyMap, Format};
use gridlore::ir::Program;
use gridlore::map::evidence::Evidence;
use gridlore::map::{CategoricalMap, InMemory, MapSource, State};
use gridlore::report;
use gridlore::tile::{derive_tiles, DerivedSink, InMemorySink, NpySink, Plan, PlanError, Progress};
use std::path::Path;
use std::time::Instant;

/// Whether `path` is a `.npy` file that can be read at any offset (not a stream).
fn windowed_npy(path: &Path) -> bool {
    Format::of(path).ok() == Some(Format::Npy) && std::fs::metadata(path).is_ok_and(|m| m.is_file())
}

/// Derives the map tile by tile and reports it; `Some(map)`, read whole, when `--tile auto`
/// leaves the map to the whole-map derivation.
pub fn run(args: &Args, program: &Program, tile: TileSide) -> miette::Result<Option<AnyMap>> {
    let mut options = args.solver.options()?;
    // The map, whole in memory unless it is a `.npy` file.
    let any = if windowed_npy(&args.map) { None } else { Some(super::mapfile::read_any(&args.map)?) };
    let windows = match &any {
        None => Some(NpyWindows::open(&args.map)?),
        Some(_) => None,
    };
    let (width, height) = match (&any, &windows) {
        (Some(m), _) => (m.width(), m.height()),
        (None, Some(w)) => (w.width(), w.height()),
        (None, None) => return Err(miette::miette!("internal error: the map was not opened")),
    };
    // The limit bounds the tiles in flight; a map read whole takes its share first.
    let map_bytes = match &any {
        Some(AnyMap::Categorical(m)) => gridlore::ground::estimate::map_bytes(m),
        Some(AnyMap::Mass(m)) => gridlore::ground::estimate::map_bytes(&gridlore::map::categorize(m)),
        None => 0,
    };
    let tile_memory = options.memory_limit.map(|l| l.saturating_sub(map_bytes));
    let plan = match tile {
        TileSide::Cells(side) => Plan::new(program, width, height, side)?,
        TileSide::Auto => {
            let threads = gridlore::solve::threads_or_cores(options.solve.threads);
            match Plan::balanced(program, width, height, threads, tile_memory) {
                Ok(Some(plan)) => plan,
                Ok(None) | Err(PlanError::Unbounded { .. }) => {
                    return Ok(Some(match any {
                        Some(any) => any,
                        None => super::mapfile::read_any(&args.map)?,
                    }))
                }
                Err(e) => return Err(e.into()),
            }
        }
    };
    let whole: Option<(CategoricalMap, Option<Evidence>)> = any.map(|any| match any {
        AnyMap::Categorical(m) => (m, None),
        AnyMap::Mass(m) => (gridlore::map::categorize(&m), Some(Evidence::of_masses(&m))),
    });
    let in_memory = whole.as_ref().map(|(map, evidence)| InMemory { map, evidence: evidence.as_ref() });
    let source: &dyn MapSource = match (&in_memory, &windows) {
        (Some(m), _) => m,
        (None, Some(w)) => w,
        (None, None) => return Err(miette::miette!("internal error: the map was not opened")),
    };
    let frame = args.frame.frame_for(format::read_frame(&args.map, width, height)?)?;
    if let Some((map, _)) = &whole {
        gridlore::derive::check_size(map, options.memory_limit).map_err(DeriveError::from)?;
    }
    options.memory_limit = tile_memory;
    let streamed = args.output.as_deref().filter(|o| Format::of(o).ok() == Some(Format::Npy));
    let (mut to_file, mut to_memory) = match streamed {
        Some(out) => (Some(NpySink::create(out, width, height)?), None),
        None => (None, Some(InMemorySink(CategoricalMap::filled(width, height, State::Unknown)))),
    };
    let sink: &mut dyn DerivedSink = match (&mut to_file, &mut to_memory) {
        (Some(f), _) => f,
        (None, Some(m)) => m,
        (None, None) => return Err(miette::miette!("internal error: no output")),
    };
    let bar = super::progress::bar(plan.len() as u64, "{bar:30} {pos}/{len} tiles {msg} {elapsed}");
    let progress = |p: Progress| match p {
        Progress::Tiles(done, _) => bar.set_position(done as u64),
        Progress::Border(0, n) => bar.set_message(format!("· {n} clusters across tile borders")),
        Progress::Border(..) => {}
    };
    let start = Instant::now();
    let tiled = derive_tiles(program, source, &plan, &options, sink, &progress);
    bar.finish_and_clear();
    let tiled = tiled?;
    let seconds = start.elapsed().as_secs_f64();
    let t = Instant::now();
    if let Some(sink) = to_file {
        sink.finish(frame.as_ref())?;
    }
    // Not in memory when written a window at a time.
    let derived = to_memory.map_or_else(|| CategoricalMap::filled(0, 0, State::Unknown), |m| m.0);
    let fused = whole.as_ref().map(|(m, e)| (m, e.as_ref()));
    let mut d = tiled.derivation(program, fused, derived, options.certify)?;
    d.stats.seconds.solve = seconds;
    if streamed.is_none() {
        if let Some(out) = &args.output {
            print_warnings(&format::write_categorical(out, &d.derived, frame.as_ref())?);
        }
    }
    if let Some(picture) = &args.picture {
        // Written a window at a time, the derived map is read back to be drawn.
        let derived = match streamed {
            // Still in its temporary file until the command's outputs are renamed together.
            // (only a `.npy` is written a window at a time).
            Some(out) => format::npy::read_any(&gridlore::format::output::Batch::staged(out))?,
            None => AnyMap::Categorical(d.derived.clone()),
        };
        super::render::write_picture(picture, &derived, args.scale, true)?;
    }
    let write = t.elapsed().as_secs_f64();
    if args.json {
        outln!("{}", report::solve_json_of(&tiled.counts, &d, write))?;
    } else {
        out!("{}", report::solve_text_of(&args.map.display().to_string(), &tiled.counts, &d, write))?;
        outln!(
            "tiled: {} tiles of {} × {} cells (halo {}), {} components across tile borders in {} clusters",
            plan.len(),
            plan.tile,
            plan.tile,
            plan.halo,
            tiled.border_components,
            tiled.clusters
        )?;
        for out in args.output.iter().chain(&args.picture) {
            outln!("wrote {}", out.display())?;
        }
    }
    Ok(None)
}
