//! `gridlore bench fit`: does fitting pay on maps it never saw? Leave one map
//! out, fit on the others, and score the left-out map with the hand-set
//! defaults, the fitted values and the baseline filter.

use crate::check::Root;
use crate::eval::baseline::baseline;
use crate::eval::metrics::{self, Counts};
use crate::fit::{self, Example, Fit, FitError, FitOptions, Progress};

/// One left-out map.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Fold {
    /// The map left out and scored.
    pub held_out: String,
    /// The maps the fit learnt from.
    pub trained_on: Vec<String>,
    /// The held-out map derived with the starting (hand-set) values.
    pub defaults: Counts,
    /// The held-out map derived with the fitted values.
    pub fitted: Counts,
    /// The held-out map after the paper's baseline filter.
    pub baseline: Counts,
    /// The fit itself: values, training scores, rounds, seconds.
    pub fit: Fit,
}

/// Fits on `train` and scores `held_out`; `progress` as for [`fit::fit`].
///
/// # Errors
/// Those of [`fit::fit`].
pub fn fold(
    roots: &[Root],
    overrides: &[(String, String)],
    train: &[Example],
    held_out: &Example,
    options: &FitOptions,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Fold, FitError> {
    let result = fit::fit(roots, overrides, train, std::slice::from_ref(held_out), options, progress)?;
    let scored = result.validate.first().map(|m| (m.before, m.after)).unwrap_or_default();
    let filtered = baseline(&held_out.input);
    let baseline = metrics::count(&held_out.input, &filtered, &held_out.truth)
        .map_err(|source| FitError::Shape { name: held_out.name.clone(), source })?;
    Ok(Fold {
        held_out: held_out.name.clone(),
        trained_on: train.iter().map(|e| e.name.clone()).collect(),
        defaults: scored.0,
        fitted: scored.1,
        baseline,
        fit: result,
    })
}

/// The folds as Markdown: the criteria of every left-out map, the fitted
/// values of every fold, and how often the fit helped.
pub fn report(folds: &[Fold]) -> String {
    let mut t = String::new();
    t.push_str("| Left out | Method | CorD | WroD | NotD | ACC | TPR | TNR |\n|---|---|--:|--:|--:|--:|--:|--:|\n");
    for f in folds {
        let trained = format!("fitted on the other {}", f.trained_on.len());
        for (method, c) in
            [("baseline filter", &f.baseline), ("hand-set defaults", &f.defaults), (trained.as_str(), &f.fitted)]
        {
            let m = c.metrics();
            let cells: Vec<String> =
                [m.cor_d, m.wro_d, m.not_d, m.acc, m.tpr, m.tnr].iter().map(|v| percent(*v)).collect();
            t.push_str(&format!("| {} | {method} | {} |\n", f.held_out, cells.join(" | ")));
        }
    }
    if let Some(first) = folds.first() {
        let names: Vec<&str> = first.fit.knobs.iter().map(|k| k.name.as_str()).collect();
        t.push_str(&format!(
            "\nFitted values (defaults: {}):\n\n| Left out | {} | rounds | settings | stop | seconds |\n|---|{}--:|--:|---|--:|\n",
            first.fit.knobs.iter().map(|k| format!("{} {}", k.name, k.start)).collect::<Vec<_>>().join(", "),
            names.join(" | "),
            "--:|".repeat(names.len())
        ));
        for f in folds {
            let values: Vec<String> = f.fit.knobs.iter().map(|k| k.fitted.to_string()).collect();
            t.push_str(&format!(
                "| {} | {} | {} | {} | {} | {:.0} |\n",
                f.held_out,
                values.join(" | "),
                f.fit.rounds,
                f.fit.candidates,
                f.fit.stop.name(),
                f.fit.seconds
            ));
        }
    }
    let acc = |c: &Counts| c.metrics().acc.unwrap_or(0.0);
    let cord = |c: &Counts| c.metrics().cor_d.unwrap_or(0.0);
    let better = folds.iter().filter(|f| acc(&f.fitted) > acc(&f.defaults)).count();
    let worst_cord = folds.iter().map(|f| 100.0 * (cord(&f.fitted) - cord(&f.defaults))).fold(f64::INFINITY, f64::min);
    let beats_baseline = folds.iter().filter(|f| acc(&f.fitted) > acc(&f.baseline)).count();
    if !folds.is_empty() {
        t.push_str(&format!(
            "\nFitted ACC above the defaults' on {better} of {} left-out maps; the largest CorD loss against the defaults \
             is {:.1} points (negative: a gain everywhere); fitted ACC above the baseline filter's on {beats_baseline} of {}.\n",
            folds.len(),
            -worst_cord,
            folds.len()
        ));
    }
    t
}

/// A criterion in percent with one decimal, `–` where undefined.
pub fn percent(v: Option<f64>) -> String {
    v.map_or_else(|| "–".into(), |v| format!("{:.1} %", 100.0 * v))
}
