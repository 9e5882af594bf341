//! What a fit maximises, computed from the cell counts of all training maps
//! pooled (every evaluated cell counts once, SEMANTICS §5).

use crate::eval::metrics::Counts;

/// The figure a fit maximises over the training maps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// ACC: the share of decided cells decided right.
    #[default]
    Acc,
    /// CorD: the share of uncertain cells decided right.
    Cord,
    /// CorD − WroD: cells decided right minus cells decided wrong, per uncertain cell.
    Net,
    /// F1 of the occupied cells: 2·TP / (2·TP + FP + FN).
    F1,
    /// The mean of TPR and TNR.
    Balanced,
    /// Right cells minus λ times wrong ones, per evaluated cell, where λ = p / (1 − p) for the
    /// precision floor p ([`super::FitOptions::precision_floor`]): deciding more cells pays
    /// only where they are right at least a share p of the time, so guessing is never rewarded.
    Precise,
}

/// The precision floor of [`Objective::Precise`] when none is given: λ = 1, CorD − WroD.
pub const DEFAULT_PRECISION_FLOOR: f64 = 0.5;

/// λ of [`Objective::Precise`] for the precision floor `p` (kept below 1).
pub fn wrong_cost(p: f64) -> f64 {
    let p = p.clamp(0.0, 0.9999);
    p / (1.0 - p)
}

impl Objective {
    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Objective::Acc => "acc",
            Objective::Cord => "cord",
            Objective::Net => "net",
            Objective::F1 => "f1",
            Objective::Balanced => "balanced",
            Objective::Precise => "precise",
        }
    }

    /// The figure's name in reports.
    pub fn label(self) -> &'static str {
        match self {
            Objective::Acc => "ACC",
            Objective::Cord => "CorD",
            Objective::Net => "CorD − WroD",
            Objective::F1 => "F1(o)",
            Objective::Balanced => "(TPR + TNR)/2",
            Objective::Precise => "(right − λ·wrong)/n",
        }
    }

    /// The figure on `c`, in [−1, 1]; `None` when it is undefined (no cell decided, say).
    /// [`Objective::Precise`] is taken at [`DEFAULT_PRECISION_FLOOR`].
    pub fn score(self, c: &Counts) -> Option<f64> {
        self.score_at(c, DEFAULT_PRECISION_FLOOR)
    }

    /// The figure on `c`, [`Objective::Precise`] at the precision floor `floor`.
    pub fn score_at(self, c: &Counts, floor: f64) -> Option<f64> {
        let m = c.metrics();
        match self {
            Objective::Acc => m.acc,
            Objective::Cord => m.cor_d,
            // One division of the difference of counts: exact where CorD − WroD would round twice.
            Objective::Net => (c.uncertain > 0).then(|| (c.correct as f64 - c.wrong as f64) / c.uncertain as f64),
            Objective::F1 => (c.tp + c.fp + c.fn_ > 0).then(|| 2.0 * c.tp as f64 / (2 * c.tp + c.fp + c.fn_) as f64),
            Objective::Balanced => Some((m.tpr? + m.tnr?) / 2.0),
            Objective::Precise => {
                (c.uncertain > 0).then(|| (c.correct as f64 - wrong_cost(floor) * c.wrong as f64) / c.uncertain as f64)
            }
        }
    }
}

/// The counts of several maps added up.
pub fn pooled<'a>(counts: impl IntoIterator<Item = &'a Counts>) -> Counts {
    let mut sum = Counts::default();
    for c in counts {
        sum.uncertain += c.uncertain;
        sum.correct += c.correct;
        sum.wrong += c.wrong;
        sum.tp += c.tp;
        sum.fp += c.fp;
        sum.tn += c.tn;
        sum.fn_ += c.fn_;
    }
    sum
}

/// CorD of `c` in [0, 1] (0 when no cell is evaluated).
pub fn cord(c: &Counts) -> f64 {
    Objective::Cord.score(c).unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scores_follow_the_definitions() {
        let c = Counts { uncertain: 100, correct: 60, wrong: 20, tp: 10, fp: 5, tn: 50, fn_: 15 };
        assert_eq!(Objective::Acc.score(&c), Some(0.75));
        assert_eq!(Objective::Cord.score(&c), Some(0.6));
        assert_eq!(Objective::Net.score(&c), Some(0.4));
        assert_eq!(Objective::F1.score(&c), Some(20.0 / 40.0));
        assert_eq!(Objective::Balanced.score(&c), Some((10.0 / 25.0 + 50.0 / 55.0) / 2.0));
        assert_eq!(Objective::Acc.score(&Counts { uncertain: 5, ..Counts::default() }), None);
        // At a floor of 75 % a wrong cell costs three right ones: 60 − 3·20 = 0.
        assert_eq!(Objective::Precise.score_at(&c, 0.75), Some(0.0));
        assert_eq!(Objective::Precise.score(&c), Objective::Net.score(&c));
        let p = pooled([&c, &c]);
        assert_eq!((p.uncertain, p.correct, p.fn_), (200, 120, 30));
    }
}
