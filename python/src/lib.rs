//! The native half of the `gridlore` Python package: thin calls into the
//! gridlore library. Arrays cross as flat, C-ordered buffers (the Python half
//! makes them contiguous and picks the dtype); reports cross as the JSON the
//! command line prints, so Python sees the same fields as `--json`.

use gridlore::check::report::Record;
use gridlore::check::{self, Root};
use gridlore::derive::{self, DeriveOptions, Run};
use gridlore::format::{self, ros::Ambiguous, AnyMap, ReadOptions};
use gridlore::map::evidence::Evidence;
use gridlore::map::{CategoricalMap, Cell, Grid, MapFrame, Mass, MassMap, State};
use gridlore::Program;
use numpy::{PyArray1, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

mod bags;
mod tiles;
mod wire;

create_exception!(
    gridlore._gridlore,
    GridloreError,
    PyException,
    "Any error of gridlore; the message is its diagnostic."
);
create_exception!(gridlore._gridlore, RulesError, GridloreError, "The rule program does not parse or check.");
create_exception!(gridlore._gridlore, MapError, GridloreError, "A map cannot be read, written or taken from an array.");
create_exception!(
    gridlore._gridlore,
    DeriveError,
    GridloreError,
    "Grounding or solving failed (a hard rule the map breaks, a limit)."
);

/// The diagnostic as `gridlore check` renders it (source, labels, help), without colour.
pub(crate) fn rendered(d: &dyn miette::Diagnostic) -> String {
    let mut out = String::new();
    let handler = miette::GraphicalReportHandler::new_themed(miette::GraphicalTheme::unicode_nocolor());
    match handler.render_report(&mut out, d) {
        Ok(()) => out,
        Err(_) => d.to_string(),
    }
}

fn rules_error(e: &check::LoadFailure) -> PyErr {
    RulesError::new_err(rendered(e))
}

fn map_error(e: &format::FormatError) -> PyErr {
    MapError::new_err(rendered(e))
}

fn derive_error(e: &derive::DeriveError) -> PyErr {
    DeriveError::new_err(rendered(e))
}

/// The program: `rules` (a `.rules` text) or the paper's office rules, with `params` overrides.
pub(crate) fn program(rules: Option<&str>, params: &[(String, String)]) -> PyResult<Program> {
    let (name, text) = match rules {
        Some(text) => ("rules", text),
        None => (gridlore::OFFICE_RULES_NAME, gridlore::OFFICE_RULES),
    };
    check::load(name, text, params).map(|c| c.program).map_err(|e| rules_error(&e))
}

/// Every error and warning of a program, as `check --format json` lists them.
#[pyfunction]
#[pyo3(signature = (source, name, params))]
fn check_json(source: &str, name: &str, params: Vec<(String, String)>) -> PyResult<String> {
    let roots = [Root::text(name, source)];
    let (sources, outcome) = check::analyse_roots(&roots, &params);
    let records: Vec<Record> = match &outcome {
        Ok(checked) => checked.warnings.iter().map(|w| Record::new(w, &sources)).collect(),
        Err(failure) => failure.diagnostics().into_iter().map(|d| Record::new(d, &sources)).collect(),
    };
    serde_json::to_string(&records).map_err(|e| GridloreError::new_err(e.to_string()))
}

/// A map from an array, top row first: `(h, w)` state codes (masks 0 ∅, 1 e, 2 o, 3 Θ, as uint8
/// or float64) or `(h, w, 4)` float64 masses in the order m(∅), m(e), m(o), m(Θ).
fn map_of(array: &Bound<'_, PyAny>) -> PyResult<AnyMap> {
    // uint8 codes are taken as they are: a 20,000² map of codes is 400 MB, not 3.2 GB as float64.
    if let Ok(codes) = array.extract::<PyReadonlyArrayDyn<'_, u8>>() {
        let values = codes.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?;
        return map_from(codes.shape(), values, f64::from);
    }
    let array = array.extract::<PyReadonlyArrayDyn<'_, f64>>()?;
    let values = array.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?;
    map_from(array.shape(), values, |v| v)
}

fn map_from<T: Copy>(shape: &[usize], values: &[T], float: impl Fn(T) -> f64) -> PyResult<AnyMap> {
    let (h, w) = match shape[..] {
        [h, w] | [h, w, 4] if h > 0 && w > 0 => (h, w),
        _ => {
            return Err(MapError::new_err(format!(
                "expected an (h, w) or (h, w, 4) array with h, w ≥ 1, got {shape:?}"
            )))
        }
    };
    let too_large = || MapError::new_err(format!("a {w} × {h} map is too large"));
    let (wu, hu) = (u32::try_from(w).map_err(|_| too_large())?, u32::try_from(h).map_err(|_| too_large())?);
    if shape.len() == 2 {
        let mut cells = Vec::with_capacity(w * h);
        for (y, row) in values.chunks_exact(w).rev().enumerate() {
            for (x, &v) in row.iter().enumerate() {
                let v = float(v);
                let code = v as u8;
                if f64::from(code) != v || code > 3 {
                    return Err(MapError::new_err(format!(
                        "cell ({x},{y}) (array row {}, column {x}): state code {v} is not 0 (conflict), 1 (empty), 2 (occupied) or 3 (unknown)",
                        h - 1 - y
                    )));
                }
                cells.push(State::from_mask(code));
            }
        }
        return Grid::from_cells(wu, hu, cells).map(AnyMap::Categorical).ok_or_else(too_large);
    }
    let mut cells = Vec::with_capacity(w * h);
    for (i, row) in values.chunks_exact(4 * w).rev().enumerate() {
        for (x, m) in row.chunks_exact(4).enumerate() {
            let m = Mass([float(m[0]), float(m[1]), float(m[2]), float(m[3])]);
            let m = format::npy::accept_masses(m, false)
                .map_err(|e| MapError::new_err(format!("cell ({x},{i}) (array row {}, column {x}): {e}", h - 1 - i)))?;
            cells.push(m);
        }
    }
    Grid::from_cells(wu, hu, cells).map(AnyMap::Mass).ok_or_else(too_large)
}

/// The options of a derivation: `timeout` seconds for the whole job, `threads` (0: every core).
fn options(timeout: Option<f64>, threads: usize, evidence: Option<Evidence>) -> PyResult<DeriveOptions> {
    let mut options = DeriveOptions::default();
    options.solve.threads = threads;
    options.solve.timeout = match timeout {
        Some(t) if t.is_finite() && t >= 0.0 => Some(Duration::from_secs_f64(t)),
        Some(t) => return Err(PyValueError::new_err(format!("timeout must be a number of seconds ≥ 0, not {t}"))),
        None => None,
    };
    options.evidence = evidence.map(Arc::new);
    Ok(options)
}

/// Flat state codes of a categorical map, top row first.
pub(crate) fn codes(map: &CategoricalMap) -> Vec<u8> {
    let w = map.width() as usize;
    map.cells().chunks_exact(w.max(1)).rev().flatten().map(|s| s.mask()).collect()
}

/// Grounds, lowers and solves with the GIL released.
fn run_detached(py: Python<'_>, program: &Program, map: &CategoricalMap, options: &DeriveOptions) -> PyResult<Run> {
    py.detach(|| derive::run(program, map, options)).map_err(|e| derive_error(&e))
}

/// Derives a map: the flat derived state codes (top row first) and `solve --json`'s report.
#[pyfunction]
#[pyo3(signature = (array, rules, params, timeout, threads))]
fn derive_codes<'py>(
    py: Python<'py>,
    array: Bound<'py, PyAny>,
    rules: Option<&str>,
    params: Vec<(String, String)>,
    timeout: Option<f64>,
    threads: usize,
) -> PyResult<(Bound<'py, PyArray1<u8>>, String)> {
    let program = program(rules, &params)?;
    let (map, evidence) = format::fused(map_of(&array)?);
    let run = run_detached(py, &program, &map, &options(timeout, threads, evidence)?)?;
    let report = gridlore::report::solve_json(&map, &run.derivation, 0.0);
    Ok((PyArray1::from_vec(py, codes(&run.derivation.derived)), report))
}

/// Why cell (x, y) has its derived state: `explain --cell X,Y --json`'s object.
#[pyfunction]
#[pyo3(signature = (array, x, y, rules, params, timeout, threads, mass_scale))]
#[allow(clippy::too_many_arguments)] // one per keyword of the Python function
fn explain_json(
    py: Python<'_>,
    array: Bound<'_, PyAny>,
    x: u32,
    y: u32,
    rules: Option<&str>,
    params: Vec<(String, String)>,
    timeout: Option<f64>,
    threads: usize,
    mass_scale: u64,
) -> PyResult<String> {
    let program = program(rules, &params)?;
    let (map, evidence) = format::fused(map_of(&array)?);
    if x >= map.width() || y >= map.height() {
        return Err(PyValueError::new_err(format!(
            "cell ({x},{y}) is outside the {} × {} map (x in 0..{}, y in 0..{}, y = 0 the bottom row)",
            map.width(),
            map.height(),
            map.width(),
            map.height()
        )));
    }
    let run = run_detached(py, &program, &map, &options(timeout, threads, evidence)?)?;
    let report = gridlore::explain::explain_cell(&program, &map, &run, Cell::new(x, y), mass_scale);
    serde_json::to_string(&report).map_err(|e| GridloreError::new_err(e.to_string()))
}

/// Reads a map file: `(flat values, shape, frame)`, top row first; codes for a categorical map,
/// masses for a mass map; the frame as `(resolution, x, y, yaw)` where the format keeps one.
#[pyfunction]
#[pyo3(signature = (path, ambiguous_unknown))]
#[allow(clippy::type_complexity)] // the tuple is what the Python half unpacks
fn read_map<'py>(
    py: Python<'py>,
    path: PathBuf,
    ambiguous_unknown: bool,
) -> PyResult<(Bound<'py, PyAny>, Vec<usize>, Option<(f64, f64, f64, f64)>)> {
    let ambiguous = if ambiguous_unknown { Ambiguous::Unknown } else { Ambiguous::Conflict };
    let map = format::read_map_with(&path, &ReadOptions { ambiguous, ..ReadOptions::default() })
        .map_err(|e| map_error(&e))?;
    let (w, h) = (map.width(), map.height());
    let frame = format::read_frame(&path, w, h).map_err(|e| map_error(&e))?;
    let frame = frame.map(|f| (f.resolution, f.origin[0], f.origin[1], f.origin[2]));
    let (values, shape) = match &map {
        AnyMap::Categorical(m) => (PyArray1::from_vec(py, codes(m)).into_any(), vec![h as usize, w as usize]),
        AnyMap::Mass(m) => (PyArray1::from_vec(py, mass_values(m)).into_any(), vec![h as usize, w as usize, 4]),
    };
    Ok((values, shape, frame))
}

pub(crate) fn mass_values(m: &MassMap) -> Vec<f64> {
    let w = m.width() as usize;
    m.cells().chunks_exact(w.max(1)).rev().flatten().flat_map(|c| c.0).collect()
}

/// Writes a map file in the format of its extension; a mass array to a categorical format is
/// categorized. Returns the warnings (conflict cells a ROS map cannot hold).
#[pyfunction]
#[pyo3(signature = (path, array, frame))]
fn write_map(path: PathBuf, array: Bound<'_, PyAny>, frame: Option<(f64, f64, f64, f64)>) -> PyResult<Vec<String>> {
    let map = map_of(&array)?;
    let frame = frame.map(|(resolution, x, y, yaw)| MapFrame { resolution, origin: [x, y, yaw] });
    if let Some(f) = &frame {
        if !(f.resolution.is_finite() && f.resolution > 0.0) || f.origin.iter().any(|v| !v.is_finite()) {
            return Err(PyValueError::new_err("the frame needs a resolution > 0 and a finite origin"));
        }
    }
    let result = match (format::Format::of(&path).map_err(|e| map_error(&e))?, map) {
        (format::Format::Npy, map) => format::write_mass(&path, &map.into_mass(), frame.as_ref()).map(|()| Vec::new()),
        (_, map) => format::write_categorical(&path, &map.into_categorical(), frame.as_ref()),
    };
    result.map_err(|e| map_error(&e))
}

#[pymodule]
fn _gridlore(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(check_json, m)?)?;
    m.add_function(wrap_pyfunction!(derive_codes, m)?)?;
    m.add_function(wrap_pyfunction!(explain_json, m)?)?;
    m.add_function(wrap_pyfunction!(read_map, m)?)?;
    m.add_function(wrap_pyfunction!(write_map, m)?)?;
    m.add_function(wrap_pyfunction!(bags::read_bag_maps, m)?)?;
    m.add_function(wrap_pyfunction!(bags::bag_topics_json, m)?)?;
    m.add_function(wrap_pyfunction!(bags::derive_bag_json, m)?)?;
    tiles::register(m)?;
    m.add("GridloreError", m.py().get_type::<GridloreError>())?;
    m.add("RulesError", m.py().get_type::<RulesError>())?;
    m.add("MapError", m.py().get_type::<MapError>())?;
    m.add("DeriveError", m.py().get_type::<DeriveError>())?;
    m.add("OFFICE_RULES", gridlore::OFFICE_RULES)?;
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
