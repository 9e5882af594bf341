//! Putting the passes' results together, in whatever process or order they
//! were computed: each tile's core written once, the border clusters found,
//! each border component counted once, then the patches applied.

use super::border::{clusters, BorderComponent};
use super::components::Patch;
use super::first::TileOutcome;
use super::plan::Plan;
use super::tally::Tally;
use super::{internal, DerivedSink, TileError, Tiled};
use crate::cnf::Levels;
use crate::ground::{levels_of, GroundError, Violation, MAX_LISTED};
use crate::ir::Program;
use crate::map::{Cell, MapSource, Rect, State};
use crate::report::MapCounts;
use std::collections::BTreeMap;

/// The results of a tiled derivation as they come in.
pub struct Assembly {
    plan: Plan,
    levels: Levels,
    tally: Tally,
    patches: Vec<Patch>,
    pieces: Vec<Vec<u64>>,
    violations: Vec<(u64, Cell)>,
    violated: u64,
    counts: [u64; 3],
    tiles: usize,
    clusters: usize,
    border: BTreeMap<u64, BorderComponent>,
}

impl Assembly {
    /// Nothing yet, for a plan and the levels its tiles are solved with.
    pub fn new(program: &Program, plan: &Plan, levels: Levels) -> Assembly {
        Assembly {
            plan: *plan,
            levels,
            tally: Tally::new(program),
            patches: Vec::new(),
            pieces: Vec::new(),
            violations: Vec::new(),
            violated: 0,
            counts: [0; 3],
            tiles: 0,
            clusters: 0,
            border: BTreeMap::new(),
        }
    }

    /// Tiles added so far.
    pub fn tiles_done(&self) -> usize {
        self.tiles
    }

    /// A tile's outcome: its core written to `sink`, the rest kept.
    ///
    /// # Errors
    /// What `sink` returns.
    pub fn add_tile(&mut self, o: TileOutcome, sink: &mut dyn DerivedSink) -> Result<(), TileError> {
        sink.put(o.core, &o.derived)?;
        self.counts.iter_mut().zip(o.counts).for_each(|(a, b)| *a += b);
        self.tally.add(&o.tally);
        self.patches.extend(o.patches);
        self.pieces.extend(o.crossing);
        self.violations.extend(o.violations);
        self.violated += o.violated;
        self.tiles += 1;
        Ok(())
    }

    /// Once every tile is in: the clusters of crossing pieces for the second pass.
    ///
    /// # Errors
    /// A hard rule the fused map contradicts (as a whole grounding reports it), weights
    /// beyond 64 bits, or tiles missing.
    pub fn clusters(&mut self, program: &Program, source: &dyn MapSource) -> Result<Vec<Vec<u64>>, TileError> {
        if self.tiles != self.plan.len() {
            return Err(internal(format!("{} of the {} tiles were added", self.tiles, self.plan.len())));
        }
        if self.violated > 0 {
            return Err(violation(program, source, std::mem::take(&mut self.violations), self.violated));
        }
        // The weights fit in 64 bits, and the levels are the ones a whole grounding finds.
        if levels_of(program, &self.tally.totals)? != self.levels {
            return Err(internal("the priority levels changed once every tile was ground".into()));
        }
        let found = clusters(&self.pieces);
        self.pieces = Vec::new();
        self.clusters = found.len();
        Ok(found)
    }

    /// The components the second pass solved for one cluster. Two clusters may have grown
    /// into one component: it counts once.
    pub fn add_border(&mut self, components: Vec<BorderComponent>) {
        for c in components {
            self.border.entry(c.first).or_insert(c);
        }
    }

    /// The patches applied to the written cores, and the figures.
    ///
    /// # Errors
    /// The map or the output cannot be read or written.
    pub fn finish(mut self, source: &dyn MapSource, sink: &mut dyn DerivedSink) -> Result<Tiled, TileError> {
        let border_components = self.border.len();
        for c in std::mem::take(&mut self.border).into_values() {
            self.tally.add(&c.tally);
            self.patches.extend(c.patches);
        }
        let patches = std::mem::take(&mut self.patches);
        let patched = apply(source, sink, &self.plan, patches, &mut self.counts)?;
        let counts = MapCounts {
            width: self.plan.width,
            height: self.plan.height,
            uncertain: self.counts[0] as usize,
            uncertain_after: self.counts[1] as usize,
            changed: self.counts[2] as usize,
        };
        Ok(Tiled {
            plan: self.plan,
            levels: self.levels,
            tally: self.tally,
            patched,
            counts,
            border_components,
            clusters: self.clusters,
        })
    }
}

/// Applies the patches to the states the cores wrote (the bits of a cell's two variables
/// may come from different components), keeping the counts; returns the cells changed.
fn apply(
    source: &dyn MapSource,
    sink: &mut dyn DerivedSink,
    plan: &Plan,
    mut patches: Vec<Patch>,
    counts: &mut [u64; 3],
) -> Result<usize, TileError> {
    patches.sort_by_key(|p| plan.index(p.cell));
    let mut cells: Vec<Cell> = patches.iter().map(|p| p.cell).collect();
    cells.dedup();
    let written = sink.states_at(&cells)?;
    // The fused states of the cells, read a row's stretch at a time.
    let mut fused = Vec::with_capacity(cells.len());
    for row in cells.chunk_by(|a, b| a.y == b.y) {
        let (x0, x1) = (row[0].x, row[row.len() - 1].x);
        let part = source.window(Rect { x0, y0: row[0].y, w: x1 - x0 + 1, h: 1 })?;
        fused.extend(row.iter().map(|c| *part.map.get(Cell::new(c.x - x0, 0))));
    }
    let mut out = Vec::with_capacity(cells.len());
    let mut next = patches.iter().peekable();
    for ((c, before), f) in cells.iter().zip(written).zip(fused) {
        let mut after = before;
        while let Some(p) = next.next_if(|p| p.cell == *c) {
            p.apply(&mut after);
        }
        let count = |s: State| [u64::from(s.is_uncertain()), u64::from(s != f)];
        let (b, a) = (count(before), count(after));
        counts[1] = counts[1] + a[0] - b[0];
        counts[2] = counts[2] + a[1] - b[1];
        if after != before {
            out.push((*c, after));
        }
    }
    sink.put_cells(&out)?;
    Ok(out.len())
}

/// The hard rule's violations as a whole grounding reports them: the first
/// [`MAX_LISTED`] in grounding order, with the reasons when the map is in memory.
fn violation(program: &Program, source: &dyn MapSource, mut found: Vec<(u64, Cell)>, total: u64) -> TileError {
    found.sort_unstable_by_key(|v| v.0);
    let n_rules = program.rules.len() as u64;
    let violations = found
        .iter()
        .take(MAX_LISTED)
        .map(|&(key, cell)| Violation {
            rule: program.rules[(key % n_rules) as usize].name.clone(),
            cell,
            why: Vec::new(),
        })
        .collect();
    let e = GroundError::HardRuleViolated { violations, total: total as usize };
    match source.whole() {
        Some((map, evidence)) => crate::derive::with_reasons(program, map, evidence, e).into(),
        None => e.into(),
    }
}
