//! Readable names for CNF variables and a readable listing of a weighted CNF:
//! how an expert sees what a rule compiles to, and what snapshot tests pin down.

use crate::cnf::{Definition, WeightedCnf};
use crate::ground::cells::CellVars;
use crate::ground::formula::{Formulas, Node, NodeId};
use crate::ground::Grounding;
use crate::ir::Program;
use rustsat::types::{Lit, Var};
use std::fmt::Write;

/// `e(x,y)` / `o(x,y)` for cell variables ("empty possible", "occupied possible"),
/// `t<n>` for definitions, `s<n>` for counter registers (n = 1-based DIMACS index).
pub fn var_name(g: &Grounding, cnf: &WeightedCnf, v: Var) -> String {
    if v.idx32() < g.cells.n_vars() {
        let (d, occupied) = CellVars::decode(v);
        let c = g.cells.uncertain()[d as usize];
        format!("{}({},{})", if occupied { 'o' } else { 'e' }, c.x, c.y)
    } else {
        match cnf.definitions.get(&v) {
            Some(Definition::Counter(_)) => format!("s{}", v.idx32() + 1),
            _ => format!("t{}", v.idx32() + 1),
        }
    }
}

/// The [`var_name`] of the literal's variable, prefixed with `¬` when it is negative, e.g. `¬o(3,4)`.
pub fn lit_name(g: &Grounding, cnf: &WeightedCnf, l: Lit) -> String {
    let name = var_name(g, cnf, l.var());
    if l.is_neg() {
        format!("¬{name}")
    } else {
        name
    }
}

/// A formula node written with cell-variable names.
pub fn formula_text(g: &Grounding, cnf: &WeightedCnf, f: &Formulas, id: NodeId) -> String {
    let join = |cs: &[NodeId], sep: &str| cs.iter().map(|c| formula_text(g, cnf, f, *c)).collect::<Vec<_>>().join(sep);
    match f.node(id) {
        Node::Const(v) => v.to_string(),
        Node::Lit(l) => lit_name(g, cnf, *l),
        Node::And(cs) => format!("({})", join(cs, " ∧ ")),
        Node::Or(cs) => format!("({})", join(cs, " ∨ ")),
        Node::AtLeast(k, cs) => format!("atleast {k} of [{}]", join(cs, ", ")),
    }
}

/// A listing of the instances (which rule, which cell, body, literal) and all clauses.
pub fn listing(program: &Program, g: &Grounding, cnf: &WeightedCnf) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "instances:");
    for (i, inst) in g.instances.iter().enumerate() {
        let rule = &program.rules[inst.rule as usize];
        let weight = match g.weight(program, i) {
            Some(w) => format!("weight {w}"),
            None => "hard".to_owned(),
        };
        let lit = match cnf.instance_lits[i] {
            Some(l) => lit_name(g, cnf, l),
            None => "constant".to_owned(),
        };
        let _ = writeln!(
            out,
            "  {} at ({},{}) {weight}: {} ↦ {lit}",
            rule.name,
            inst.cell.x,
            inst.cell.y,
            formula_text(g, cnf, &g.formulas, inst.body)
        );
    }
    let _ = writeln!(out, "offset: {}", cnf.offset);
    if cnf.levels.len() > 1 {
        let levels: Vec<String> = cnf.levels.iter().map(|l| format!("@{} x {}", l.priority, l.scale)).collect();
        let _ = writeln!(out, "levels (weights scaled): {}", levels.join(", "));
    }
    let _ = writeln!(out, "soft:");
    for (l, w) in &cnf.soft {
        let _ = writeln!(out, "  {w}: {}", lit_name(g, cnf, *l));
    }
    let _ = writeln!(out, "hard:");
    for clause in cnf.hard.iter() {
        let lits: Vec<String> = clause.iter().map(|l| lit_name(g, cnf, *l)).collect();
        let _ = writeln!(out, "  {}", lits.join(" ∨ "));
    }
    out
}

/// The ground instances anchored at `cell`: for each its formula, its literal,
/// the clauses that define it (Tseitin definitions and counter registers of
/// every sub-formula) and the "no new conflict" clauses of the cells it reads.
pub fn cell_listing(program: &Program, g: &Grounding, cnf: &WeightedCnf, cell: crate::map::Cell) -> String {
    let mut out = String::new();
    let mut any = false;
    for (i, inst) in g.instances.iter().enumerate().filter(|(_, i)| i.cell == cell) {
        any = true;
        let rule = &program.rules[inst.rule as usize];
        let weight = match g.weight(program, i) {
            Some(w) => format!("soft, weight {w}"),
            None => "hard".to_owned(),
        };
        let _ = writeln!(out, "rule {} at ({},{}), {weight}", rule.name, cell.x, cell.y);
        let _ = writeln!(out, "  formula: {}", formula_text(g, cnf, &g.formulas, inst.body));
        let Some(lit) = cnf.instance_lits[i] else {
            let verdict =
                if inst.body == NodeId::TRUE { "always satisfied" } else { "never satisfied (counted in the offset)" };
            let _ = writeln!(out, "  constant: {verdict}; no clauses");
            continue;
        };
        let _ = writeln!(out, "  literal: {}", lit_name(g, cnf, lit));
        let nodes = reachable(&g.formulas, inst.body);
        let mut vars: Vec<Var> = cnf
            .definitions
            .iter()
            .filter(|(_, d)| match d {
                Definition::Node(n) | Definition::Counter(n) => nodes.binary_search(n).is_ok(),
            })
            .map(|(v, _)| *v)
            .collect();
        // Cells the instance reads, by their dense index (two variables per cell).
        let cells_read: Vec<u32> = g.formulas.support(inst.body).iter().map(|l| l.var().idx32() / 2).collect();
        vars.sort_unstable();
        let _ = writeln!(out, "  clauses:");
        for clause in cnf.hard.iter() {
            let defines = clause.iter().any(|l| vars.binary_search(&l.var()).is_ok());
            let no_conflict = clause.len() == 2
                && clause.iter().all(|l| l.is_pos() && l.var().idx32() < g.cells.n_vars())
                && clause[0].var().idx32() / 2 == clause[1].var().idx32() / 2
                && cells_read.contains(&(clause[0].var().idx32() / 2));
            if defines || no_conflict {
                let lits: Vec<String> = clause.iter().map(|l| lit_name(g, cnf, *l)).collect();
                let _ = writeln!(out, "    {}", lits.join(" ∨ "));
            }
        }
    }
    if !any {
        let _ = writeln!(out, "no rule has an instance at ({},{})", cell.x, cell.y);
    }
    out
}

/// Every node below `id`, sorted.
fn reachable(f: &Formulas, id: NodeId) -> Vec<NodeId> {
    let mut seen = vec![id];
    let mut stack = vec![id];
    while let Some(n) = stack.pop() {
        if let Node::And(cs) | Node::Or(cs) | Node::AtLeast(_, cs) = f.node(n) {
            for c in cs {
                if !seen.contains(c) {
                    seen.push(*c);
                    stack.push(*c);
                }
            }
        }
    }
    seen.sort_unstable();
    seen
}
