//! The fused masses as the rules read them: quantised to whole units of
//! 1/10000 on input, so that `mass(P, S) >= 30%` compares integers exactly
//! and a rule's verdict does not hang on the last bits of a float.

use super::grid::{CategoricalMap, Cell, Grid, MassMap};
use super::mass::Mass;
use super::state::State;

/// Units of mass per 1 (a mass of 0.4437 is 4437 units).
pub const UNITS: u32 = 10_000;

/// What a mass test reads at a cell (`mass`, `belief`, `plausibility`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MassOf {
    /// `mass(P, S)`: m({S}) for a state S (`unknown` is m(Θ), `conflict` m(∅)).
    Mass(State),
    /// `belief(P, S)` for S empty or occupied: Bel({S}) = m({S}), the mass committed to S alone.
    Belief(State),
    /// `plausibility(P, S)` for S empty or occupied: Pl({S}) = m({S}) + m(Θ), the mass that does not exclude S.
    Plausibility(State),
}

impl MassOf {
    /// The function's name as written.
    pub const fn name(self) -> &'static str {
        match self {
            MassOf::Mass(_) => "mass",
            MassOf::Belief(_) => "belief",
            MassOf::Plausibility(_) => "plausibility",
        }
    }

    /// The state it is about.
    pub const fn state(self) -> State {
        match self {
            MassOf::Mass(s) | MassOf::Belief(s) | MassOf::Plausibility(s) => s,
        }
    }
}

/// Quantised masses per cell, m(∅), m(e), m(o), m(Θ) in units of 1/[`UNITS`].
#[derive(Clone, Debug, PartialEq)]
pub struct Evidence(Grid<[u16; 4]>);

impl Evidence {
    /// The masses of a mass map, each rounded to the nearest unit.
    pub fn of_masses(m: &MassMap) -> Evidence {
        Evidence(m.map(quantise))
    }

    /// The masses of a categorical map: all of a cell's mass on its state.
    pub fn of_states(m: &CategoricalMap) -> Evidence {
        Evidence(m.map(|s| {
            let mut q = [0u16; 4];
            q[s.mask() as usize] = UNITS as u16;
            q
        }))
    }

    /// Quantised masses as they are, per cell.
    pub fn from_grid(units: Grid<[u16; 4]>) -> Evidence {
        Evidence(units)
    }

    /// The quantised masses of every cell.
    pub fn grid(&self) -> &Grid<[u16; 4]> {
        &self.0
    }

    /// The quantised masses of `c`: m(∅), m(e), m(o), m(Θ) in units.
    pub fn units(&self, c: Cell) -> [u16; 4] {
        *self.0.get(c)
    }

    /// Sets the masses of `c`, rounded to units as on reading; returns whether they changed.
    pub fn set(&mut self, c: Cell, mass: &Mass) -> bool {
        let q = quantise(mass);
        let old = self.0.get_mut(c);
        let changed = *old != q;
        *old = q;
        changed
    }

    /// What `of` reads at `c`, in units.
    pub fn get(&self, c: Cell, of: MassOf) -> u32 {
        let q = self.0.get(c);
        let m = |s: State| u32::from(q[s.mask() as usize]);
        match of {
            MassOf::Mass(s) | MassOf::Belief(s) => m(s),
            MassOf::Plausibility(s) => m(s) + m(State::Unknown),
        }
    }
}

/// What `of` reads at `c`: from the quantised masses when there are any, else
/// from the fused state (a categorical map has masses 0 and 1).
pub fn units_at(evidence: Option<&Evidence>, fused: &CategoricalMap, c: Cell, of: MassOf) -> u32 {
    match evidence {
        Some(e) => e.get(c, of),
        None => {
            let s = *fused.get(c);
            let on = |t: State| if s == t { UNITS } else { 0 };
            match of {
                MassOf::Mass(t) | MassOf::Belief(t) => on(t),
                MassOf::Plausibility(t) => on(t) + on(State::Unknown),
            }
        }
    }
}

/// [`units_at`] at a position that may lie off the grid: a cell outside has
/// no evidence, the vacuous mass function m(Θ) = 1.
pub fn units_or_vacuous(evidence: Option<&Evidence>, fused: &CategoricalMap, c: Option<Cell>, of: MassOf) -> u32 {
    match (c, of) {
        (Some(c), of) => units_at(evidence, fused, c, of),
        (None, MassOf::Mass(State::Unknown) | MassOf::Plausibility(_)) => UNITS,
        (None, _) => 0,
    }
}

fn quantise(mass: &Mass) -> [u16; 4] {
    let mut q = [0u16; 4];
    for (i, v) in mass.0.iter().enumerate() {
        // Validated masses lie in [0, 1]; the clamp keeps a rounding excess in range.
        q[i] = (v.clamp(0.0, 1.0) * f64::from(UNITS)).round() as u16;
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masses_round_to_units_and_plausibility_adds_theta() {
        let m = MassMap::from_cells(1, 1, vec![Mass::new(0.1, 0.44374, 0.3, 0.15626)]).expect("shape");
        let e = Evidence::of_masses(&m);
        let c = Cell::new(0, 0);
        assert_eq!(e.get(c, MassOf::Mass(State::Empty)), 4437);
        assert_eq!(e.get(c, MassOf::Belief(State::Occupied)), 3000);
        assert_eq!(e.get(c, MassOf::Plausibility(State::Empty)), 4437 + 1563);
        assert_eq!(e.get(c, MassOf::Mass(State::Conflict)), 1000);
    }

    #[test]
    fn a_categorical_map_has_masses_zero_and_one() {
        let m = CategoricalMap::from_cells(2, 1, vec![State::Occupied, State::Unknown]).expect("shape");
        let e = Evidence::of_masses(&m.map(|s| Mass::categorical(*s)));
        for c in [Cell::new(0, 0), Cell::new(1, 0)] {
            for of in
                [MassOf::Mass(State::Occupied), MassOf::Plausibility(State::Occupied), MassOf::Mass(State::Unknown)]
            {
                assert_eq!(e.get(c, of), units_at(None, &m, c, of));
            }
        }
        assert_eq!(e.get(Cell::new(1, 0), MassOf::Plausibility(State::Empty)), UNITS);
    }
}
