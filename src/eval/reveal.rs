//! Scoring a derivation by what later scans reveal (SEMANTICS §9): the thinned
//! map's uncertain cells that the full log's map observes are the truth, split
//! by what the thinned map knows of them.

use crate::map::{CategoricalMap, MassMap, State};

/// What the thinned map knows of an uncertain cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CellClass {
    /// Θ after categorization with some mass on e or o: the evidence leans.
    Lean,
    /// m(Θ) = 1: no scan said anything.
    Vacuous,
    /// ∅ after categorization: the scans disagreed.
    Conflict,
}

impl CellClass {
    /// The classes in table order.
    pub const ALL: [CellClass; 3] = [CellClass::Lean, CellClass::Vacuous, CellClass::Conflict];

    /// Its name in tables and JSON.
    pub fn name(self) -> &'static str {
        match self {
            CellClass::Lean => "lean",
            CellClass::Vacuous => "vacuous",
            CellClass::Conflict => "conflict",
        }
    }

    /// The class of a cell of the thinned map; `None` for a fixed cell (e or o).
    pub fn of(m: &crate::map::Mass) -> Option<CellClass> {
        match m.categorize() {
            State::Conflict => Some(CellClass::Conflict),
            State::Unknown if m.get(State::Empty) > 0.0 || m.get(State::Occupied) > 0.0 => Some(CellClass::Lean),
            State::Unknown => Some(CellClass::Vacuous),
            _ => None,
        }
    }
}

/// The revealed cells of one class: how many, how many decided (e or o), how many right.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct ClassCounts {
    /// Uncertain in the thinned map, e or o in the full map.
    pub revealed: usize,
    /// Of those, derived e or o.
    pub decided: usize,
    /// Of those, derived as the full map has it.
    pub right: usize,
}

impl ClassCounts {
    /// decided / revealed, `None` over no cell.
    pub fn decided_share(&self) -> Option<f64> {
        ratio(self.decided, self.revealed)
    }
    /// right / decided: precision, `None` when nothing is decided.
    pub fn precision(&self) -> Option<f64> {
        ratio(self.right, self.decided)
    }
    /// right / revealed: recall.
    pub fn recall(&self) -> Option<f64> {
        ratio(self.right, self.revealed)
    }
    /// Decided wrong.
    pub fn wrong(&self) -> usize {
        self.decided - self.right
    }
    fn add(&mut self, o: &ClassCounts) {
        self.revealed += o.revealed;
        self.decided += o.decided;
        self.right += o.right;
    }
}

fn ratio(num: usize, den: usize) -> Option<f64> {
    (den > 0).then(|| num as f64 / den as f64)
}

/// A derivation of the thinned map scored against the full map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct RevealScore {
    /// Revealed Θ cells with mass on e or o.
    pub lean: ClassCounts,
    /// Revealed cells with m(Θ) = 1.
    pub vacuous: ClassCounts,
    /// Revealed ∅ cells.
    pub conflict: ClassCounts,
    /// Cells fixed (e or o) in the thinned map that the derivation changed (`revise`).
    pub seen_changed: usize,
    /// Of those, changed to the full map's state.
    pub seen_confirmed: usize,
    /// Uncertain in the thinned map and still uncertain in the full map: not scored.
    pub unrevealed: usize,
    /// Of those, decided by the derivation.
    pub unrevealed_decided: usize,
}

impl RevealScore {
    /// The counts of one class.
    pub fn class(&self, c: CellClass) -> &ClassCounts {
        match c {
            CellClass::Lean => &self.lean,
            CellClass::Vacuous => &self.vacuous,
            CellClass::Conflict => &self.conflict,
        }
    }

    fn class_mut(&mut self, c: CellClass) -> &mut ClassCounts {
        match c {
            CellClass::Lean => &mut self.lean,
            CellClass::Vacuous => &mut self.vacuous,
            CellClass::Conflict => &mut self.conflict,
        }
    }

    /// The three classes together.
    pub fn all(&self) -> ClassCounts {
        let mut sum = ClassCounts::default();
        for c in CellClass::ALL {
            sum.add(self.class(c));
        }
        sum
    }
}

/// Three maps that should share their cells do not.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("the thinned map is {thinned:?}, the derived {derived:?} and the full {full:?} cells (width, height): they must be the same grid")]
#[diagnostic(code(gridlore::eval::reveal_shape))]
pub struct GridMismatch {
    /// Width and height of the thinned map.
    pub thinned: (u32, u32),
    /// Of the derived map.
    pub derived: (u32, u32),
    /// Of the full map.
    pub full: (u32, u32),
}

/// What happened at one cell, for the error picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// A revealed cell derived as the full map has it.
    Right,
    /// A revealed cell derived to the other side.
    Wrong,
    /// A revealed cell left uncertain.
    Undecided,
    /// A seen cell that the derivation changed.
    Revised,
    /// Any other cell: not scored.
    Other,
}

/// The outcome at one cell: `thinned` masses, `derived` and `full` states.
pub fn outcome(thinned: &crate::map::Mass, derived: State, full: State) -> Outcome {
    let before = thinned.categorize();
    if before.is_fixed() {
        return if derived != before { Outcome::Revised } else { Outcome::Other };
    }
    if !full.is_fixed() {
        Outcome::Other
    } else if derived == full {
        Outcome::Right
    } else if derived.is_fixed() {
        Outcome::Wrong
    } else {
        Outcome::Undecided
    }
}

/// Scores `derived` (a derivation of the thinned map `thinned`) against `full`.
///
/// # Errors
/// [`GridMismatch`] when the three maps are not of one size.
pub fn score(thinned: &MassMap, derived: &CategoricalMap, full: &CategoricalMap) -> Result<RevealScore, GridMismatch> {
    let size = |w: u32, h: u32| (w, h);
    let t = size(thinned.width(), thinned.height());
    if t != size(derived.width(), derived.height()) || t != size(full.width(), full.height()) {
        return Err(GridMismatch {
            thinned: t,
            derived: size(derived.width(), derived.height()),
            full: size(full.width(), full.height()),
        });
    }
    let mut s = RevealScore::default();
    for ((m, &d), &f) in thinned.cells().iter().zip(derived.cells()).zip(full.cells()) {
        let Some(class) = CellClass::of(m) else {
            if d != m.categorize() {
                s.seen_changed += 1;
                s.seen_confirmed += usize::from(d == f);
            }
            continue;
        };
        if !f.is_fixed() {
            s.unrevealed += 1;
            s.unrevealed_decided += usize::from(d.is_fixed());
            continue;
        }
        let c = s.class_mut(class);
        c.revealed += 1;
        c.decided += usize::from(d.is_fixed());
        c.right += usize::from(d == f);
    }
    Ok(s)
}
