//! Lowering: ground instances to weighted CNF.
//!
//! Each soft instance is reified by the literal that defines its body and
//! carries the rule's weight as a unit soft clause; hard instances assert that
//! literal. Definitions are Tseitin's, in positive polarity only
//! (Plaisted–Greenbaum): formulas are in negation normal form and every use is
//! positive, so `t → body` is all that is needed and the optimum is unchanged.
//! Shared formula nodes get one definition each. Count thresholds go through a
//! [`card::CardinalityEncoding`].

pub mod encode;
pub mod names;

use crate::ground::cells::CellVars;
use crate::ground::formula::{Node, NodeId};
use crate::ground::Grounding;
use crate::ir::Program;
use encode::card::{self, CardEncoding, Sink};
use rustsat::instances::{BasicVarManager, Cnf, ManageVars};
use rustsat::types::{Lit, Var};
use std::collections::BTreeMap;

use crate::cnf::{Definition, WeightedCnf};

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
    for d in (0..g.cells.uncertain().len() as u32).filter(|d| g.cells.excludes_conflict(*d)) {
        l.cnf.add_clause([CellVars::empty_var(d).pos_lit(), CellVars::occupied_var(d).pos_lit()].into_iter().collect());
    }
    let mut soft: BTreeMap<Lit, u64> = BTreeMap::new();
    let mut offset = 0;
    let mut instance_lits = Vec::with_capacity(g.instances.len());
    for (i, inst) in g.instances.iter().enumerate() {
        let weight = g.scaled_weight(program, i);
        let lit = match inst.body.constant() {
            Some(holds) => {
                if !holds {
                    offset += weight.unwrap_or(0);
                }
                None
            }
            None => Some(l.define(inst.body)),
        };
        instance_lits.push(lit);
        if let Some(lit) = lit {
            match weight {
                Some(w) => *soft.entry(lit).or_insert(0) += w,
                None => l.cnf.add_clause([lit].into_iter().collect()),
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
        levels: g.levels.clone(),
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
