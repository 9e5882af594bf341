//! What the server keeps between requests: the maps it has read (the shipped
//! examples for good, the latest uploads) and the latest solves, whose cells
//! the page asks to explain. Old uploads and solves are dropped first.

use crate::derive::Run;
use crate::ir::Program;
use crate::map::evidence::Evidence;
use crate::map::CategoricalMap;
use std::collections::VecDeque;
use std::sync::Arc;

/// Uploaded maps kept (the examples are kept besides).
const UPLOADS_KEPT: usize = 8;
/// Solves kept for explanations: a solve holds its grounding and CNF, so only the latest few.
const SOLVES_KEPT: usize = 4;

/// A map the page can solve.
pub struct LoadedMap {
    /// Its id in requests: an example's file name, or `upload-N`.
    pub id: String,
    /// Its file name, for the page.
    pub name: String,
    /// The states the rules read (a mass map categorized).
    pub map: CategoricalMap,
    /// A mass map's masses, for `mass(...)` tests.
    pub evidence: Option<Arc<Evidence>>,
    /// The map as a PNG, one pixel per cell (a mass map's cells blend their masses' colours).
    pub picture: Vec<u8>,
    /// For an example: the rule program it is meant for (an index into the example programs).
    pub rules: Option<usize>,
}

/// One solve, kept to explain its cells.
pub struct Solved {
    /// The checked program.
    pub program: Program,
    /// The map solved.
    pub map: Arc<LoadedMap>,
    /// The grounding, CNF, model and derivation.
    pub run: Run,
    /// The derived map as a PNG, one pixel per cell.
    pub picture: Vec<u8>,
    /// The program's warnings.
    pub warnings: crate::check::report::Report,
}

/// The maps and solves.
#[derive(Default)]
pub struct Store {
    examples: Vec<Arc<LoadedMap>>,
    uploads: VecDeque<Arc<LoadedMap>>,
    solves: VecDeque<(u64, Arc<Solved>)>,
    next: u64,
}

impl Store {
    /// A store holding `examples` for good.
    pub fn new(examples: Vec<Arc<LoadedMap>>) -> Store {
        Store { examples, ..Store::default() }
    }

    /// The examples, in the page's order.
    pub fn examples(&self) -> &[Arc<LoadedMap>] {
        &self.examples
    }

    /// A fresh number, for an upload's or a solve's id.
    pub fn next_id(&mut self) -> u64 {
        self.next += 1;
        self.next
    }

    /// Keeps an upload, dropping the oldest beyond [`UPLOADS_KEPT`].
    pub fn add_upload(&mut self, map: Arc<LoadedMap>) {
        if self.uploads.len() == UPLOADS_KEPT {
            self.uploads.pop_front();
        }
        self.uploads.push_back(map);
    }

    /// The map with this id, if it is still kept.
    pub fn map(&self, id: &str) -> Option<Arc<LoadedMap>> {
        self.examples.iter().chain(&self.uploads).find(|m| m.id == id).cloned()
    }

    /// Keeps a solve under `id`, dropping the oldest beyond [`SOLVES_KEPT`].
    pub fn add_solve(&mut self, id: u64, solved: Arc<Solved>) {
        if self.solves.len() == SOLVES_KEPT {
            self.solves.pop_front();
        }
        self.solves.push_back((id, solved));
    }

    /// The solve with this id, if it is still kept.
    pub fn solve(&self, id: u64) -> Option<Arc<Solved>> {
        self.solves.iter().find(|(i, _)| *i == id).map(|(_, s)| Arc::clone(s))
    }
}
