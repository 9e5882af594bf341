//! The Markdown report of `bench reveal`: one summary table in the layout of
//! issue 41 (recall / precision per log and method), then one table per log
//! with every cell class.

use super::{LogCase, RevealRun};
use crate::bench::markdown::{percent, push_row};
use crate::eval::reveal::{CellClass, ClassCounts};
use crate::mapping::Thinning;

fn one(v: Option<f64>) -> String {
    v.map_or_else(|| "–".to_owned(), |v| format!("{:.1}", 100.0 * v))
}

/// "recall / precision" in percent with one decimal.
fn recall_precision(c: &ClassCounts) -> String {
    format!("{} / {}", one(c.recall()), one(c.precision()))
}

/// "decided / precision / recall" in percent with one decimal.
fn class_cell(c: &ClassCounts) -> String {
    format!("{} / {} / {}", one(c.decided_share()), one(c.precision()), one(c.recall()))
}

/// The whole report: summary, then each log's table with its notes.
pub fn markdown(thinning: &Thinning, cases: &[LogCase], runs: &[Vec<RevealRun>]) -> String {
    let mut s = String::new();
    s.push_str(&format!(
        "Thinned with `{}`; every cell of the revealed set: recall / precision (%).\n\n",
        thinning.label()
    ));
    let methods: Vec<&str> = runs.first().map(|r| r.iter().map(|r| r.method.as_str()).collect()).unwrap_or_default();
    push_row(
        &mut s,
        std::iter::once("log".to_owned()).chain(methods.iter().map(|m| format!("{m}: recall / precision"))),
    );
    push_row(&mut s, std::iter::repeat_n("---".to_owned(), methods.len() + 1));
    for (case, runs) in cases.iter().zip(runs) {
        push_row(
            &mut s,
            std::iter::once(case.name.clone()).chain(runs.iter().map(|r| recall_precision(&r.score.all()))),
        );
    }
    for (case, runs) in cases.iter().zip(runs) {
        s.push('\n');
        s.push_str(&log_table(thinning, case, runs));
    }
    s.push_str(
        "\nEach class cell: decided / precision / recall (%). revealed: uncertain in the thinned map, e or o in the full \
         one; lean: Θ with mass on e or o; vacuous: m(Θ) = 1; conflict: ∅. seen changed: cells e or o in the thinned map \
         that the method changed (revise), and how many of them the full map confirms.\n",
    );
    s
}

fn log_table(thinning: &Thinning, case: &LogCase, runs: &[RevealRun]) -> String {
    let mut s = format!(
        "### {} ({} × {} cells; {} of {} scans, {})\n\n",
        case.name,
        case.frame.width,
        case.frame.height,
        case.kept,
        case.scans,
        thinning.label()
    );
    push_row(
        &mut s,
        ["method", "recall", "precision", "decided", "lean", "vacuous", "conflict", "seen changed (confirmed)"]
            .map(String::from),
    );
    push_row(&mut s, std::iter::repeat_n("---".to_owned(), 8));
    for r in runs {
        let all = r.score.all();
        let mut cells = vec![
            r.method.clone(),
            percent(all.recall(), 1),
            percent(all.precision(), 1),
            percent(all.decided_share(), 1),
        ];
        cells.extend(CellClass::ALL.iter().map(|&c| class_cell(r.score.class(c))));
        cells.push(format!("{} ({})", r.score.seen_changed, r.score.seen_confirmed));
        push_row(&mut s, cells);
    }
    if let Some(first) = runs.first() {
        let sc = &first.score;
        let all = sc.all().revealed;
        let share = |n: usize| percent((all > 0).then(|| n as f64 / all as f64), 1);
        s.push_str(&format!(
            "\nrevealed: {all} cells (lean {} = {}, vacuous {} = {}, conflict {} = {}); {} more cells uncertain in the thinned map stay uncertain in the full map (not scored).\n",
            sc.lean.revealed,
            share(sc.lean.revealed),
            sc.vacuous.revealed,
            share(sc.vacuous.revealed),
            sc.conflict.revealed,
            share(sc.conflict.revealed),
            sc.unrevealed,
        ));
    }
    s
}
