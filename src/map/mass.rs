//! Mass functions over the subsets of Θ = {e, o}, their conjunctive combination
//! and categorical conversion.

use super::state::State;

/// A (possibly unnormalised) mass function: masses indexed by subset mask,
/// m(∅), m(e), m(o), m(Θ) — the channel order of `.npy` mass maps.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Mass(pub [f64; 4]);

/// How far the masses of a cell may be from summing to one.
pub const SUM_TOLERANCE: f64 = 1e-9;

impl Mass {
    /// Total ignorance: m(Θ) = 1, the neutral element of the conjunctive rule.
    pub const VACUOUS: Mass = Mass([0.0, 0.0, 0.0, 1.0]);

    /// The masses m(∅), m(e), m(o), m(Θ), in channel order; not validated (see [`Mass::validate`]).
    pub const fn new(conflict: f64, empty: f64, occupied: f64, unknown: f64) -> Mass {
        Mass([conflict, empty, occupied, unknown])
    }

    /// The categorical mass function that puts everything on one state.
    pub fn categorical(s: State) -> Mass {
        let mut m = [0.0; 4];
        m[s.mask() as usize] = 1.0;
        Mass(m)
    }

    /// The mass on the subset `s`.
    pub fn get(&self, s: State) -> f64 {
        self.0[s.mask() as usize]
    }

    /// Conjunctive rule of combination (Eq. 4/5): m(A) = Σ_{B∩C=A} m1(B)·m2(C).
    pub fn combine(&self, other: &Mass) -> Mass {
        let [c1, e1, o1, t1] = self.0;
        let [c2, e2, o2, t2] = other.0;
        let e = e1 * e2 + e1 * t2 + t1 * e2;
        let o = o1 * o2 + o1 * t2 + t1 * o2;
        let t = t1 * t2;
        // m(∅) summed directly (the pairs with empty intersection), not as
        // 1 − e − o − Θ: that difference can round to a tiny negative mass.
        let c = c1 + c2 - c1 * c2 + e1 * o2 + o1 * e2;
        Mass([c, e, o, t])
    }

    /// Categorical conversion (Eq. 8): the subset with the largest mass;
    /// ties go to the first of ∅, o, e, Θ (SEMANTICS §1).
    pub fn categorize(&self) -> State {
        const TIE_ORDER: [State; 4] = [State::Conflict, State::Occupied, State::Empty, State::Unknown];
        let mut best = TIE_ORDER[0];
        for s in &TIE_ORDER[1..] {
            if self.get(*s) > self.get(best) {
                best = *s;
            }
        }
        best
    }

    /// Why this is not a valid mass function, if it is not.
    ///
    /// # Errors
    /// [`MassError::NotANumber`] or [`MassError::Negative`] naming the first bad subset (∅, e, o, Θ order), or
    /// [`MassError::BadSum`] when the masses miss 1 by more than [`SUM_TOLERANCE`].
    pub fn validate(&self) -> Result<(), MassError> {
        for s in State::ALL {
            let v = self.get(s);
            if v.is_nan() {
                return Err(MassError::NotANumber(s));
            }
            if v < 0.0 {
                return Err(MassError::Negative(s, v));
            }
        }
        let sum: f64 = self.0.iter().sum();
        if (sum - 1.0).abs() > SUM_TOLERANCE {
            return Err(MassError::BadSum(sum));
        }
        Ok(())
    }
}

/// What is wrong with a cell's masses.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum MassError {
    /// A mass is NaN, e.g. a `.npy` cell with `nan` in its o channel; names that subset.
    #[error("mass on {0} is NaN")]
    NotANumber(State),
    /// A mass is below zero, e.g. m(e) = −0.1; names the subset and gives the mass.
    #[error("mass on {0} is negative ({1})")]
    Negative(State, f64),
    /// The masses are valid numbers but miss 1 by more than [`SUM_TOLERANCE`], e.g. (0, 0.5, 0.4, 0) summing to 0.9; gives the sum.
    #[error("masses sum to {0}, not 1 (tolerance 1e-9)")]
    BadSum(f64),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vacuous_is_neutral() {
        let m = Mass::new(0.1, 0.5, 0.3, 0.1);
        let c = m.combine(&Mass::VACUOUS);
        for i in 0..4 {
            assert!((c.0[i] - m.0[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn figure_one_conflict() {
        // Cell (4,0) of the paper's Fig. 1: m1(e) = 0.9, m2(o) = 0.9 fuse to m(∅) ≈ 0.8.
        let m1 = Mass::new(0.0, 0.9, 0.0, 0.1);
        let m2 = Mass::new(0.0, 0.0, 0.9, 0.1);
        let m = m1.combine(&m2);
        assert!((m.get(State::Conflict) - 0.81).abs() < 1e-12);
        assert_eq!(m.categorize(), State::Conflict);
    }

    #[test]
    fn ties_prefer_conflict_then_occupied() {
        assert_eq!(Mass::new(0.25, 0.25, 0.25, 0.25).categorize(), State::Conflict);
        assert_eq!(Mass::new(0.0, 0.5, 0.5, 0.0).categorize(), State::Occupied);
        assert_eq!(Mass::new(0.0, 0.5, 0.0, 0.5).categorize(), State::Empty);
    }
}
