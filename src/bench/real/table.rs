//! The Markdown table in the layout of the paper's Tables 3 and 4, with the
//! input fractions and the configurations under it.

use super::configs::Config;
use crate::bench::markdown::{percent, push_row};
use crate::bench::run::Run;
use crate::map::Fractions;

fn pct(v: Option<f64>) -> String {
    percent(v, 0)
}

/// Seconds with two significant decimals below 10 s, whole seconds above.
fn seconds(s: f64) -> String {
    match s {
        s if s < 0.005 => "<0.01".to_owned(),
        s if s < 10.0 => format!("{s:.2}"),
        s => format!("{s:.0}"),
    }
}

fn megabytes(bytes: Option<u64>) -> String {
    bytes.map_or_else(|| "–".to_owned(), |b| format!("{:.0}", b as f64 / 1e6))
}

/// The label of a run in the table: `BL` is the paper's "Baseline".
pub fn label(method: &str) -> &str {
    if method == "BL" {
        "Baseline"
    } else {
        method
    }
}

/// Benchmark | CorD WroD NotD ACC | TP FP TN FN TPR TNR | sec | MB, one row per run.
pub fn markdown(runs: &[Run]) -> String {
    let mut s = String::new();
    s.push_str("| Benchmark | CorD | WroD | NotD | ACC | TP | FP | TN | FN | TPR | TNR | sec | MB |\n");
    s.push_str("|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
    for r in runs {
        let mut cells = vec![label(&r.method).to_owned()];
        cells.extend(r.metrics.criteria().map(pct));
        cells.extend([seconds(r.seconds), megabytes(r.memory.peak_rss)]);
        push_row(&mut s, cells);
    }
    s
}

/// "5% occupied cells, 90% empty cells, 1% unknown cells, and 4% conflicting cells".
pub fn fractions_sentence(f: &Fractions) -> String {
    format!(
        "{:.0}% occupied cells, {:.0}% empty cells, {:.0}% unknown cells, and {:.0}% conflicting cells",
        100.0 * f.occupied,
        100.0 * f.empty,
        100.0 * f.unknown,
        100.0 * f.conflict
    )
}

/// What the rows and columns are, printed under the table.
pub fn legend(configs: &[Config], width: u32, runs: &[Run]) -> String {
    let mut s = String::new();
    let evaluated = runs.first().map_or(0, |r| r.metrics.uncertain);
    s.push_str(&format!(
        "Criteria over the {evaluated} cells with input Θ/∅ and ground truth e/o (SEMANTICS §5). \
         sec: wall-clock seconds of one derivation (ground, lower, solve). MB: peak resident set size of \
         the child process that ran the derivation alone, {}, comparable with the paper's whole-process figures; it \
         includes that process's copy of the input map. summary.json also has each run's growth of the \
         peak above its size at the start of the derivation.\n",
        if runs.iter().all(|r| r.memory.reset) {
            "during the derivation"
        } else {
            "over the whole process, reading the map included (the peak could not be reset)"
        }
    ));
    s.push_str("Baseline: the paper's neighbourhood-majority filter. Configurations (built-in office rules):\n");
    for c in configs {
        s.push_str(&format!("- {}: {}\n", c.name, c.describe(width)));
    }
    s
}
