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
    /// The priority levels folded into the weights of `soft` and `offset`.
    pub levels: Levels,
}

/// The priority levels (`weight W @ LEVEL`) of a lexicographic objective,
/// highest first. Each level's weights are multiplied by its `scale`, which
/// is larger than the scaled weight of all lower levels together: so the
/// one number `soft` and `offset` add up to orders solutions exactly as the
/// levels one after the other, any MaxSAT solver reads it (WCNF), and
/// [`Levels::split`] recovers each level's own weight from it.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Levels(Vec<Level>);

/// One priority level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Level {
    /// The `@ LEVEL` written (0 when none is).
    pub priority: i64,
    /// What the level's weights are multiplied by: 1 for the lowest.
    pub scale: u64,
}

impl Default for Levels {
    /// One level, 0, with weights as written: every program without `@`.
    fn default() -> Self {
        Levels(vec![Level { priority: 0, scale: 1 }])
    }
}

impl Levels {
    /// The levels of the given `(priority, total weight)` pairs. Each level's scale is one more
    /// than the scaled total of all lower levels (so it is the scale below times one more than the
    /// total below), the least that keeps the levels apart.
    ///
    /// # Errors
    /// The lowest priority at which the scaled total exceeds `max`.
    pub fn of(mut totals: Vec<(i64, u64)>, max: u64) -> Result<Levels, i64> {
        totals.sort_unstable();
        totals.dedup_by(|b, a| {
            let same = a.0 == b.0;
            if same {
                a.1 = a.1.saturating_add(b.1);
            }
            same
        });
        if totals.is_empty() {
            return Ok(Levels::default());
        }
        let mut levels = Vec::with_capacity(totals.len());
        let (mut scale, mut scaled_total) = (1u128, 0u128);
        for (i, (priority, total)) in totals.iter().enumerate() {
            if i > 0 {
                scale = scaled_total + 1;
            }
            scaled_total += scale * u128::from(*total);
            let scale = u64::try_from(scale).ok().filter(|_| scaled_total <= u128::from(max)).ok_or(*priority)?;
            levels.push(Level { priority: *priority, scale });
        }
        levels.reverse();
        Ok(Levels(levels))
    }

    /// The levels, highest first.
    pub fn iter(&self) -> impl Iterator<Item = &Level> {
        self.0.iter()
    }

    /// Number of levels (at least 1).
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Always false: there is at least one level.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The scale of the level `priority`; 1 for a level not listed.
    pub fn scale_of(&self, priority: i64) -> u64 {
        self.0.iter().find(|l| l.priority == priority).map_or(1, |l| l.scale)
    }

    /// The own weight of level `i` (0: the highest) in a scaled `weight` (an
    /// objective value or one soft literal's merged weight). Each scale divides
    /// the one above it, so the part below level `i - 1` is the remainder by its scale.
    pub fn own(&self, weight: u64, i: usize) -> u64 {
        let rest = if i == 0 { weight } else { weight % self.0[i - 1].scale };
        rest / self.0[i].scale
    }

    /// Each level's own weight in a scaled `weight`, highest first.
    pub fn split(&self, weight: u64) -> Vec<u64> {
        (0..self.0.len()).map(|i| self.own(weight, i)).collect()
    }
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
