//! An exact MaxSAT solver independent of gridlore's: it reads a WCNF file
//! back from text, splits it into variable-disjoint parts with its own union-find,
//! and solves each by weighted Fu–Malik (WPM1) — not OLL, and no cardinality
//! encodings from rustsat.

use gridlore::solve::sat::{Answer, Cadical, SatSolver};
use gridlore::solve::Deadline;
use rustsat::types::{Lit, Var};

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
    optimum_within(w, None).expect("no time limit")
}

/// [`optimum`], or `None` when a part takes longer than `limit` (WPM1 can be
/// exponentially slower than core-guided search with cardinality constraints).
pub fn optimum_within(w: &Wcnf, limit: Option<std::time::Duration>) -> Option<u64> {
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
    let deadline = Deadline::after(limit);
    let mut total = w.offset;
    for part in parts.values() {
        total += wpm1(part, &deadline)?;
    }
    Some(total)
}

/// Weighted Fu–Malik (WPM1: C. Ansótegui, M. L. Bonet, J. Levy, "Solving
/// (Weighted) Partial MaxSAT through Satisfiability Testing", SAT 2009) on one
/// part (its offset is not included), on variables renumbered densely.
///
/// Each soft clause `C` gets a blocker `a` (hard `C ∨ a`, assumed `¬a`). A
/// core of least weight `w` adds `w` to the bound; each clause of the core
/// heavier than `w` is split into a copy of weight `w` and one of the rest;
/// every copy in the core gains a fresh relaxation variable, with at most one
/// of them true. When the assumptions hold, the bound is the optimum. A
/// different algorithm and different bookkeeping from gridlore's OLL, so the
/// two do not share a bug.
fn wpm1(part: &Wcnf, deadline: &Deadline) -> Option<u64> {
    let mut local: std::collections::BTreeMap<Var, Var> = std::collections::BTreeMap::new();
    let mut rename = |l: &Lit| {
        let next = Var::new(local.len() as u32);
        let v = *local.entry(l.var()).or_insert(next);
        if l.is_neg() {
            v.neg_lit()
        } else {
            v.pos_lit()
        }
    };
    let hard: Vec<Vec<Lit>> = part.hard.iter().map(|c| c.iter().map(&mut rename).collect()).collect();
    let soft: Vec<(Vec<Lit>, u64)> = part.soft.iter().map(|(c, w)| (c.iter().map(&mut rename).collect(), *w)).collect();
    let mut next_var = local.len() as u32;
    let mut fresh = || {
        next_var += 1;
        Var::new(next_var - 1).pos_lit()
    };
    let mut solver = Cadical::new(next_var_hint(&soft, local.len() as u32), *deadline);
    for c in &hard {
        solver.add(c);
    }
    // Active soft clauses: (clause, weight, blocker).
    let mut active: Vec<(Vec<Lit>, u64, Lit)> = Vec::new();
    for (c, w) in soft {
        let a = fresh();
        solver.add(&c.iter().copied().chain([a]).collect::<Vec<_>>());
        active.push((c, w, a));
    }
    let mut bound = 0u64;
    // Stratified (Ansótegui, Bonet, Gabàs, Levy, "Improving SAT-based weighted
    // MaxSAT solvers", CP 2012): the heavy clauses first, the threshold lowered
    // when they hold; complete once it is at the lightest weight.
    let next_below = |active: &[(Vec<Lit>, u64, Lit)], t: u64| active.iter().map(|c| c.1).filter(|w| *w < t).max();
    let mut threshold = next_below(&active, u64::MAX).unwrap_or(0);
    loop {
        let assumps: Vec<Lit> = active.iter().filter(|c| c.1 >= threshold).map(|(_, _, a)| !*a).collect();
        match solver.solve_under(&assumps) {
            Answer::Sat => match next_below(&active, threshold) {
                None => return Some(bound),
                Some(t) => {
                    threshold = t;
                    continue;
                }
            },
            Answer::Unsat => {}
            Answer::Interrupted => return None,
        }
        let failed = solver.failed(&assumps);
        assert!(!failed.is_empty(), "the hard clauses are unsatisfiable");
        let in_core: Vec<usize> = (0..active.len()).filter(|i| failed.contains(&!active[*i].2)).collect();
        let wmin = in_core.iter().map(|i| active[*i].1).min().expect("a core");
        bound += wmin;
        let mut relax = Vec::new();
        for &i in &in_core {
            let (clause, w, a) = active[i].clone();
            // The old blocker is set for good: its clause is replaced below.
            solver.add(&[a]);
            if w > wmin {
                let rest = fresh();
                solver.add(&clause.iter().copied().chain([rest]).collect::<Vec<_>>());
                active.push((clause.clone(), w - wmin, rest));
            }
            let r = fresh();
            relax.push(r);
            let mut relaxed = clause;
            relaxed.push(r);
            let b = fresh();
            solver.add(&relaxed.iter().copied().chain([b]).collect::<Vec<_>>());
            active[i] = (relaxed, wmin, b);
        }
        // At most one relaxation variable of the core: pairwise (cores are small).
        for (j, x) in relax.iter().enumerate() {
            for y in &relax[j + 1..] {
                solver.add(&[!*x, !*y]);
            }
        }
    }
}

/// Variables to reserve up front: the part's own and one blocker per soft clause.
fn next_var_hint(soft: &[(Vec<Lit>, u64)], own: u32) -> u32 {
    own + soft.len() as u32
}
