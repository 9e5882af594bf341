//! The figures of a derivation summed over tiles and border components: each
//! instance is counted once, by the tile that owns its anchor (how many there
//! are, and the constant ones' verdicts) or by whoever solves its component
//! (whether it holds on the model).

use crate::cnf::Levels;
use crate::ir::{Program, RuleWeight};

/// One rule's share of a [`Tally`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct RuleCount {
    /// Instances anchored in the part.
    pub instances: u64,
    /// Instances dropped for a scaled weight below 1.
    pub dropped: u64,
    /// Instances judged true.
    pub satisfied: u64,
    /// Instances judged false.
    pub falsified: u64,
    /// Their weight as written (0 for a hard rule).
    pub falsified_weight: u64,
}

/// What a part of the job adds to the derivation's figures.
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Tally {
    /// Per rule, in program order.
    pub per_rule: Vec<RuleCount>,
    /// Per rule, the weights as written of its soft instances (for the priority levels).
    pub totals: Vec<u128>,
    /// Scaled weight of the instances judged true.
    pub satisfied: u64,
    /// Scaled weight of the instances judged false.
    pub falsified: u64,
    /// Proven lower bound on `falsified`.
    pub lower_bound: u64,
    /// Cells with variables (two each).
    pub cells: u64,
    /// Auxiliary variables of the components solved.
    pub aux: u64,
    /// Hard clauses of the components solved.
    pub hard: u64,
    /// Soft literals of the components solved.
    pub soft: u64,
    /// Components solved.
    pub components: u64,
}

impl Tally {
    /// Nothing yet, for a program's rules.
    pub fn new(program: &Program) -> Tally {
        let n = program.rules.len();
        Tally { per_rule: vec![RuleCount::default(); n], totals: vec![0; n], ..Tally::default() }
    }

    /// Adds another part's figures.
    pub fn add(&mut self, other: &Tally) {
        for (a, b) in self.per_rule.iter_mut().zip(&other.per_rule) {
            a.instances += b.instances;
            a.dropped += b.dropped;
            a.satisfied += b.satisfied;
            a.falsified += b.falsified;
            a.falsified_weight += b.falsified_weight;
        }
        for (a, b) in self.totals.iter_mut().zip(&other.totals) {
            *a += b;
        }
        self.satisfied += other.satisfied;
        self.falsified += other.falsified;
        self.lower_bound += other.lower_bound;
        self.cells += other.cells;
        self.aux += other.aux;
        self.hard += other.hard;
        self.soft += other.soft;
        self.components += other.components;
    }

    /// Counts one instance of `rule` (weight as written `weight`) judged `holds`.
    pub fn judge(&mut self, program: &Program, levels: &Levels, rule: usize, weight: u64, holds: bool) {
        let r = &program.rules[rule];
        let own = if r.weight == RuleWeight::Hard { 0 } else { weight };
        let scaled = own * levels.scale_of(r.priority);
        let out = &mut self.per_rule[rule];
        if holds {
            out.satisfied += 1;
            self.satisfied += scaled;
        } else {
            out.falsified += 1;
            out.falsified_weight += own;
            self.falsified += scaled;
        }
    }
}
