//! Tiled exact derivation: a map cut into tiles, each ground and solved on its
//! own (in parallel, or as separate jobs on other machines), with a result equal
//! bit for bit to the whole-map derivation: derived map, falsified weight,
//! lower bound, per-rule figures and sizes.
//!
//! Rules are local: an instance reads the map only within the program's reach
//! ([`crate::ir::Program::reach`]), and the weighted CNF falls apart into
//! independent components, each solved from its own clauses (SEMANTICS §3.8).
//! A tile ([`Plan`]) grounds the ops around its core over a window of the map,
//! in whole-map order, so every component it finds whole has the local CNF —
//! and so the optimum and the tie chosen — of the whole-map lowering
//! (the module `ground::part` says why). It solves the components it owns (whose
//! first cell lies in its core) and hands the pieces of components that cross
//! its border to a second pass ([`border`]), which solves each of them exactly
//! once over a window of its own. Every instance is counted once: by the tile
//! that owns its anchor (how many, and the verdict of the constant ones) and by
//! whoever solves its component (the verdict of the others).
//!
//! Programs with rules over `regions(...)` cannot be tiled (a region may extend
//! anywhere). With a timeout, components cut off keep the best model found;
//! every tile is ground whatever the clock says.

mod assembly;
pub mod border;
mod components;
pub mod first;
mod npy_sink;
pub mod plan;
pub mod tally;

pub use assembly::Assembly;
pub use border::{clusters, solve_cluster, BorderComponent};
pub use components::{Patch, Settings};
pub use first::{solve_tile, tile_totals, TileOutcome};
pub use npy_sink::NpySink;
pub use plan::{Plan, PlanError};
pub use tally::{RuleCount, Tally};

use crate::cnf::Levels;
use crate::derive::{
    semantic_falsified_weight, Certify, Derivation, DeriveError, DeriveOptions, RuleOutcome, Stats, Uncertified,
};
use crate::format::FormatError;
use crate::ground::{levels_of, GroundError};
use crate::ir::{Program, RuleWeight};
use crate::map::evidence::Evidence;
use crate::map::{CategoricalMap, Cell, InMemory, MapSource, Rect, State};
use crate::report::MapCounts;
use crate::solve::{Deadline, SolveError};
use rayon::prelude::*;

/// Why a tiled derivation gave no map.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum TileError {
    /// The program or tile size does not allow tiles.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Plan(#[from] PlanError),
    /// The map could not be read.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Read(#[from] FormatError),
    /// Not even one tile's job fits in the memory limit.
    #[error(
        "one tile of {tile} × {tile} cells needs about {} with its halo, more than the memory limit ({})",
        crate::ground::estimate::human_bytes(*per_tile), crate::ground::estimate::human_bytes(*limit)
    )]
    #[diagnostic(code(gridlore::tile::memory))]
    Memory {
        /// The tile side.
        tile: u32,
        /// What one tile's job needs, in bytes.
        per_tile: u64,
        /// The limit, in bytes.
        limit: u64,
        /// What to do instead: the largest side that fits, if any.
        #[help]
        advice: String,
    },
    /// Deriving failed as a whole-map derivation would (a hard rule the map contradicts,
    /// infeasible hard rules, weights beyond 64 bits), or the result failed its check.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Derive(#[from] DeriveError),
}

impl From<SolveError> for TileError {
    fn from(e: SolveError) -> TileError {
        TileError::Derive(DeriveError::Solve(e))
    }
}

impl From<GroundError> for TileError {
    fn from(e: GroundError) -> TileError {
        TileError::Derive(DeriveError::Ground(e))
    }
}

/// Where a tiled derivation writes the derived map: each tile's core once, then
/// single cells that components solved elsewhere changed.
pub trait DerivedSink: Send {
    /// Writes the derived states of a tile's core.
    ///
    /// # Errors
    /// The output cannot be written.
    fn put(&mut self, core: Rect, derived: &CategoricalMap) -> Result<(), TileError>;
    /// The states written so far at `cells`.
    ///
    /// # Errors
    /// The output cannot be read back.
    fn states_at(&mut self, cells: &[Cell]) -> Result<Vec<State>, TileError>;
    /// Writes single cells over their cores' states.
    ///
    /// # Errors
    /// The output cannot be written.
    fn put_cells(&mut self, cells: &[(Cell, State)]) -> Result<(), TileError>;
}

/// A derived map in memory, as a [`DerivedSink`].
pub struct InMemorySink(pub CategoricalMap);

impl DerivedSink for InMemorySink {
    fn put(&mut self, core: Rect, derived: &CategoricalMap) -> Result<(), TileError> {
        self.0.paste(Cell::new(core.x0, core.y0), derived);
        Ok(())
    }

    fn states_at(&mut self, cells: &[Cell]) -> Result<Vec<State>, TileError> {
        Ok(cells.iter().map(|c| *self.0.get(*c)).collect())
    }

    fn put_cells(&mut self, cells: &[(Cell, State)]) -> Result<(), TileError> {
        for (c, s) in cells {
            *self.0.get_mut(*c) = *s;
        }
        Ok(())
    }
}

/// What both passes found, before the figures are checked.
#[derive(Clone, Debug)]
pub struct Tiled {
    /// The plan.
    pub plan: Plan,
    /// The priority levels the weights were scaled by.
    pub levels: Levels,
    /// Every instance's share of the figures.
    pub tally: Tally,
    /// Cells changed after their cores were written: by a component of another tile, or of the second pass.
    pub patched: usize,
    /// The map's cells: uncertain fused and derived, and changed.
    pub counts: MapCounts,
    /// Components the second pass solved.
    pub border_components: usize,
    /// Clusters of crossing pieces it started from.
    pub clusters: usize,
}

/// Bytes a tile's job needs per cell of its window, at most: grounding, CNF and solvers
/// (measured: 161 MB peak for a 2000² map in tiles of 256 cells, windows of 316², two at a
/// time, and 1,009 MB for the whole map, 252 bytes a cell).
pub const TILE_BYTES_PER_CELL: u64 = 320;

/// How many tiles may be solved at once: one per thread, fewer when `memory` (bytes) would
/// not hold them.
///
/// # Errors
/// [`DeriveError::TooLarge`]-like [`TileError::Memory`] when not even one tile fits.
pub fn tiles_in_flight(plan: &Plan, threads: usize, memory: Option<u64>) -> Result<usize, TileError> {
    let side = |n: u32| u64::from((plan.tile + 2 * (plan.halo + plan.reach)).min(n));
    let per_tile = side(plan.width) * side(plan.height) * TILE_BYTES_PER_CELL;
    let threads = threads.max(1);
    match memory {
        None => Ok(threads),
        Some(limit) if limit < per_tile => {
            let advice = match largest_fitting_side(plan, limit) {
                Some(side) => format!(
                    "tiles of up to {side} cells a side fit: use --tile {side} (or --tile auto), or raise --max-memory if the machine has the memory"
                ),
                None => "not even a tile of one cell fits with its halo: raise --max-memory".to_string(),
            };
            Err(TileError::Memory { tile: plan.tile, per_tile, limit, advice })
        }
        Some(limit) => Ok(threads.min((limit / per_tile) as usize)),
    }
}

/// The largest tile side whose window (the side plus the halo and reach on both sides) fits in
/// `limit` bytes at [`TILE_BYTES_PER_CELL`], as [`tiles_in_flight`] counts it on a map at least
/// that large; `None` when not even one cell does.
pub fn largest_fitting_side(plan: &Plan, limit: u64) -> Option<u32> {
    let cells = limit / TILE_BYTES_PER_CELL;
    let window = cells.isqrt();
    let side = window.checked_sub(2 * u64::from(plan.halo + plan.reach)).filter(|s| *s >= 1)?;
    Some(u32::try_from(side).unwrap_or(u32::MAX))
}

/// How far a tiled derivation has got: tiles done of all, then border clusters done of all.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Progress {
    /// Tiles of the first pass done, of all.
    Tiles(usize, usize),
    /// Clusters of the second pass done, of all.
    Border(usize, usize),
}

/// The priority levels: without two soft levels every scale is 1 whatever the
/// weights (checked against the totals at the end); otherwise every tile's
/// weights are summed first.
///
/// # Errors
/// The map cannot be read, or the weights do not fit in 64 bits.
pub fn levels(program: &Program, source: &dyn MapSource, plan: &Plan) -> Result<Levels, TileError> {
    let mut priorities: Vec<i64> =
        program.rules.iter().filter(|r| r.weight != RuleWeight::Hard).map(|r| r.priority).collect();
    priorities.sort_unstable();
    priorities.dedup();
    let totals = if priorities.len() < 2 {
        vec![0; program.rules.len()]
    } else {
        let per_tile: Vec<Vec<u128>> =
            (0..plan.len()).into_par_iter().map(|k| tile_totals(program, source, plan, k)).collect::<Result<_, _>>()?;
        per_tile.iter().fold(vec![0; program.rules.len()], |mut sum, t| {
            sum.iter_mut().zip(t).for_each(|(a, b)| *a += b);
            sum
        })
    };
    Ok(levels_of(program, &totals)?)
}

/// Runs both passes over `source`, writing each tile's core to `sink` in tile order
/// (with `threads` tiles in flight at a time, so that a map read window by window is
/// never whole in memory), then the cells that components solved elsewhere changed.
///
/// # Errors
/// [`TileError`]: the map cannot be read, a hard rule the fused map contradicts (with the
/// reasons when the map is in memory), weights beyond 64 bits, infeasible hard rules, or what
/// `write` returns.
pub fn derive_tiles(
    program: &Program,
    source: &dyn MapSource,
    plan: &Plan,
    options: &DeriveOptions,
    sink: &mut dyn DerivedSink,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Tiled, TileError> {
    let settings = Settings {
        encoding: options.encoding,
        backend: options.solve.backend,
        deadline: Deadline::after(options.solve.timeout),
    };
    let threads = options.solve.threads;
    let pool =
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|_| SolveError::Threads(threads))?;
    pool.install(|| {
        let levels = levels(program, source, plan)?;
        let mut assembly = Assembly::new(program, plan, levels.clone());
        let batch = tiles_in_flight(plan, pool.current_num_threads(), options.memory_limit)?;
        progress(Progress::Tiles(0, plan.len()));
        for start in (0..plan.len()).step_by(batch) {
            let ks: Vec<usize> = (start..(start + batch).min(plan.len())).collect();
            let outcomes: Vec<TileOutcome> = ks
                .par_iter()
                .map(|&k| solve_tile(program, source, plan, k, &levels, &settings))
                .collect::<Result<_, _>>()?;
            for o in outcomes {
                assembly.add_tile(o, sink)?;
                progress(Progress::Tiles(assembly.tiles_done(), plan.len()));
            }
        }
        let clusters = assembly.clusters(program, source)?;
        progress(Progress::Border(0, clusters.len()));
        let solved: Vec<Vec<BorderComponent>> = clusters
            .par_iter()
            .map(|c| solve_cluster(program, source, plan, c, &levels, &settings))
            .collect::<Result<_, _>>()?;
        progress(Progress::Border(clusters.len(), clusters.len()));
        for c in solved {
            assembly.add_border(c);
        }
        assembly.finish(source, sink)
    })
}

pub(super) fn internal(problem: String) -> TileError {
    DeriveError::Uncertified(Box::new(Uncertified { problem: format!("tiled derivation: {problem}") })).into()
}

impl Tiled {
    /// The derivation, its figures checked as a whole-map derivation checks them; `derived` is the
    /// derived map when it is in memory (an empty map otherwise, and `certify` judges only with it).
    ///
    /// # Errors
    /// [`DeriveError::Uncertified`] when the figures disagree (a bug); [`DeriveError::HardRuleUnmet`]
    /// when a timeout left fused states that break a hard rule.
    pub fn derivation(
        &self,
        program: &Program,
        whole: Option<(&CategoricalMap, Option<&Evidence>)>,
        derived: CategoricalMap,
        certify: Certify,
    ) -> Result<Derivation, DeriveError> {
        let t = &self.tally;
        let unsound = |problem: String| DeriveError::Uncertified(Box::new(Uncertified { problem }));
        if t.lower_bound > t.falsified {
            return Err(unsound(format!(
                "the solver's lower bound {} is above the weight {} its model falsifies",
                t.lower_bound, t.falsified
            )));
        }
        if let (Certify::Rules, Some((map, evidence))) = (certify, whole) {
            let judged = semantic_falsified_weight(program, map, evidence, &derived, &self.levels);
            if judged != t.falsified {
                return Err(unsound(format!(
                    "the rules judged on the derived map falsify weight {judged}, the ground formulas {}",
                    t.falsified
                )));
            }
        }
        let per_rule: Vec<RuleOutcome> = program
            .rules
            .iter()
            .zip(&t.per_rule)
            .map(|(r, c)| RuleOutcome {
                rule: r.name.clone(),
                instances: c.instances as usize,
                satisfied: c.satisfied as usize,
                falsified: c.falsified as usize,
                falsified_weight: c.falsified_weight,
                dropped: c.dropped as usize,
            })
            .collect();
        crate::derive::hard_rules_met(program, &per_rule)?;
        let levels = crate::derive::level_outcomes(&self.levels, t.falsified, t.lower_bound);
        let stats = Stats {
            instances: t.per_rule.iter().map(|r| r.instances as usize).sum(),
            variables: u32::try_from(2 * t.cells + t.aux).unwrap_or(u32::MAX),
            hard_clauses: t.hard as usize,
            soft_literals: t.soft as usize,
            components: t.components as usize,
            seconds: Default::default(),
        };
        Ok(Derivation {
            derived,
            optimal: t.lower_bound == t.falsified,
            satisfied_weight: t.satisfied,
            falsified_weight: t.falsified,
            lower_bound: t.lower_bound,
            levels,
            per_rule,
            stats,
        })
    }
}

/// Derives a map in memory tile by tile (`plan` made for its size): the same result as [`crate::derive::derive`].
///
/// # Errors
/// Those of [`derive_tiles`] and [`Tiled::derivation`].
pub fn derive_tiled(
    program: &Program,
    map: &CategoricalMap,
    options: &DeriveOptions,
    plan: &Plan,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<(Derivation, Tiled), TileError> {
    let start = std::time::Instant::now();
    crate::derive::check_size(map, options.memory_limit).map_err(DeriveError::from)?;
    // The map and its derived copy take their share of the limit; the tiles in flight the rest.
    let mut options = options.clone();
    let map_bytes = crate::ground::estimate::map_bytes(map);
    options.memory_limit = options.memory_limit.map(|l| l.saturating_sub(map_bytes));
    let source = InMemory { map, evidence: options.evidence.as_deref() };
    let mut sink = InMemorySink(map.clone());
    let tiled = derive_tiles(program, &source, plan, &options, &mut sink, progress)?;
    let mut d = tiled.derivation(program, source.whole(), sink.0, options.certify)?;
    d.stats.seconds.solve = start.elapsed().as_secs_f64();
    Ok((d, tiled))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_memory_limit_sets_how_many_tiles_are_in_flight() {
        let program = crate::check::analyse(crate::OFFICE_RULES, &[]).expect("office").program;
        let plan = Plan::new(&program, 5000, 5000, 1000).expect("plan");
        let window = u64::from(1000 + 2 * (plan.halo + plan.reach));
        let one = window * window * TILE_BYTES_PER_CELL;
        assert_eq!(tiles_in_flight(&plan, 2, None).ok(), Some(2));
        assert_eq!(tiles_in_flight(&plan, 2, Some(2 * one)).ok(), Some(2));
        assert_eq!(tiles_in_flight(&plan, 2, Some(2 * one - 1)).ok(), Some(1));
        assert!(matches!(tiles_in_flight(&plan, 2, Some(one - 1)), Err(TileError::Memory { .. })));
        // The side the error advises fits, one cell more does not.
        let limit = one / 3;
        let side = largest_fitting_side(&plan, limit).expect("a side fits");
        let Err(TileError::Memory { advice, .. }) = tiles_in_flight(&plan, 1, Some(limit)) else { panic!("fits") };
        assert!(advice.contains(&format!("--tile {side}")), "{advice}");
        let fits = |tile: u32| tiles_in_flight(&Plan::new(&program, 5000, 5000, tile).expect("plan"), 1, Some(limit));
        assert!(fits(side).is_ok() && fits(side + 1).is_err(), "{side}");
        assert_eq!(largest_fitting_side(&plan, TILE_BYTES_PER_CELL), None);
        // A small map's tiles are clipped to it.
        let small = Plan::new(&program, 30, 20, 1000).expect("plan");
        assert_eq!(tiles_in_flight(&small, 4, Some(30 * 20 * TILE_BYTES_PER_CELL)).ok(), Some(1));
    }
}
