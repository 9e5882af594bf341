//! What a session keeps of the grounding: per rule and anchor cell (an **op**),
//! whether the rule has an instance there, its weight, which cell variables its
//! body reads, and whether it holds on the derived map; and the per-rule figures
//! summed over them.

use crate::cnf::Levels;
use crate::derive::RuleOutcome;
use crate::ir::{Program, RuleWeight};
use rustc_hash::FxHashMap;

/// A rule at one anchor cell, as `index · rules + rule`: sorting the keys gives
/// the order in which grounding visits them (cells in row order, rules in program order).
pub(super) type OpKey = u64;

/// A cell variable by position: `2 · cell index + 1` for "occupied possible", `+ 0` for "empty possible".
pub(super) type VarCode = u32;

/// What a rule has at one cell (nothing is not stored).
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Entry {
    /// An instance whose scaled weight is below 1.
    Dropped,
    /// An instance.
    Instance(Instance),
}

/// One instance, as the session keeps it.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Instance {
    /// The body: a constant, or the cell variables it reads (sorted, distinct).
    pub body: Body,
    /// The weight as written (`None` for a hard rule's).
    pub weight: Option<u64>,
    /// Whether the body holds on the derived map.
    pub holds: bool,
}

/// An instance's body as far as components go.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Body {
    /// Folded to a constant by grounding.
    Constant(bool),
    /// Reads these cell variables.
    Vars(Box<[VarCode]>),
}

/// The per-rule figures and the scaled totals.
#[derive(Clone, Debug, Default)]
pub(super) struct Tally {
    pub per_rule: Vec<RuleOutcome>,
    pub satisfied: u64,
    pub falsified: u64,
    /// Scaled weight of the soft instances folded to `false`.
    pub offset: u64,
}

/// Every op with an entry, who reads each cell variable, and the figures.
pub(super) struct Ops {
    pub n_rules: u64,
    pub entries: FxHashMap<OpKey, Entry>,
    /// Per variable code, the ops whose body reads it.
    pub readers: Vec<Vec<OpKey>>,
    /// Per rule, its instances' weights as written, summed (for the priority levels).
    pub totals: Vec<u128>,
    pub tally: Tally,
}

impl Ops {
    pub fn new(program: &Program, cells: usize) -> Ops {
        let per_rule = program
            .rules
            .iter()
            .map(|r| RuleOutcome {
                rule: r.name.clone(),
                instances: 0,
                satisfied: 0,
                falsified: 0,
                falsified_weight: 0,
                dropped: 0,
            })
            .collect();
        Ops {
            n_rules: program.rules.len() as u64,
            entries: FxHashMap::default(),
            readers: vec![Vec::new(); 2 * cells],
            totals: vec![0; program.rules.len()],
            tally: Tally { per_rule, ..Tally::default() },
        }
    }

    pub fn rule_of(&self, key: OpKey) -> usize {
        (key % self.n_rules) as usize
    }

    /// Replaces the entry of `key`, keeping readers and weight totals up to date
    /// (the tally is the caller's: [`Ops::count`]). Returns the old entry.
    pub fn replace(&mut self, key: OpKey, entry: Option<Entry>) -> Option<Entry> {
        let old = match &entry {
            Some(e) => self.entries.insert(key, e.clone()),
            None => self.entries.remove(&key),
        };
        let rule = self.rule_of(key);
        if let Some(Entry::Instance(i)) = &old {
            self.totals[rule] -= u128::from(i.weight.unwrap_or(0));
            if let Body::Vars(vars) = &i.body {
                for &v in vars.iter() {
                    self.readers[v as usize].retain(|k| *k != key);
                }
            }
        }
        if let Some(Entry::Instance(i)) = &entry {
            self.totals[rule] += u128::from(i.weight.unwrap_or(0));
            if let Body::Vars(vars) = &i.body {
                for &v in vars.iter() {
                    self.readers[v as usize].push(key);
                }
            }
        }
        old
    }

    /// Adds (`sign` true) or removes an entry's share of the figures.
    pub fn count(&mut self, program: &Program, levels: &Levels, key: OpKey, entry: &Entry, sign: bool) {
        let rule = self.rule_of(key);
        let t = &mut self.tally;
        let out = &mut t.per_rule[rule];
        let add = |n: &mut usize| if sign { *n += 1 } else { *n -= 1 };
        let add_w = |n: &mut u64, w: u64| if sign { *n += w } else { *n -= w };
        match entry {
            Entry::Dropped => add(&mut out.dropped),
            Entry::Instance(i) => {
                add(&mut out.instances);
                let r = &program.rules[rule];
                let own = if r.weight == RuleWeight::Hard { 0 } else { i.weight.unwrap_or(0) };
                let scaled = own * levels.scale_of(r.priority);
                if i.holds {
                    add(&mut out.satisfied);
                    add_w(&mut t.satisfied, scaled);
                } else {
                    add(&mut out.falsified);
                    add_w(&mut out.falsified_weight, own);
                    add_w(&mut t.falsified, scaled);
                }
                if i.body == Body::Constant(false) {
                    add_w(&mut t.offset, scaled);
                }
            }
        }
    }

    /// The figures summed again over every entry (after the levels changed).
    pub fn recount(&mut self, program: &Program, levels: &Levels) {
        for out in &mut self.tally.per_rule {
            (out.instances, out.satisfied, out.falsified, out.falsified_weight, out.dropped) = (0, 0, 0, 0, 0);
        }
        (self.tally.satisfied, self.tally.falsified, self.tally.offset) = (0, 0, 0);
        let entries = std::mem::take(&mut self.entries);
        for (key, entry) in &entries {
            self.count(program, levels, *key, entry, true);
        }
        self.entries = entries;
    }
}
