//! The weighted CNF that lowering produces and solving, explaining and the
//! WCNF writer read: hard clauses, weighted unit soft literals, an offset, and
//! what each auxiliary variable stands for.

use crate::ground::formula::NodeId;
use rustsat::instances::Cnf;
use rustsat::types::{Lit, Var};
use std::collections::BTreeMap;

/// A weighted CNF: hard clauses, weighted unit soft literals and an offset.
#[derive(Debug)]
pub struct WeightedCnf {
    /// Number of variables: first the two cell variables of each uncertain cell, then the auxiliary ones.
    pub n_vars: u32,
    /// Hard clauses: no-new-conflict clauses, Tseitin definitions, counter clauses and the units of hard instances.
    pub hard: Cnf,
    /// Soft literals with their weights, merged per literal, sorted.
    pub soft: Vec<(Lit, u64)>,
    /// Total weight of soft instances false whatever the assumed states.
    pub offset: u64,
    /// What the variables above the cell variables define.
    pub definitions: BTreeMap<Var, Definition>,
    /// The literal of each instance's body (`None` when the body is constant).
    pub instance_lits: Vec<Option<Lit>>,
}

/// What an auxiliary variable stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Definition {
    /// `t → node` for a formula node.
    Node(NodeId),
    /// A register of the cardinality encoding of a node.
    Counter(NodeId),
}

impl WeightedCnf {
    /// The cost of an assignment: weight of the falsified soft literals plus the offset.
    pub fn cost(&self, value: &impl Fn(Lit) -> bool) -> u64 {
        self.offset + self.soft.iter().filter(|(l, _)| !value(*l)).map(|(_, w)| w).sum::<u64>()
    }

    /// Total weight of all soft literals and the offset.
    pub fn total_weight(&self) -> u64 {
        self.offset + self.soft.iter().map(|(_, w)| w).sum::<u64>()
    }
}
