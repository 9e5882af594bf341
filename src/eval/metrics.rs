//! The quality criteria of the paper's Section 6.1 (SEMANTICS §5).
//!
//! Only *evaluated* cells count: the fused input Y is uncertain there
//! (Θ or ∅) and the ground truth GT is known (e or o), Eq. 18. Every figure
//! is a fraction of those cells; a ratio whose denominator is zero is `None`.

use crate::map::{CategoricalMap, State};
use serde::Serialize;

/// The maps given to [`evaluate`] do not all have the same shape.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error, miette::Diagnostic)]
#[error("map shapes differ: input is {input_w}×{input_h}, derived is {derived_w}×{derived_h}, ground truth is {truth_w}×{truth_h}")]
#[diagnostic(code(gridlore::eval::shape), help("the input, derived and ground-truth maps must cover the same cells"))]
pub struct ShapeMismatch {
    /// Width of the fused input map, in cells.
    pub input_w: u32,
    /// Height of the fused input map, in cells.
    pub input_h: u32,
    /// Width of the derived map, in cells.
    pub derived_w: u32,
    /// Height of the derived map, in cells.
    pub derived_h: u32,
    /// Width of the ground-truth map, in cells.
    pub truth_w: u32,
    /// Height of the ground-truth map, in cells.
    pub truth_h: u32,
}

/// Cell counts over the evaluated cells (Eq. 18–20 and Table 1 of the paper).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// Evaluated cells: Y ∈ {Θ, ∅} and GT ∈ {e, o}.
    pub uncertain: usize,
    /// D = GT.
    pub correct: usize,
    /// D ∈ {e, o} and D ≠ GT.
    pub wrong: usize,
    /// D = o, GT = o.
    pub tp: usize,
    /// D = o, GT = e.
    pub fp: usize,
    /// D = e, GT = e.
    pub tn: usize,
    /// D = e, GT = o.
    pub fn_: usize,
}

/// The paper's criteria as fractions in [0, 1]; `None` where undefined.
///
/// Serialises with the paper's names in snake case (`cord`, `wrod`, `notd`, `acc`, `tp`, `fp`, `tn`,
/// `fn`, `tpr`, `tnr`) plus `uncertain`, as every JSON of gridlore names its keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// CorD: share of the evaluated cells with D = GT.
    #[serde(rename = "cord")]
    pub cor_d: Option<f64>,
    /// WroD: share of the evaluated cells with D ∈ {e, o} and D ≠ GT.
    #[serde(rename = "wrod")]
    pub wro_d: Option<f64>,
    /// NotD: share of the evaluated cells with D ∈ {Θ, ∅}, i.e. 1 − CorD − WroD from the counts.
    #[serde(rename = "notd")]
    pub not_d: Option<f64>,
    /// ACC = CorD / (CorD + WroD): accuracy over the cells that were decided.
    #[serde(rename = "acc")]
    pub acc: Option<f64>,
    /// TP: share of the evaluated cells with D = o and GT = o.
    #[serde(rename = "tp")]
    pub tp: Option<f64>,
    /// FP: share of the evaluated cells with D = o and GT = e.
    #[serde(rename = "fp")]
    pub fp: Option<f64>,
    /// TN: share of the evaluated cells with D = e and GT = e.
    #[serde(rename = "tn")]
    pub tn: Option<f64>,
    /// FN: share of the evaluated cells with D = e and GT = o.
    #[serde(rename = "fn")]
    pub fn_: Option<f64>,
    /// TPR = TP / (TP + FN): of the decided evaluated cells with GT = o, the share with D = o.
    #[serde(rename = "tpr")]
    pub tpr: Option<f64>,
    /// TNR = TN / (TN + FP): of the decided evaluated cells with GT = e, the share with D = e.
    #[serde(rename = "tnr")]
    pub tnr: Option<f64>,
    /// The number of evaluated cells (the denominator of the fractions).
    pub uncertain: usize,
}

impl Metrics {
    /// The ten criteria in the column order of the paper's tables:
    /// CorD, WroD, NotD, ACC, TP, FP, TN, FN, TPR, TNR.
    pub fn criteria(&self) -> [Option<f64>; 10] {
        [self.cor_d, self.wro_d, self.not_d, self.acc, self.tp, self.fp, self.tn, self.fn_, self.tpr, self.tnr]
    }

    /// The inverse of [`Metrics::criteria`].
    pub fn from_criteria(c: [Option<f64>; 10], uncertain: usize) -> Metrics {
        let [cor_d, wro_d, not_d, acc, tp, fp, tn, fn_, tpr, tnr] = c;
        Metrics { cor_d, wro_d, not_d, acc, tp, fp, tn, fn_, tpr, tnr, uncertain }
    }
}

/// Counts the evaluated cells of `input` (Y), `derived` (D) and `truth` (GT).
///
/// # Errors
/// [`ShapeMismatch`] when `derived` or `truth` has another width or height than `input`.
pub fn count(
    input: &CategoricalMap,
    derived: &CategoricalMap,
    truth: &CategoricalMap,
) -> Result<Counts, ShapeMismatch> {
    let same = |m: &CategoricalMap| m.width() == input.width() && m.height() == input.height();
    if !same(derived) || !same(truth) {
        return Err(ShapeMismatch {
            input_w: input.width(),
            input_h: input.height(),
            derived_w: derived.width(),
            derived_h: derived.height(),
            truth_w: truth.width(),
            truth_h: truth.height(),
        });
    }
    let mut c = Counts::default();
    let cells = input.cells().iter().zip(derived.cells()).zip(truth.cells());
    for ((&y, &d), &gt) in cells {
        if !(y.is_uncertain() && gt.is_fixed()) {
            continue;
        }
        c.uncertain += 1;
        if d == gt {
            c.correct += 1;
        } else if d.is_fixed() {
            c.wrong += 1;
        }
        match (d, gt) {
            (State::Occupied, State::Occupied) => c.tp += 1,
            (State::Occupied, State::Empty) => c.fp += 1,
            (State::Empty, State::Empty) => c.tn += 1,
            (State::Empty, State::Occupied) => c.fn_ += 1,
            _ => {}
        }
    }
    Ok(c)
}

/// `num / den`, or `None` when `den` is zero.
fn ratio(num: usize, den: usize) -> Option<f64> {
    (den > 0).then(|| num as f64 / den as f64)
}

impl Counts {
    /// The fractions and rates of SEMANTICS §5.
    pub fn metrics(&self) -> Metrics {
        let n = self.uncertain;
        Metrics {
            cor_d: ratio(self.correct, n),
            wro_d: ratio(self.wrong, n),
            // 1 − CorD − WroD, computed from counts so that it is exact.
            not_d: ratio(n - self.correct - self.wrong, n),
            acc: ratio(self.correct, self.correct + self.wrong),
            tp: ratio(self.tp, n),
            fp: ratio(self.fp, n),
            tn: ratio(self.tn, n),
            fn_: ratio(self.fn_, n),
            tpr: ratio(self.tp, self.tp + self.fn_),
            tnr: ratio(self.tn, self.tn + self.fp),
            uncertain: n,
        }
    }
}

/// Counts and turns the counts into the paper's criteria.
///
/// # Errors
/// [`ShapeMismatch`] when the three maps do not all have the same width and height, as for [`count`].
pub fn evaluate(
    input: &CategoricalMap,
    derived: &CategoricalMap,
    truth: &CategoricalMap,
) -> Result<Metrics, ShapeMismatch> {
    count(input, derived, truth).map(|c| c.metrics())
}

impl Metrics {
    /// The criteria in the paper's column order, with their names.
    pub fn named(&self) -> [(&'static str, Option<f64>); 10] {
        [
            ("CorD", self.cor_d),
            ("WroD", self.wro_d),
            ("NotD", self.not_d),
            ("ACC", self.acc),
            ("TP", self.tp),
            ("FP", self.fp),
            ("TN", self.tn),
            ("FN", self.fn_),
            ("TPR", self.tpr),
            ("TNR", self.tnr),
        ]
    }
}
