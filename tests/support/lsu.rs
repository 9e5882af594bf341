//! An exact MaxSAT solver independent of gridlore's: it reads a WCNF file
//! back from text, splits it into variable-disjoint parts with its own union-find,
//! and runs linear SAT-UNSAT search on each (tighten "cost < best" with a
//! generalized totalizer until unsatisfiable) — no cores, no OLL.

use rustsat::encodings::pb::{BoundUpper, GeneralizedTotalizer};
use rustsat::instances::{BasicVarManager, ManageVars};
use rustsat::solvers::{Solve, SolveIncremental, SolverResult};
use rustsat::types::{Lit, TernaryVal, Var};
use rustsat_cadical::CaDiCaL;

pub struct Wcnf {
    pub n_vars: u32,
    pub hard: Vec<Vec<Lit>>,
    pub soft: Vec<(Vec<Lit>, u64)>,
    pub offset: u64,
}

fn lit(token: &str) -> Lit {
    let v: i64 = token.parse().expect("literal");
    let var = Var::new((v.unsigned_abs() - 1) as u32);
    if v < 0 {
        var.neg_lit()
    } else {
        var.pos_lit()
    }
}

/// Parses the MaxSAT Evaluation 2022 format (and `c offset W`).
pub fn parse(text: &str) -> Wcnf {
    let mut w = Wcnf { n_vars: 0, hard: Vec::new(), soft: Vec::new(), offset: 0 };
    for line in text.lines() {
        let tokens: Vec<&str> = line.split_whitespace().collect();
        match tokens.first() {
            None => {}
            Some(&"c") if tokens.get(1) == Some(&"offset") => w.offset = tokens[2].parse().expect("offset"),
            Some(&"c") => {}
            Some(&"h") => w.hard.push(tokens[1..tokens.len() - 1].iter().map(|t| lit(t)).collect()),
            Some(weight) => {
                let lits: Vec<Lit> = tokens[1..tokens.len() - 1].iter().map(|t| lit(t)).collect();
                w.soft.push((lits, weight.parse().expect("weight")));
            }
        }
    }
    let max = w.hard.iter().flatten().chain(w.soft.iter().flat_map(|(c, _)| c)).map(|l| l.var().idx32() + 1).max();
    w.n_vars = max.unwrap_or(0);
    w
}

/// The optimum cost of the file (its offset included): the sum over its
/// variable-disjoint parts.
pub fn optimum(w: &Wcnf) -> u64 {
    let n = w.n_vars as usize;
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for c in w.hard.iter().chain(w.soft.iter().map(|(c, _)| c)) {
        for pair in c.windows(2) {
            let (a, b) = (find(&mut parent, pair[0].var().idx()), find(&mut parent, pair[1].var().idx()));
            parent[a] = b;
        }
    }
    let mut parts: std::collections::BTreeMap<usize, Wcnf> = std::collections::BTreeMap::new();
    let mut part = |c: &[Lit], parent: &mut Vec<usize>| {
        let root = find(parent, c.first().map_or(0, |l| l.var().idx()));
        parts.entry(root).or_insert_with(|| Wcnf { n_vars: w.n_vars, hard: vec![], soft: vec![], offset: 0 }).n_vars =
            w.n_vars;
        root
    };
    let mut hard_of = Vec::new();
    for c in &w.hard {
        hard_of.push(part(c, &mut parent));
    }
    let mut soft_of = Vec::new();
    for (c, _) in &w.soft {
        soft_of.push(part(c, &mut parent));
    }
    for (c, r) in w.hard.iter().zip(hard_of) {
        parts.get_mut(&r).expect("part").hard.push(c.clone());
    }
    for (s, r) in w.soft.iter().zip(soft_of) {
        parts.get_mut(&r).expect("part").soft.push(s.clone());
    }
    w.offset + parts.values().map(lsu).sum::<u64>()
}

/// Linear SAT-UNSAT search on one part (its offset is not included).
fn lsu(w: &Wcnf) -> u64 {
    let mut solver = CaDiCaL::default();
    let mut vars = BasicVarManager::from_next_free(Var::new(w.n_vars));
    for c in &w.hard {
        solver.add_clause(c.iter().copied().collect()).expect("clause");
    }
    // Relax every soft clause C by a fresh r: C ∨ r, and pay w when r holds.
    let relax: Vec<(Lit, u64)> = w
        .soft
        .iter()
        .map(|(c, weight)| {
            let r = vars.new_var().pos_lit();
            let mut clause = c.clone();
            clause.push(r);
            solver.add_clause(clause.into_iter().collect()).expect("clause");
            (r, *weight)
        })
        .collect();
    let mut assumps: Vec<Lit> = Vec::new();
    let mut best = u64::MAX;
    loop {
        match solver.solve_assumps(&assumps).expect("solve") {
            SolverResult::Sat => {
                let value = |l: Lit| solver.lit_val(l).expect("value") == TernaryVal::True;
                let cost: u64 = w.soft.iter().filter(|(c, _)| !c.iter().any(|l| value(*l))).map(|(_, w)| w).sum();
                best = best.min(cost);
                if best == 0 {
                    return 0;
                }
                let mut gte: GeneralizedTotalizer = relax.iter().map(|(r, w)| (*r, *w as usize)).collect();
                let ub = best as usize - 1;
                gte.encode_ub(ub..=ub, &mut solver, &mut vars).expect("encode");
                assumps = gte.enforce_ub(ub).expect("enforce");
            }
            SolverResult::Unsat => return best,
            SolverResult::Interrupted => unreachable!("no limits are set"),
        }
    }
}
