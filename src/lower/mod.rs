//! Lowering: ground instances to weighted CNF.
//!
//! Each soft instance is reified by the literal that defines its body and
//! carries the rule's weight as a unit soft clause; hard instances assert that
//! literal. Definitions are Tseitin's, in positive polarity only
//! (Plaisted–Greenbaum): formulas are in negation normal form and every use is
//! positive, so `t → body` is all that is needed and the optimum is unchanged.
//! Shared formula nodes get one definition each. Count thresholds go through a
//! [`card::CardinalityEncoding`].

pub mod card;
pub mod names;
pub mod read_wcnf;
pub mod seqcounter;
pub mod wcnf;

use crate::check::ir::{Program, RuleWeight};
use crate::ground::cells::CellVars;
use crate::ground::formula::{Node, NodeId};
use crate::ground::Grounding;
use card::{CardEncoding, Sink};
use rustsat::instances::{BasicVarManager, Cnf, ManageVars};
use rustsat::types::{Lit, Var};
use std::collections::BTreeMap;

/// A weighted CNF: hard clauses, weighted unit soft literals and an offset.
#[derive(Debug)]
pub struct WeightedCnf {
    pub n_vars: u32,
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

/// Lowers a grounding to weighted CNF.
pub fn lower(program: &Program, g: &Grounding, encoding: CardEncoding) -> WeightedCnf {
    let mut l = Lowering {
        g,
        encoding,
        cnf: Cnf::new(),
        vars: BasicVarManager::from_next_free(Var::new(g.cells.n_vars())),
        defs: vec![None; g.formulas.len()],
        definitions: BTreeMap::new(),
    };
    // No new conflicts: a cell fused as Θ is never assumed ∅.
    for d in (0..g.cells.uncertain().len() as u32).filter(|d| g.cells.is_fused_unknown(*d)) {
        l.cnf.add_clause([CellVars::empty_var(d).pos_lit(), CellVars::occupied_var(d).pos_lit()].into_iter().collect());
    }
    let mut soft: BTreeMap<Lit, u64> = BTreeMap::new();
    let mut offset = 0;
    let mut instance_lits = Vec::with_capacity(g.instances.len());
    for inst in &g.instances {
        let weight = program.rules[inst.rule as usize].weight;
        let lit = match inst.body.constant() {
            Some(holds) => {
                if !holds {
                    if let RuleWeight::Soft(w) = weight {
                        offset += w;
                    }
                }
                None
            }
            None => Some(l.define(inst.body)),
        };
        instance_lits.push(lit);
        if let Some(lit) = lit {
            match weight {
                RuleWeight::Soft(w) => *soft.entry(lit).or_insert(0) += w,
                RuleWeight::Hard => l.cnf.add_clause([lit].into_iter().collect()),
            }
        }
    }
    WeightedCnf {
        n_vars: l.vars.n_used(),
        hard: l.cnf,
        soft: soft.into_iter().collect(),
        offset,
        definitions: l.definitions,
        instance_lits,
    }
}

struct Lowering<'a> {
    g: &'a Grounding,
    encoding: CardEncoding,
    cnf: Cnf,
    vars: BasicVarManager,
    defs: Vec<Option<Lit>>,
    definitions: BTreeMap<Var, Definition>,
}

impl Lowering<'_> {
    /// A literal `t` with `t → node` (the node itself for literals).
    fn define(&mut self, id: NodeId) -> Lit {
        if let Some(l) = self.defs[id.0 as usize] {
            return l;
        }
        let lit = match self.g.formulas.node(id) {
            Node::Lit(l) => *l,
            Node::Const(_) => unreachable!("constants are folded before lowering"),
            Node::And(cs) => {
                let cs = cs.clone();
                let children: Vec<Lit> = cs.iter().map(|c| self.define(*c)).collect();
                let t = self.fresh(Definition::Node(id));
                for c in children {
                    self.cnf.add_clause([!t, c].into_iter().collect());
                }
                t
            }
            Node::Or(cs) => {
                let cs = cs.clone();
                let mut clause: Vec<Lit> = cs.iter().map(|c| self.define(*c)).collect();
                let t = self.fresh(Definition::Node(id));
                clause.insert(0, !t);
                self.cnf.add_clause(clause.into_iter().collect());
                t
            }
            Node::AtLeast(k, cs) => {
                let (k, cs) = (*k as usize, cs.clone());
                let negated: Vec<Lit> = cs.iter().map(|c| !self.define(*c)).collect();
                let t = self.fresh(Definition::Node(id));
                let first_register = self.vars.n_used();
                // Σ x ≥ k  ⟺  Σ ¬x ≤ n − k
                let mut sink = Sink { cnf: &mut self.cnf, vars: &mut self.vars };
                card::at_most(self.encoding.encoder(), &negated, negated.len() - k, t, &mut sink);
                for v in first_register..self.vars.n_used() {
                    self.definitions.insert(Var::new(v), Definition::Counter(id));
                }
                t
            }
        };
        self.defs[id.0 as usize] = Some(lit);
        lit
    }

    fn fresh(&mut self, def: Definition) -> Lit {
        let v = self.vars.new_var();
        self.definitions.insert(v, def);
        v.pos_lit()
    }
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
