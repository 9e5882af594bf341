//! `gridlore solve BAG --topic /map [--at TIME | --every N] -o derived.mcap`: the
//! OccupancyGrid messages of a bag derived one after another, a live session
//! carried from a message to the next while the geometry stays (only what
//! changed is derived again), and the derived maps written as a bag on
//! `/map_derived` with the input's stamps, frame, resolution and origin.
//! `-o X.yaml` (or any map format) takes one message as `solve` takes a map.

use super::mapfile::read_options;
use super::outputs::{ensure_not_input, errln, outln, print_warnings};
use super::solve::{check_picture, derive_and_write, Args};
use gridlore::format::bag::grids::{self, read_grids, GridMessage};
use gridlore::format::bag::write::{occupancy_mcap, Stamped};
use gridlore::format::output::write_atomically;
use gridlore::format::{self, AnyMap};
use gridlore::ir::Program;
use gridlore::map::{categorize, CategoricalMap};
use gridlore::session::grids::{derive_grids, DerivedGrid};
use gridlore::session::SessionOptions;
use miette::IntoDiagnostic;
use std::io::Write;
use std::path::Path;

/// Whether `path` asks for a bag: `.mcap`.
fn is_mcap(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("mcap"))
}

/// The messages `--at` or `--every` select (all of them without either).
fn select<'a>(grids: &'a [GridMessage], args: &Args, bag: &Path) -> miette::Result<Vec<&'a GridMessage>> {
    let every = args.bag.every.map(|n| usize::try_from(n).unwrap_or(usize::MAX));
    let chosen = grids::select(grids, args.bag.at, every);
    match args.bag.at {
        Some(at) if chosen.is_empty() => Err(miette::miette!(
            help = "`gridlore info` on the bag shows its time span",
            "`{}`: no message on the topic is stamped at or before {at} s",
            bag.display()
        )),
        _ => Ok(chosen),
    }
}

/// A message's map as the rules read it: states, and masses when it has grades.
fn map_of(g: &GridMessage, bag: &Path) -> miette::Result<(CategoricalMap, Option<gridlore::map::MassMap>)> {
    let any = g.grid.to_map(read_options().ambiguous).ok_or_else(|| {
        miette::miette!(
            "`{}`: message {} is an empty grid ({} × {} cells)",
            bag.display(),
            g.index,
            g.grid.width,
            g.grid.height
        )
    })?;
    Ok(match any {
        AnyMap::Categorical(m) => (m, None),
        AnyMap::Mass(m) => (categorize(&m), Some(m)),
    })
}

pub fn run(args: &Args, program: Program) -> miette::Result<()> {
    let topic = args.bag.topic.as_deref().unwrap_or("/map");
    let mut inputs: Vec<&Path> = vec![&args.map];
    inputs.extend(args.rules.paths());
    if let Some(out) = &args.output {
        ensure_not_input(out, &inputs)?;
        if !is_mcap(out) {
            format::Format::of(out)?;
        }
    }
    check_picture(args)?;
    if args.bag.masses_topic.is_some() && !args.output.as_deref().is_some_and(is_mcap) {
        return Err(miette::miette!("`--masses-topic` is a topic of the bag `-o X.mcap` writes"));
    }
    if args.tile.is_some() {
        return Err(miette::miette!(
            "`--tile` derives one large map; a bag's maps are derived whole, one message after another"
        ));
    }
    let (grids, _) = read_grids(&args.map, topic)?;
    let chosen = select(&grids, args, &args.map)?;
    if chosen.is_empty() {
        return Err(miette::miette!("`{}`: topic `{topic}` holds no message", args.map.display()));
    }
    let many_out = args.output.as_deref().is_some_and(is_mcap);
    if !many_out && (chosen.len() > 1 || args.picture.is_some() && chosen.len() > 1) {
        return match &args.output {
            Some(out) => Err(miette::miette!(
                help = "choose one with `--at TIME`, or write them all to a bag: `-o derived.mcap`",
                "`{}` holds one map and topic `{topic}` has {} messages",
                out.display(),
                chosen.len()
            )),
            None => derive_all(args, program, topic, &chosen),
        };
    }
    if !many_out {
        let g = chosen[0];
        let (map, masses) = map_of(g, &args.map)?;
        let frame = args.frame.frame_for(Some(g.grid.frame()))?;
        let name = format!("{} {topic} message {}", args.map.display(), g.index);
        return derive_and_write(args, &program, map, masses, frame, &name);
    }
    derive_all(args, program, topic, &chosen)
}

/// The derived masses of one message (SEMANTICS §3.10), from a whole derivation: the keep costs need its model.
fn derived_masses(args: &Args, program: &Program, g: &GridMessage) -> miette::Result<gridlore::map::MassMap> {
    let (map, masses) = map_of(g, &args.map)?;
    let mut options = args.solver.options()?;
    options.evidence = masses.as_ref().map(|m| std::sync::Arc::new(gridlore::map::evidence::Evidence::of_masses(m)));
    let run = gridlore::derive::run(program, &map, &options)?;
    let fused = masses.unwrap_or_else(|| map.map(|s| gridlore::map::Mass::categorical(*s)));
    Ok(gridlore::explain::strength::derived_masses(program, &fused, &map, &run, args.mass_scale))
}

/// Derives every chosen message with a live session and writes the bag (`-o X.mcap`) if asked.
fn derive_all(args: &Args, program: Program, topic: &str, chosen: &[&GridMessage]) -> miette::Result<()> {
    let options = SessionOptions::of(&args.solver.options()?);
    let bar = super::progress::bar(chosen.len() as u64, "{msg} {wide_bar} {pos}/{len} maps").with_message("deriving");
    let derived =
        derive_grids(&program, chosen, &options, read_options().ambiguous, &|done| bar.set_position(done as u64))
            .map_err(|e| miette::Report::new(e).wrap_err(format!("`{}` topic `{topic}`", args.map.display())))?;
    bar.finish_and_clear();
    let masses = match &args.bag.masses_topic {
        Some(_) => chosen.iter().map(|g| derived_masses(args, &program, g)).collect::<miette::Result<Vec<_>>>()?,
        None => Vec::new(),
    };
    if let Some(path) = &args.output {
        let maps: Vec<Stamped<'_>> = derived
            .iter()
            .enumerate()
            .map(|(i, d)| Stamped { grid: &d.grid, log_time: d.log_time, masses: masses.get(i) })
            .collect();
        let masses_topic = args.bag.masses_topic.as_deref().unwrap_or_default();
        let bytes = occupancy_mcap(&args.bag.output_topic, masses_topic, &maps)
            .map_err(|e| miette::miette!("cannot encode the derived maps as MCAP: {e}"))?;
        write_atomically(path, |w| w.write_all(&bytes))
            .map_err(|error| format::FormatError::Write { path: path.clone(), error })?;
    }
    let conflicts: usize = derived.iter().map(|d| d.conflicts).sum();
    if conflicts > 0 {
        print_warnings(&[format!(
            "{conflicts} conflict cell(s) written as unknown (−1): ROS maps have no conflict value"
        )]);
    }
    let stamp = |d: &DerivedGrid| d.grid.stamp as f64 / 1e9;
    if args.json {
        let messages: Vec<serde_json::Value> = derived
            .iter()
            .map(|d| {
                serde_json::json!({
                    "index": d.index,
                    "stamp": stamp(d),
                    "width": d.grid.width,
                    "height": d.grid.height,
                    "changed": d.changed,
                    "whole": d.whole,
                    "seconds": d.seconds,
                })
            })
            .collect();
        let json = serde_json::json!({
            "bag": args.map.display().to_string(),
            "topic": topic,
            "output_topic": args.output.as_ref().map(|_| &args.bag.output_topic),
            "messages": messages,
        });
        outln!("{}", serde_json::to_string(&json).into_diagnostic()?)?;
    } else {
        for d in &derived {
            outln!(
                "{topic} message {} (stamp {:.3} s): {} × {} cells, {} changed by the rules, {} in {:.1} ms",
                d.index,
                stamp(d),
                d.grid.width,
                d.grid.height,
                d.changed,
                if d.whole { "derived whole" } else { "updated" },
                d.seconds * 1000.0
            )?;
        }
        if let Some(path) = &args.output {
            errln!("wrote {} derived map(s) on `{}` to {}", derived.len(), args.bag.output_topic, path.display());
        }
    }
    Ok(())
}
