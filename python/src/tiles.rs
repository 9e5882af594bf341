//! Tile jobs: a tiled derivation (`gridlore::tile`) cut into calls that a
//! scheduler can run on any machine that reads the map (`gridlore.dask` runs
//! them on a Dask cluster). Every input and output is a string, bytes or
//! integers, so they pickle. The plan job makes the spec every other job takes;
//! tile jobs and cluster jobs open the `.npy` map a window at a time; the
//! assembly, on the client, writes the derived `.npy` and gives the report.

use crate::wire::{decode_border, decode_tile, encode_border, encode_tile, Spec};
use crate::{derive_error, map_error, rendered, MapError, RulesError};
use gridlore::derive::Certify;
use gridlore::format::npy::NpyWindows;
use gridlore::format::{self, Format};
use gridlore::lower::encode::card::CardEncoding;
use gridlore::map::{CategoricalMap, Cell, MapFrame, MapSource, State};
use gridlore::solve::sat::Backend;
use gridlore::solve::{Deadline, SolveError};
use gridlore::tile::{self, Assembly, BorderComponent, NpySink, Plan, PlanError, Settings, Tally, TileError};
use gridlore::Program;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// The Python exception of a tiled derivation's error.
fn tile_error(e: &TileError) -> PyErr {
    match e {
        TileError::Plan(p @ PlanError::Unbounded { .. }) => RulesError::new_err(rendered(p)),
        TileError::Plan(p) => PyValueError::new_err(rendered(p)),
        TileError::Read(f) => map_error(f),
        TileError::Derive(d) => derive_error(d),
        TileError::Memory { .. } => pyo3::exceptions::PyMemoryError::new_err(rendered(e)),
    }
}

fn encoding_of(name: &str) -> PyResult<CardEncoding> {
    match name {
        "seq-counter" => Ok(CardEncoding::SeqCounter),
        "totalizer" => Ok(CardEncoding::Totalizer),
        _ => Err(PyValueError::new_err(format!("encoding must be 'seq-counter' or 'totalizer', not {name:?}"))),
    }
}

fn backend_of(name: &str) -> PyResult<Backend> {
    Backend::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Backend::all().iter().map(|b| b.name()).collect();
        PyValueError::new_err(format!("sat must be one of {}, not {name:?}", names.join(", ")))
    })
}

/// The map, which must be a `.npy` file: only those are read a window at a time.
fn open_map(path: &Path) -> PyResult<NpyWindows> {
    if Format::of(path).ok() != Some(Format::Npy) {
        return Err(MapError::new_err(format!(
            "`{}`: tile jobs read maps a window at a time from .npy files; convert it first \
             (gridlore convert MAP MAP.npy, or gridlore.write_map(\"MAP.npy\", gridlore.read_map(MAP)))",
            path.display()
        )));
    }
    NpyWindows::open(path).map_err(|e| map_error(&e))
}

/// Runs `f` on a pool of `threads` threads (0: one per core) with the GIL released.
fn detached<T: Send>(py: Python<'_>, threads: usize, f: impl FnOnce() -> Result<T, TileError> + Send) -> PyResult<T> {
    py.detach(|| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|_| TileError::from(SolveError::Threads(threads)))?;
        pool.install(f)
    })
    .map_err(|e| tile_error(&e))
}

/// A spec's program, map and solver settings, checked against each other.
struct Job {
    spec: Spec,
    program: Program,
    source: NpyWindows,
    settings: Settings,
}

impl Job {
    fn of(spec: &str) -> PyResult<Job> {
        let spec = Spec::of_json(spec).map_err(PyValueError::new_err)?;
        let program = crate::program(spec.rules.as_deref(), &spec.params)?;
        let source = open_map(&spec.map)?;
        let plan =
            Plan::new(&program, source.width(), source.height(), spec.plan.tile).map_err(|e| tile_error(&e.into()))?;
        if plan != spec.plan {
            return Err(MapError::new_err(format!(
                "`{}` changed since the job was planned: it has {} × {} cells, the plan {} × {}",
                spec.map.display(),
                source.width(),
                source.height(),
                spec.plan.width,
                spec.plan.height
            )));
        }
        if spec.levels.iter().any(|l| l.scale == 0) {
            return Err(PyValueError::new_err("the spec's priority levels have a scale 0"));
        }
        let deadline = match spec.deadline {
            None => Deadline::NONE,
            Some(at) => {
                let now = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64());
                Deadline::after(Duration::try_from_secs_f64(at - now).ok().or(Some(Duration::ZERO)))
            }
        };
        let settings = Settings { encoding: encoding_of(&spec.encoding)?, backend: backend_of(&spec.sat)?, deadline };
        Ok(Job { spec, program, source, settings })
    }
}

/// The plan job: the tiles of `map` and the priority levels every tile is solved with (which,
/// for rules at two priorities or more, takes a grounding pass over the map with every core),
/// as the spec string the other jobs take.
#[pyfunction]
#[pyo3(signature = (map, rules, params, tile, encoding, sat, threads, deadline))]
#[allow(clippy::too_many_arguments)] // one per keyword of the Python function
fn tile_plan(
    py: Python<'_>,
    map: PathBuf,
    rules: Option<String>,
    params: Vec<(String, String)>,
    tile: u32,
    encoding: String,
    sat: String,
    threads: usize,
    deadline: Option<f64>,
) -> PyResult<String> {
    let program = crate::program(rules.as_deref(), &params)?;
    encoding_of(&encoding)?;
    backend_of(&sat)?;
    if deadline.is_some_and(|d| !d.is_finite()) {
        return Err(PyValueError::new_err("the deadline must be a finite number of seconds since the epoch"));
    }
    let source = open_map(&map)?;
    let plan = Plan::new(&program, source.width(), source.height(), tile).map_err(|e| tile_error(&e.into()))?;
    let levels = detached(py, 0, || tile::levels(&program, &source, &plan))?;
    let version = env!("CARGO_PKG_VERSION").to_string();
    Ok(Spec { version, map, rules, params, plan, levels, encoding, sat, threads, deadline }.to_json())
}

/// The tile job: tile `k` of the spec's plan ground and solved, its outcome as bytes.
#[pyfunction]
fn tile_solve<'py>(py: Python<'py>, spec: &str, k: usize) -> PyResult<Bound<'py, PyBytes>> {
    let job = Job::of(spec)?;
    let plan = &job.spec.plan;
    if k >= plan.len() {
        return Err(PyValueError::new_err(format!("tile {k} of a plan of {} tiles", plan.len())));
    }
    let outcome = detached(py, job.spec.threads, || {
        tile::solve_tile(&job.program, &job.source, plan, k, &job.spec.levels, &job.settings)
    })?;
    Ok(PyBytes::new(py, &encode_tile(outcome)))
}

/// The cluster job: the border components of some clusters (cells as linear indices,
/// ascending, as `TileAssembly.clusters` lists them), as bytes.
#[pyfunction]
fn tile_solve_clusters<'py>(py: Python<'py>, spec: &str, clusters: Vec<Vec<u64>>) -> PyResult<Bound<'py, PyBytes>> {
    let job = Job::of(spec)?;
    let plan = &job.spec.plan;
    let cells = u64::from(plan.width) * u64::from(plan.height);
    if let Some(bad) =
        clusters.iter().find(|c| c.is_empty() || c.windows(2).any(|w| w[0] >= w[1]) || c[c.len() - 1] >= cells)
    {
        return Err(PyValueError::new_err(format!(
            "a cluster is a non-empty ascending list of cell indices below {cells}, not {bad:?}"
        )));
    }
    let solved: Vec<Vec<BorderComponent>> = detached(py, job.spec.threads, || {
        clusters
            .par_iter()
            .map(|c| tile::solve_cluster(&job.program, &job.source, plan, c, &job.spec.levels, &job.settings))
            .collect()
    })?;
    Ok(PyBytes::new(py, &encode_border(&solved.concat())))
}

/// Where an assembly is: taking tile results (which of them are in), then border results.
enum Stage {
    Tiles(Vec<bool>),
    Border,
}

/// The client's half: tile results in, each core written to the output as it arrives; then the
/// clusters for the second wave; border results in; `finish` applies the patches, renames the
/// output into place and gives `solve --json`'s report.
#[pyclass(module = "gridlore._gridlore")]
struct TileAssembly {
    program: Program,
    source: NpyWindows,
    plan: Plan,
    output: PathBuf,
    frame: Option<MapFrame>,
    /// Both `None` once finished.
    parts: Option<(Assembly, NpySink)>,
    stage: Stage,
}

/// Whether a result's figures are for this program's rules (a result of another spec is not).
fn fits(program: &Program, t: &Tally) -> bool {
    t.per_rule.len() == program.rules.len() && t.totals.len() == program.rules.len()
}

#[pymethods]
impl TileAssembly {
    /// Opens the map (for the fused states the patches change) and creates the output's
    /// temporary file beside `output`, which must be a `.npy` file.
    #[new]
    fn new(spec: &str, output: PathBuf) -> PyResult<TileAssembly> {
        let Job { spec, program, source, .. } = Job::of(spec)?;
        if Format::of(&output).ok() != Some(Format::Npy) {
            return Err(MapError::new_err(format!(
                "`{}`: the derived map is written a window at a time to a .npy file (uint8 state codes)",
                output.display()
            )));
        }
        if format::output::is_same_file(&output, &[&spec.map]) {
            return Err(MapError::new_err(format!("`{}` is the map itself", output.display())));
        }
        let (w, h) = (source.width(), source.height());
        let frame = format::read_frame(&spec.map, w, h).map_err(|e| map_error(&e))?;
        let sink = NpySink::create(&output, w, h).map_err(|e| map_error(&e))?;
        let assembly = Assembly::new(&program, &spec.plan, spec.levels.clone());
        let stage = Stage::Tiles(vec![false; spec.plan.len()]);
        Ok(TileAssembly { program, source, plan: spec.plan, output, frame, parts: Some((assembly, sink)), stage })
    }

    /// Number of tiles of the plan.
    #[getter]
    fn tiles(&self) -> usize {
        self.plan.len()
    }

    /// A tile job's result, in any order: its core written to the output, the rest kept.
    fn add_tile(&mut self, py: Python<'_>, result: &[u8]) -> PyResult<()> {
        let outcome = decode_tile(result).map_err(PyValueError::new_err)?;
        let Stage::Tiles(seen) = &mut self.stage else {
            return Err(PyValueError::new_err("tile results come before the clusters are taken"));
        };
        let (plan, core) = (&self.plan, outcome.core);
        let k = plan.tile_of(Cell::new(core.x0, core.y0));
        if k >= plan.len() || plan.core(k) != core || !fits(&self.program, &outcome.tally) {
            return Err(PyValueError::new_err(format!("a tile result of another plan (core {core})")));
        }
        if seen[k] {
            return Err(PyValueError::new_err(format!("tile {k} was added before")));
        }
        let (assembly, sink) = self.parts.as_mut().ok_or_else(finished)?;
        py.detach(|| assembly.add_tile(outcome, sink)).map_err(|e| tile_error(&e))?;
        seen[k] = true;
        Ok(())
    }

    /// Once every tile is in: the clusters of the second wave, each a list of cells (linear
    /// indices, ascending), in order. An error for a hard rule the fused map contradicts.
    fn clusters(&mut self, py: Python<'_>) -> PyResult<Vec<Vec<u64>>> {
        let Stage::Tiles(seen) = &self.stage else {
            return Err(PyValueError::new_err("the clusters were taken before"));
        };
        if let Some(k) = seen.iter().position(|s| !s) {
            return Err(PyValueError::new_err(format!("tile {k} of {} is missing", seen.len())));
        }
        let (assembly, _) = self.parts.as_mut().ok_or_else(finished)?;
        let (program, source) = (&self.program, &self.source);
        let found = py.detach(|| assembly.clusters(program, source)).map_err(|e| tile_error(&e))?;
        self.stage = Stage::Border;
        Ok(found)
    }

    /// A cluster job's result, in the order the clusters were listed.
    fn add_border(&mut self, result: &[u8]) -> PyResult<()> {
        let components = decode_border(result).map_err(PyValueError::new_err)?;
        if !matches!(self.stage, Stage::Border) {
            return Err(PyValueError::new_err("border results come after the clusters are taken"));
        }
        if components.iter().any(|c| !fits(&self.program, &c.tally)) {
            return Err(PyValueError::new_err("a border result of another spec"));
        }
        let (assembly, _) = self.parts.as_mut().ok_or_else(finished)?;
        assembly.add_border(components);
        Ok(())
    }

    /// The patches applied and the output renamed into place (with the map's frame sidecar):
    /// `(output path, solve --json's report)`, the report's solve seconds `seconds` (the passes,
    /// as the caller timed them) and those of this call's patching.
    fn finish(&mut self, py: Python<'_>, seconds: f64) -> PyResult<(PathBuf, String)> {
        if !matches!(self.stage, Stage::Border) {
            return Err(PyValueError::new_err("finish comes after the clusters are taken and solved"));
        }
        let (assembly, mut sink) = self.parts.take().ok_or_else(finished)?;
        let (program, source, frame) = (&self.program, &self.source, self.frame.as_ref());
        let start = Instant::now();
        let tiled = py.detach(|| assembly.finish(source, &mut sink)).map_err(|e| tile_error(&e))?;
        let solve = seconds + start.elapsed().as_secs_f64();
        // Checked before the output takes its name: a failed check leaves no output.
        let nothing = CategoricalMap::filled(0, 0, State::Unknown);
        let mut d = tiled.derivation(program, None, nothing, Certify::Formulas).map_err(|e| derive_error(&e))?;
        d.stats.seconds.solve = solve;
        let t = Instant::now();
        py.detach(|| sink.finish(frame)).map_err(|e| map_error(&e))?;
        let report = gridlore::report::solve_json_of(&tiled.counts, &d, t.elapsed().as_secs_f64());
        Ok((self.output.clone(), report))
    }

    /// Gives up: the output's temporary file is removed (as when the assembly is dropped).
    fn close(&mut self) {
        self.parts = None;
    }
}

fn finished() -> PyErr {
    PyValueError::new_err("the assembly is finished")
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(tile_plan, m)?)?;
    m.add_function(wrap_pyfunction!(tile_solve, m)?)?;
    m.add_function(wrap_pyfunction!(tile_solve_clusters, m)?)?;
    m.add_class::<TileAssembly>()
}
