//! How strongly the rules hold a derived cell, and the masses a derived map
//! gives it (`solve -o derived.npy`, SEMANTICS §3.10).
//!
//! The strength of a changed cell is its **keep cost**: the weight the
//! derived map would lose if that cell alone went back to its fused state,
//! every other cell as derived (a hard instance broken by it makes the cost
//! infinite). It takes one pass over the instances, where re-solving every
//! cell's component with the cell forced back (`explain --cell`'s
//! counterfactuals) would take one solve per cell; the keep cost bounds that
//! counterfactual from above.

use crate::derive::Run;
use crate::ground::cells::CellVars;
use crate::ground::formula::NodeId;
use crate::ground::Grounding;
use crate::ir::Program;
use crate::map::{CategoricalMap, Cell, Mass, MassMap, State};
use rustsat::types::Lit;

/// The default mass scale K: a keep cost of K gives the derived state mass 3/4.
pub const DEFAULT_MASS_SCALE: u64 = 10;

/// What holds a changed cell in its derived state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum KeepCost {
    /// Going back would lose this much weight (in the objective's scaled units).
    Weight(u64),
    /// Going back would break a hard rule.
    Hard,
}

/// The keep cost of every cell the derivation changed, by linear cell index
/// (`None` for unchanged cells).
pub fn keep_costs(program: &Program, fused: &CategoricalMap, run: &Run) -> Vec<Option<KeepCost>> {
    let g = &run.grounding;
    // Per changed cell, by dense index: weight lost minus weight won by going back, and whether a hard instance breaks.
    let mut delta: Vec<Option<(i128, bool)>> =
        g.cells.uncertain().iter().map(|c| changed(fused, run, *c).then_some((0, false))).collect();
    tally(program, fused, run, 0..g.instances.len(), |d, change| {
        if let Some(slot) = &mut delta[d as usize] {
            add(slot, change);
        }
    });
    let mut costs = vec![None; fused.len()];
    for (c, d) in g.cells.uncertain().iter().zip(delta) {
        costs[fused.index(*c)] = d.map(finish);
    }
    costs
}

/// The keep cost of `c` alone (`None` when the derivation left it unchanged),
/// from `instances`, which must include every instance whose body reads `c`.
pub fn keep_cost(
    program: &Program,
    fused: &CategoricalMap,
    run: &Run,
    c: Cell,
    instances: impl IntoIterator<Item = usize>,
) -> Option<KeepCost> {
    let g = &run.grounding;
    let dense = g.cells.dense_index(fused, c).filter(|_| changed(fused, run, c))?;
    let mut slot = (0, false);
    tally(program, fused, run, instances, |d, change| {
        if d == dense {
            add(&mut slot, change);
        }
    });
    Some(finish(slot))
}

/// Whether the derivation changed `c`.
fn changed(fused: &CategoricalMap, run: &Run, c: Cell) -> bool {
    run.derivation.derived.get(c) != fused.get(c)
}

/// For every changed cell `d` each of `instances` reads: `on(d, (weight, holds, holds with d put back))`.
fn tally(
    program: &Program,
    fused: &CategoricalMap,
    run: &Run,
    instances: impl IntoIterator<Item = usize>,
    mut on: impl FnMut(u32, (Option<u64>, bool, bool)),
) {
    let g = &run.grounding;
    let model = &run.model;
    let value = |l: Lit| model[l.var().idx()] != l.is_neg();
    for i in instances {
        let inst = &g.instances[i];
        if inst.body.constant().is_some() {
            continue;
        }
        let weight = g.scaled_weight(program, i);
        let holds = g.formulas.eval(inst.body, &value);
        for d in cells_read(g, inst.body) {
            let cell = g.cells.uncertain()[d as usize];
            if changed(fused, run, cell) {
                on(d, (weight, holds, holds_with(g, model, inst.body, d, *fused.get(cell))));
            }
        }
    }
}

/// Adds one instance's change to a cell's (weight lost, hard rule broken).
fn add((lost, hard): &mut (i128, bool), (weight, holds, holds_back): (Option<u64>, bool, bool)) {
    match weight {
        None => *hard |= holds && !holds_back,
        Some(w) => *lost += i128::from(w) * (i128::from(holds) - i128::from(holds_back)),
    }
}

fn finish((lost, hard): (i128, bool)) -> KeepCost {
    if hard {
        KeepCost::Hard
    } else {
        // Not below 0: at a timeout the model may be improvable by going back.
        KeepCost::Weight(u64::try_from(lost.max(0)).unwrap_or(u64::MAX))
    }
}

/// The dense indices of the variable cells a body reads, each once.
pub fn cells_read(g: &Grounding, body: NodeId) -> Vec<u32> {
    let mut cells = Vec::new();
    for l in g.formulas.support(body) {
        if l.var().idx32() < g.cells.n_vars() {
            let (d, _) = CellVars::decode(l.var());
            if !cells.contains(&d) {
                cells.push(d);
            }
        }
    }
    cells
}

/// Whether `body` holds under `model` with the `d`-th variable cell set to `state`.
pub fn holds_with(g: &Grounding, model: &[bool], body: NodeId, d: u32, state: State) -> bool {
    let (ev, ov, mask) = (CellVars::empty_var(d), CellVars::occupied_var(d), state.mask());
    let value = |l: Lit| {
        let v = if l.var() == ev {
            mask & 1 == 1
        } else if l.var() == ov {
            mask & 2 == 2
        } else {
            model[l.var().idx()]
        };
        v != l.is_neg()
    };
    g.formulas.eval(body, &value)
}

/// The masses of a derived cell in state `s` (e, o or Θ) held with `cost`
/// at mass scale `k`: r = Δ / (Δ + K) (1 for a hard rule), m({s}) = (1 + r) / 2,
/// m(Θ) = (1 − r) / 2; a cell derived Θ gets m(Θ) = 1. So m({s}) is at least
/// 1/2 and the cell categorizes to `s` (ties go to e and o before Θ, §1.5).
pub fn derived_mass(s: State, cost: KeepCost, k: u64) -> Mass {
    let r = match cost {
        KeepCost::Hard => 1.0,
        KeepCost::Weight(w) => w as f64 / (w as f64 + k.max(1) as f64),
    };
    let (held, open) = ((1.0 + r) / 2.0, (1.0 - r) / 2.0);
    match s {
        State::Empty => Mass::new(0.0, held, 0.0, open),
        State::Occupied => Mass::new(0.0, 0.0, held, open),
        State::Unknown | State::Conflict => Mass::categorical(s),
    }
}

/// The derived map as masses: every cell the derivation left unchanged keeps
/// its fused masses, every changed cell gets [`derived_mass`].
pub fn derived_masses(program: &Program, fused_masses: &MassMap, fused: &CategoricalMap, run: &Run, k: u64) -> MassMap {
    let costs = keep_costs(program, fused, run);
    let derived = &run.derivation.derived;
    let mut out = fused_masses.clone();
    for (i, cost) in costs.into_iter().enumerate() {
        if let Some(cost) = cost {
            let c = fused.cell_at(i);
            *out.get_mut(c) = derived_mass(*derived.get(c), cost, k);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_masses_categorize_to_the_derived_state() {
        for s in [State::Empty, State::Occupied, State::Unknown] {
            for cost in [KeepCost::Weight(0), KeepCost::Weight(1), KeepCost::Weight(10_000), KeepCost::Hard] {
                let m = derived_mass(s, cost, DEFAULT_MASS_SCALE);
                assert_eq!(m.categorize(), s, "{s} {cost:?}");
                assert!((m.0.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            }
        }
        let m = derived_mass(State::Empty, KeepCost::Weight(10), 10);
        assert_eq!(m.0[1], 0.75);
    }
}
