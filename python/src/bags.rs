//! Bags from Python: the OccupancyGrid messages of a bag as arrays, a bag's
//! topics, and `derive_bag`, which does what `gridlore solve BAG -o X.mcap` does.

use crate::{codes, mass_values, program, rendered, DeriveError, GridloreError, MapError};
use gridlore::format::bag::grids::{read_grids, select};
use gridlore::format::bag::write::{occupancy_mcap, Stamped};
use gridlore::format::output::write_atomically;
use gridlore::format::{bag, ros::Ambiguous, AnyMap};
use gridlore::session::grids::derive_grids;
use gridlore::session::SessionOptions;
use numpy::PyArray1;
use pyo3::prelude::*;
use std::io::Write;
use std::path::PathBuf;

fn bag_error(e: &bag::BagError) -> PyErr {
    MapError::new_err(rendered(e))
}

/// One map message: `(log_time_ns, stamp_ns, frame_id, index, values, shape, (resolution, x, y, yaw))`.
type MapMessage<'py> = (i64, i64, String, u64, Bound<'py, PyAny>, Vec<usize>, (f64, f64, f64, f64));

/// The OccupancyGrid messages on `topic`, each as codes or masses (top row first) with its frame.
#[pyfunction]
#[pyo3(signature = (path, topic, ambiguous_unknown))]
pub fn read_bag_maps<'py>(
    py: Python<'py>,
    path: PathBuf,
    topic: &str,
    ambiguous_unknown: bool,
) -> PyResult<Vec<MapMessage<'py>>> {
    let ambiguous = if ambiguous_unknown { Ambiguous::Unknown } else { Ambiguous::Conflict };
    let (grids, _) = py.detach(|| read_grids(&path, topic)).map_err(|e| bag_error(&e))?;
    let mut out = Vec::with_capacity(grids.len());
    for g in grids {
        let (w, h) = (g.grid.width as usize, g.grid.height as usize);
        let map = g
            .grid
            .to_map(ambiguous)
            .ok_or_else(|| MapError::new_err(format!("message {} is an empty grid", g.index)))?;
        let (values, shape) = match &map {
            AnyMap::Categorical(m) => (PyArray1::from_vec(py, codes(m)).into_any(), vec![h, w]),
            AnyMap::Mass(m) => (PyArray1::from_vec(py, mass_values(m)).into_any(), vec![h, w, 4]),
        };
        let f = g.grid.frame();
        let frame = (f.resolution, f.origin[0], f.origin[1], f.origin[2]);
        out.push((g.log_time, g.grid.stamp, g.grid.frame_id.clone(), g.index, values, shape, frame));
    }
    Ok(out)
}

/// The topics of a bag as JSON: `[{"name", "type", "count", "start", "end"}]` (seconds), as `gridlore info --json`.
#[pyfunction]
pub fn bag_topics_json(py: Python<'_>, path: PathBuf) -> PyResult<String> {
    let topics = py.detach(|| bag::topics(&path)).map_err(|e| bag_error(&e))?;
    let seconds = |ns: i64| ns as f64 / 1e9;
    let list: Vec<serde_json::Value> = topics
        .iter()
        .map(|t| {
            serde_json::json!({
                "name": t.name,
                "type": t.type_name,
                "count": t.count,
                "start": t.span.map(|s| seconds(s.0)),
                "end": t.span.map(|s| seconds(s.1)),
            })
        })
        .collect();
    serde_json::to_string(&list).map_err(|e| GridloreError::new_err(e.to_string()))
}

/// Derives the chosen OccupancyGrid messages of a bag (a live session between messages of one
/// geometry) and writes them as an MCAP bag on `output_topic` when `output` is given; returns the
/// per-message JSON report of `gridlore solve BAG --json`.
#[pyfunction]
#[pyo3(signature = (path, output, topic, output_topic, rules, params, at, every, threads, ambiguous_unknown))]
#[allow(clippy::too_many_arguments)] // the keyword arguments of the Python wrapper
pub fn derive_bag_json(
    py: Python<'_>,
    path: PathBuf,
    output: Option<PathBuf>,
    topic: &str,
    output_topic: &str,
    rules: Option<&str>,
    params: Vec<(String, String)>,
    at: Option<f64>,
    every: Option<usize>,
    threads: usize,
    ambiguous_unknown: bool,
) -> PyResult<String> {
    let program = program(rules, &params)?;
    let ambiguous = if ambiguous_unknown { Ambiguous::Unknown } else { Ambiguous::Conflict };
    let (grids, _) = py.detach(|| read_grids(&path, topic)).map_err(|e| bag_error(&e))?;
    let chosen = select(&grids, at, every);
    if chosen.is_empty() {
        return Err(MapError::new_err(format!("no message on `{topic}` is chosen (none, or none stamped by `at`)")));
    }
    let options = SessionOptions { threads, ..SessionOptions::default() };
    let derived = py
        .detach(|| derive_grids(&program, &chosen, &options, ambiguous, &|_| {}))
        .map_err(|e| DeriveError::new_err(rendered(&e)))?;
    if let Some(out) = &output {
        let maps: Vec<Stamped<'_>> =
            derived.iter().map(|d| Stamped { grid: &d.grid, log_time: d.log_time, masses: None }).collect();
        let bytes = occupancy_mcap(output_topic, "", &maps).map_err(|e| GridloreError::new_err(e.to_string()))?;
        write_atomically(out, |w| w.write_all(&bytes))
            .map_err(|e| MapError::new_err(format!("cannot write `{}`: {e}", out.display())))?;
    }
    let messages: Vec<serde_json::Value> = derived
        .iter()
        .map(|d| {
            serde_json::json!({
                "index": d.index,
                "stamp": d.grid.stamp as f64 / 1e9,
                "width": d.grid.width,
                "height": d.grid.height,
                "changed": d.changed,
                "whole": d.whole,
                "seconds": d.seconds,
            })
        })
        .collect();
    serde_json::to_string(&messages).map_err(|e| GridloreError::new_err(e.to_string()))
}
