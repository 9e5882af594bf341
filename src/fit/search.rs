//! The compass search of [`super::fit`]: rounds of one-parameter steps, every
//! setting scored by exact derivations of all training maps, remembered so no
//! setting is derived twice.

use super::objective::{cord, pooled};
use super::space::{Knob, LEVELS};
use super::{CordGuard, Example, FitError, FitOptions, MapResult, Progress, Stop};
use crate::check::{self, Root};
use crate::derive::{self, DeriveError, DeriveOptions};
use crate::eval::metrics::{self, Counts};
use crate::generate::rng::Xoshiro256;
use crate::ground::GroundError;
use crate::ir::Value;
use std::collections::HashMap;
use std::time::{Duration, Instant};

/// One setting scored: the counts of every training map, or why it failed.
#[derive(Clone, Debug)]
enum Scored {
    Counts(Vec<Counts>),
    Failed(String),
}

/// Why one derivation gave no counts.
enum Miss {
    /// The budget ran out while it ran, or it was not proven optimal in time.
    OutOfTime,
    /// The setting fails on this map (e.g. its hard rules contradict each other).
    Failed(DeriveError),
    /// The setting does not check (e.g. a window size the stencils refuse).
    Unchecked(String),
}

pub(super) struct Search<'a> {
    roots: &'a [Root],
    overrides: &'a [(String, String)],
    knobs: &'a [Knob],
    options: &'a FitOptions,
    progress: &'a (dyn Fn(Progress) + Sync),
    /// Every setting scored on the training maps, in the order first scored.
    seen: Vec<(Vec<Value>, Scored)>,
    index: HashMap<Vec<Value>, usize>,
}

/// What [`Search::run`] found.
pub(super) struct Outcome {
    pub best: Vec<Value>,
    pub train: Vec<MapResult>,
    pub validate: Vec<MapResult>,
    pub rounds: usize,
    pub restarts: usize,
    pub stop: Stop,
}

impl<'a> Search<'a> {
    pub fn new(
        roots: &'a [Root],
        overrides: &'a [(String, String)],
        knobs: &'a [Knob],
        options: &'a FitOptions,
        progress: &'a (dyn Fn(Progress) + Sync),
    ) -> Search<'a> {
        Search { roots, overrides, knobs, options, progress, seen: Vec::new(), index: HashMap::new() }
    }

    /// Searches from `start`, then from the seeded restarts; scores `validate`
    /// with the start and the best setting found.
    pub fn run(
        &mut self,
        start: Vec<Value>,
        train: &[Example],
        validate: &[Example],
        began: Instant,
    ) -> Result<Outcome, FitError> {
        let deadline = self.options.budget.map(|b| began + b);
        // The starting values are scored whatever the budget: they are the baseline of every report.
        let base = self.derive_all(&start, train, None).map_err(|(i, m)| map_error(train, i, m, "starting"))?;
        if pooled(&base).uncertain == 0 {
            return Err(FitError::NothingToScore);
        }
        self.remember(start.clone(), Scored::Counts(base.clone()));
        let floor = Floor::of(&base, self.options);
        let floor = &floor;
        let mut rounds = 0;
        let mut best = start.clone();
        let mut stop = self.climb(&mut best, floor, train, deadline, &mut rounds);
        let mut restarts = 0;
        let mut rng = Xoshiro256::seed_from_u64(self.options.seed);
        while stop == Stop::Converged && restarts < self.options.restarts {
            let mut point: Vec<Value> = self.knobs.iter().map(|k| k.random(&mut rng)).collect();
            if self.score_all(std::slice::from_ref(&point), train, deadline).is_err() {
                stop = Stop::Budget;
                break;
            }
            restarts += 1;
            stop = self.climb(&mut point, floor, train, deadline, &mut rounds);
            if self.score(&point, floor) > self.score(&best, floor) {
                best = point;
            }
        }
        // A search whose every probe failed tried one setting, the start: not a local optimum.
        if stop == Stop::Converged && self.failed() > 0 && self.failed() + 1 == self.scored() {
            stop = Stop::Unsearched;
        }
        let after = self.counts(&best).unwrap_or_else(|| base.clone());
        let train = results(train, &base, &after);
        let validate = if validate.is_empty() {
            Vec::new()
        } else {
            let before =
                self.derive_all(&start, validate, None).map_err(|(i, m)| map_error(validate, i, m, "starting"))?;
            let after = self.derive_all(&best, validate, None).map_err(|(i, m)| map_error(validate, i, m, "fitted"))?;
            results(validate, &before, &after)
        };
        Ok(Outcome { best, train, validate, rounds, restarts, stop })
    }

    /// Compass search from `point` (moved to the best setting found).
    fn climb(
        &mut self,
        point: &mut Vec<Value>,
        floor: &Floor,
        train: &[Example],
        deadline: Option<Instant>,
        rounds: &mut usize,
    ) -> Stop {
        let mut level = 0;
        loop {
            if self.options.max_rounds.is_some_and(|m| *rounds >= m) {
                return Stop::Rounds;
            }
            if deadline.is_some_and(|d| Instant::now() >= d) {
                return Stop::Budget;
            }
            let steps = self.steps(point, level);
            *rounds += 1;
            let fresh: Vec<Vec<Value>> = steps.iter().filter(|s| !self.index.contains_key(*s)).cloned().collect();
            (self.progress)(Progress::Round {
                round: *rounds,
                level,
                derivations: fresh.len() * train.len(),
                best: self.score(point, floor),
            });
            if self.score_all(&fresh, train, deadline).is_err() {
                return Stop::Budget;
            }
            let here = self.score(point, floor);
            let mut chosen: Option<(&Vec<Value>, Option<f64>)> = None;
            for s in &steps {
                let score = self.score(s, floor);
                if score > chosen.map_or(here, |c| c.1) {
                    chosen = Some((s, score));
                }
            }
            match chosen {
                Some((s, _)) => *point = s.clone(),
                None if level + 1 < LEVELS => level += 1,
                None => return Stop::Converged,
            }
        }
    }

    /// Every setting one step from `point` at `level`: each parameter down, then up.
    fn steps(&self, point: &[Value], level: u32) -> Vec<Vec<Value>> {
        let mut out = Vec::new();
        for (i, knob) in self.knobs.iter().enumerate() {
            for v in knob.moves(point[i], level) {
                let mut s = point.to_vec();
                s[i] = v;
                out.push(s);
            }
        }
        out
    }

    /// The objective of a scored setting on the pooled training maps; `None`
    /// when it failed, is undefined, or loses more CorD than allowed.
    fn score(&self, point: &[Value], floor: &Floor) -> Option<f64> {
        let counts = self.counts(point)?;
        let total = pooled(&counts);
        if !floor.admits(&counts) {
            return None;
        }
        self.options.objective.score_at(&total, self.options.precision_floor)
    }

    fn counts(&self, point: &[Value]) -> Option<Vec<Counts>> {
        match &self.seen[*self.index.get(point)?].1 {
            Scored::Counts(c) => Some(c.clone()),
            Scored::Failed(_) => None,
        }
    }

    /// Scores `points` on the training maps, all derivations in parallel.
    /// `Err` when the budget ran out first: nothing of this batch is kept.
    fn score_all(&mut self, points: &[Vec<Value>], train: &[Example], deadline: Option<Instant>) -> Result<(), ()> {
        let jobs: Vec<(usize, usize)> = (0..points.len()).flat_map(|p| (0..train.len()).map(move |m| (p, m))).collect();
        let programs: Vec<Result<crate::ir::Program, String>> = points.iter().map(|p| self.program(p)).collect();
        let done: Vec<Result<Counts, Miss>> = in_workers(&jobs, self.options.threads, |&(p, m)| {
            let program = programs[p].as_ref().map_err(|e| Miss::Unchecked(e.clone()))?;
            let r = derive_one(program, &train[m], &self.options.derive, deadline);
            (self.progress)(Progress::Derived);
            r
        });
        if done.iter().any(|r| matches!(r, Err(Miss::OutOfTime))) {
            return Err(());
        }
        let mut done = done.into_iter();
        for point in points {
            let mut counts = Vec::with_capacity(train.len());
            let mut failure = None;
            for (m, r) in done.by_ref().take(train.len()).enumerate() {
                match r {
                    Ok(c) => counts.push(c),
                    Err(Miss::Failed(e)) if failure.is_none() => failure = Some(format!("{}: {e}", train[m].name)),
                    Err(Miss::Unchecked(e)) if failure.is_none() => failure = Some(e),
                    Err(_) => {}
                }
            }
            let scored = match failure {
                Some(why) => Scored::Failed(why),
                None => Scored::Counts(counts),
            };
            self.remember(point.clone(), scored);
        }
        Ok(())
    }

    /// Derives every map of `maps` with the setting `point`; the first map that fails, and why.
    fn derive_all(
        &self,
        point: &[Value],
        maps: &[Example],
        deadline: Option<Instant>,
    ) -> Result<Vec<Counts>, (usize, Miss)> {
        let program = self.program(point).map_err(|e| (0, Miss::Unchecked(e)))?;
        let done: Vec<Result<Counts, Miss>> = in_workers(maps, self.options.threads, |e| {
            let r = derive_one(&program, e, &self.options.derive, deadline);
            (self.progress)(Progress::Derived);
            r
        });
        let mut out = Vec::with_capacity(maps.len());
        for (i, r) in done.into_iter().enumerate() {
            out.push(r.map_err(|m| (i, m))?);
        }
        Ok(out)
    }

    /// The program with the knobs set to `point` (after the user's own `--set`s).
    fn program(&self, point: &[Value]) -> Result<crate::ir::Program, String> {
        let mut overrides = self.overrides.to_vec();
        overrides.extend(self.knobs.iter().zip(point).map(|(k, v)| (k.name.clone(), v.to_string())));
        check::load_roots(self.roots, &overrides).map(|c| c.program).map_err(|f| {
            let settings: Vec<String> = overrides.iter().map(|(n, v)| format!("{n}={v}")).collect();
            format!("the program does not check with {}: {f}", settings.join(", "))
        })
    }

    fn remember(&mut self, point: Vec<Value>, scored: Scored) {
        self.index.insert(point.clone(), self.seen.len());
        self.seen.push((point, scored));
    }

    /// Settings scored (failed ones included).
    pub fn scored(&self) -> usize {
        self.seen.len()
    }

    /// Settings that failed.
    pub fn failed(&self) -> usize {
        self.seen.iter().filter(|(_, s)| matches!(s, Scored::Failed(_))).count()
    }

    pub fn first_failure(&self) -> Option<String> {
        self.seen.iter().find_map(|(_, s)| match s {
            Scored::Failed(why) => Some(why.clone()),
            Scored::Counts(_) => None,
        })
    }

    /// The values knob `i` took in scored settings, ascending.
    pub fn tried(&self, i: usize) -> Vec<Value> {
        let mut values: Vec<Value> = Vec::new();
        for (point, scored) in &self.seen {
            if matches!(scored, Scored::Counts(_)) && !values.contains(&point[i]) {
                values.push(point[i]);
            }
        }
        values.sort_by(|a, b| match a.at_most(*b) {
            Some(true) if a == b => std::cmp::Ordering::Equal,
            Some(true) => std::cmp::Ordering::Less,
            _ => std::cmp::Ordering::Greater,
        });
        values
    }
}

/// The lowest CorD an admissible setting may have: pooled, or on each map.
struct Floor {
    guard: CordGuard,
    pooled: f64,
    each: Vec<f64>,
}

impl Floor {
    fn of(base: &[Counts], options: &FitOptions) -> Floor {
        // A hair below, so that the start itself is always admitted despite rounding.
        let below = |c: f64| c - options.max_cord_loss / 100.0 - 1e-12;
        Floor {
            guard: options.cord_guard,
            pooled: below(cord(&pooled(base))),
            each: base.iter().map(|c| below(cord(c))).collect(),
        }
    }

    fn admits(&self, counts: &[Counts]) -> bool {
        match self.guard {
            CordGuard::Pooled => cord(&pooled(counts)) >= self.pooled,
            CordGuard::EachMap => counts.iter().zip(&self.each).all(|(c, floor)| cord(c) >= *floor),
        }
    }
}

/// `f` of every job, in order, on `threads` workers (0: one per core), each
/// job alone on its worker. Not a rayon `par_iter`: a derivation's own
/// parallel loops would let its thread steal further derivations while it
/// waits, and every derivation in flight holds its grounding (hundreds of MB
/// on an office map). Each worker runs its jobs in a one-thread pool of its own.
fn in_workers<J: Sync, R: Send>(jobs: &[J], threads: usize, f: impl Fn(&J) -> R + Sync) -> Vec<R> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;
    let threads = crate::solve::threads_or_cores(threads).clamp(1, jobs.len().max(1));
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<R>>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().ok();
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(job) = jobs.get(i) else { break };
                    let r = match &pool {
                        Some(pool) => pool.install(|| f(job)),
                        None => f(job),
                    };
                    if let Ok(mut all) = results.lock() {
                        all[i] = Some(r);
                    }
                }
            });
        }
    });
    results.into_inner().unwrap_or_else(|e| e.into_inner()).into_iter().flatten().collect()
}

/// One exact derivation of `e` with one solver thread, scored against its truth.
fn derive_one(
    program: &crate::ir::Program,
    e: &Example,
    options: &DeriveOptions,
    deadline: Option<Instant>,
) -> Result<Counts, Miss> {
    let mut options = options.clone();
    options.solve.threads = 1;
    options.evidence.clone_from(&e.evidence);
    if let Some(d) = deadline {
        let left = d.saturating_duration_since(Instant::now());
        if left == Duration::ZERO {
            return Err(Miss::OutOfTime);
        }
        options.solve.timeout = Some(options.solve.timeout.map_or(left, |t| t.min(left)));
    }
    let d = match derive::derive(program, &e.input, &options) {
        Ok(d) => d,
        Err(DeriveError::Ground(GroundError::Timeout { .. })) | Err(DeriveError::HardRuleUnmet(_)) => {
            return Err(Miss::OutOfTime)
        }
        Err(err) => return Err(Miss::Failed(err)),
    };
    if !d.optimal {
        return Err(Miss::OutOfTime);
    }
    metrics::count(&e.input, &d.derived, &e.truth).map_err(|_| Miss::Unchecked(format!("{}: shapes differ", e.name)))
}

/// A map that the starting or fitted values cannot derive.
fn map_error(maps: &[Example], i: usize, miss: Miss, which: &'static str) -> FitError {
    let reason = match miss {
        Miss::Failed(e) => e.to_string(),
        Miss::Unchecked(why) => why,
        Miss::OutOfTime => "not solved to the optimum within the timeout".into(),
    };
    FitError::Map { name: maps.get(i).map_or_else(String::new, |e| e.name.clone()), which, reason }
}

fn results(maps: &[Example], before: &[Counts], after: &[Counts]) -> Vec<MapResult> {
    maps.iter()
        .zip(before.iter().zip(after))
        .map(|(e, (b, a))| MapResult { name: e.name.clone(), before: *b, after: *a })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn counts(uncertain: usize, correct: usize) -> Counts {
        Counts { uncertain, correct, ..Counts::default() }
    }

    #[test]
    fn the_guard_on_each_map_refuses_what_the_pooled_guard_lets_pass() {
        // Map a loses 3 points of CorD, map b gains 3: pooled, nothing is lost.
        let base = [counts(100, 30), counts(100, 30)];
        let moved = [counts(100, 27), counts(100, 33)];
        let floor = |guard| Floor::of(&base, &FitOptions { cord_guard: guard, ..FitOptions::default() });
        assert!(floor(CordGuard::Pooled).admits(&moved));
        assert!(!floor(CordGuard::EachMap).admits(&moved));
        // Within one point on each map is admitted by both; the start always is.
        let close = [counts(100, 29), counts(100, 31)];
        for guard in [CordGuard::Pooled, CordGuard::EachMap] {
            assert!(floor(guard).admits(&close));
            assert!(floor(guard).admits(&base));
        }
    }
}
