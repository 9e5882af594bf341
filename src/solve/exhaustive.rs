//! Exact solving of tiny components by enumeration. Most components of a real
//! map are a single cell with its own instances (a few variables), where
//! starting a CDCL solver would cost more than trying every assignment.

use super::components::Component;
use rustsat::types::Lit;

/// Components with at most this many variables are enumerated.
pub const MAX_VARS: usize = 12;

/// The cheapest assignment (lowest index among equals), or `None` when the hard clauses are unsatisfiable.
pub fn solve(c: &Component) -> Option<(Vec<bool>, u64)> {
    let n = c.vars.len();
    let hard = c.hard.iter().map(|cl| cl.iter().copied());
    let (a, cost) = solve_view(n, hard, c.soft.iter().copied())?;
    Some(((0..n).map(|i| a >> i & 1 == 1).collect(), cost))
}

/// [`solve`] over clauses and softs given as local literals, without a
/// [`Component`]: the assignment as bits (bit i: local variable i) and its cost.
pub fn solve_view<C: Iterator<Item = Lit>>(
    n: usize,
    hard: impl Iterator<Item = C>,
    soft: impl Iterator<Item = (Lit, u64)>,
) -> Option<(u32, u64)> {
    debug_assert!(n <= MAX_VARS);
    // A clause as (positive mask, negative mask): satisfied iff a & pos != 0 or !a & neg != 0.
    let masks: Vec<(u32, u32)> = hard
        .map(|cl| {
            cl.fold((0, 0), |(p, q), l| {
                let bit = 1u32 << l.var().idx();
                if l.is_neg() {
                    (p, q | bit)
                } else {
                    (p | bit, q)
                }
            })
        })
        .collect();
    let softs: Vec<(u32, bool, u64)> = soft.map(|(l, w)| (1u32 << l.var().idx(), l.is_neg(), w)).collect();
    let mut best: Option<(u32, u64)> = None;
    for a in 0u32..(1 << n) {
        if !masks.iter().all(|(p, q)| a & p != 0 || !a & q != 0) {
            continue;
        }
        let cost: u64 = softs.iter().filter(|(bit, neg, _)| (a & bit != 0) == *neg).map(|(_, _, w)| w).sum();
        if best.is_none_or(|(_, b)| cost < b) {
            best = Some((a, cost));
        }
    }
    best
}
