//! `gridlore bench live`: the latency of live re-derivation ([`crate::session`])
//! on one map, against a whole derivation of the same map in the same run.
//!
//! Random square regions of the map are set to random states (each cell one of
//! the four, uniformly, from a seeded generator); after each change the session
//! derives again what it reaches. The last map is then derived from scratch and
//! must equal the session's, bit for bit.

use crate::derive::{derive, Derivation, DeriveError};
use crate::generate::rng::Rng;
use crate::ir::Program;
use crate::map::evidence::Evidence;
use crate::map::{CategoricalMap, Cell, State};
use crate::session::log_replay::Latency;
use crate::session::{Session, SessionError, SessionOptions};
use std::sync::Arc;
use std::time::Instant;

/// What to measure.
#[derive(Clone, Debug)]
pub struct LiveBench {
    /// Side of the square regions changed, in cells.
    pub size: u32,
    /// How many updates.
    pub updates: usize,
    /// Seed of the regions and states.
    pub seed: u64,
    /// How the session and the whole derivations solve.
    pub options: SessionOptions,
}

/// What was measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct LiveResult {
    /// Map width and height.
    pub width: u32,
    /// Map height.
    pub height: u32,
    /// Side of the regions changed.
    pub size: u32,
    /// Seconds of one whole derivation of the input map.
    pub derive_seconds: f64,
    /// Seconds to start the session on the input map.
    pub start_seconds: f64,
    /// The updates' latency.
    pub latency: Latency,
    /// Whole derivation time over the median update latency.
    pub ratio: f64,
    /// Mean components solved again per update.
    pub resolved_mean: f64,
    /// Updates that derived the whole map (a priority level's scale changed).
    pub whole: usize,
    /// Seconds of the whole derivation of the last map, which the session matched.
    pub final_derive_seconds: f64,
}

/// Why the benchmark stopped.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum LiveError {
    /// Deriving failed (the map contradicts a hard rule, ...).
    #[error(transparent)]
    #[diagnostic(transparent)]
    Session(#[from] SessionError),
    /// The session's result differs from a whole derivation of the same map (a bug).
    #[error(
        "internal error: after {updates} updates the session's derivation differs from a whole derivation: {what}"
    )]
    #[diagnostic(
        code(gridlore::bench::live_mismatch),
        help("this is a bug in gridlore; please report it with the map, the rules and the seed")
    )]
    Mismatch {
        /// Updates done.
        updates: usize,
        /// What differs.
        what: String,
    },
}

impl From<DeriveError> for LiveError {
    fn from(e: DeriveError) -> LiveError {
        LiveError::Session(e.into())
    }
}

/// Runs the benchmark on `map` (with its masses, if any); `progress` is told the updates done.
///
/// # Errors
/// A map the program cannot derive, or a session that disagrees with a whole derivation.
pub fn run(
    bench: &LiveBench,
    program: &Program,
    map: &CategoricalMap,
    evidence: Option<Evidence>,
    progress: &dyn Fn(usize),
) -> Result<LiveResult, LiveError> {
    let derive_options = bench.options.derive_options(evidence.clone().map(Arc::new));
    let t = Instant::now();
    derive(program, map, &derive_options)?;
    let derive_seconds = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let mut session = Session::new(program.clone(), map.clone(), evidence, bench.options.clone())?;
    let start_seconds = t.elapsed().as_secs_f64();
    let mut rng = Rng::new(bench.seed);
    let (w, h) = (map.width(), map.height());
    let size = bench.size.clamp(1, w.min(h));
    let mut seconds = Vec::with_capacity(bench.updates);
    let (mut resolved, mut whole) = (0usize, 0usize);
    for n in 0..bench.updates {
        let x0 = rng.range(0, u64::from(w - size)) as u32;
        let y0 = rng.range(0, u64::from(h - size)) as u32;
        let mut cells = Vec::with_capacity((size * size) as usize);
        for y in y0..y0 + size {
            for x in x0..x0 + size {
                cells.push((Cell::new(x, y), State::ALL[rng.range(0, 3) as usize]));
            }
        }
        let u = session.set_states(&cells)?;
        seconds.push(u.seconds);
        resolved += u.resolved;
        whole += usize::from(u.whole);
        progress(n + 1);
    }
    let t = Instant::now();
    let scratch =
        derive(program, session.map(), &bench.options.derive_options(session.evidence().cloned().map(Arc::new)))?;
    let final_derive_seconds = t.elapsed().as_secs_f64();
    if let Some(what) = difference(&session.derivation(), &scratch) {
        return Err(LiveError::Mismatch { updates: bench.updates, what });
    }
    let latency = Latency::of(seconds);
    Ok(LiveResult {
        width: w,
        height: h,
        size,
        derive_seconds,
        start_seconds,
        ratio: if latency.median > 0.0 { derive_seconds / latency.median } else { f64::INFINITY },
        latency,
        resolved_mean: resolved as f64 / bench.updates.max(1) as f64,
        whole,
        final_derive_seconds,
    })
}

/// What differs between two derivations of the same map (`None`: nothing but the seconds).
pub fn difference(a: &Derivation, b: &Derivation) -> Option<String> {
    let cells = (0..a.derived.len()).filter(|&i| a.derived.cells()[i] != b.derived.cells()[i]).count();
    if a.derived.len() != b.derived.len() || cells > 0 {
        return Some(format!("{cells} cells of the derived maps"));
    }
    let figures = |d: &Derivation| {
        (
            d.optimal,
            d.satisfied_weight,
            d.falsified_weight,
            d.lower_bound,
            d.levels.clone(),
            d.stats.instances,
            d.stats.variables,
            d.stats.hard_clauses,
            d.stats.soft_literals,
            d.stats.components,
        )
    };
    let per_rule = |d: &Derivation| serde_json::to_string(&d.per_rule).unwrap_or_default();
    if figures(a) != figures(b) {
        return Some(format!("{:?} against {:?}", figures(a), figures(b)));
    }
    (per_rule(a) != per_rule(b)).then(|| format!("per rule {} against {}", per_rule(a), per_rule(b)))
}
