//! The Markdown table in the layout of the paper's Table 2.

#[cfg(doc)]
use super::summary::summarise;
use super::summary::{means, Row};
use super::CaseResult;
use crate::bench::markdown::{percent, push_row};

fn pct(v: Option<f64>) -> String {
    percent(v, 0)
}

/// Seconds as the paper prints them (three decimals), `<0.001` below that.
fn seconds(s: f64) -> String {
    if s < 0.0005 {
        "<0.001".to_owned()
    } else {
        format!("{s:.3}")
    }
}

fn megabytes(bytes: Option<f64>) -> String {
    bytes.map_or_else(|| "–".to_owned(), |b| format!("{:.1}", b / 1e6))
}

/// The table: one row per method and (structure, level); the benchmark name
/// and input fractions are written on the first row of each group only.
pub fn markdown(rows: &[Row]) -> String {
    let mut s = String::new();
    s.push_str("| Benchmark | o | e | Θ | ∅ | Meth. | CorD | WroD | NotD | ACC | TP | FP | TN | FN | TPR | TNR | sec | peak MB |\n");
    s.push_str("|---|--:|--:|--:|--:|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
    let mut previous: Option<(&str, f64)> = None;
    for r in rows {
        let first = previous != Some((r.structure.as_str(), r.level));
        previous = Some((r.structure.as_str(), r.level));
        let (bench, o, e, t, c) = if first {
            (
                format!("{} {:.0}%", r.structure, r.level * 100.0),
                pct(Some(r.input.occupied)),
                pct(Some(r.input.empty)),
                pct(Some(r.input.unknown)),
                pct(Some(r.input.conflict)),
            )
        } else {
            Default::default()
        };
        let mut cells = vec![bench, o, e, t, c, r.method.clone()];
        cells.extend(r.metrics.criteria().map(pct));
        cells.extend([seconds(r.seconds), megabytes(r.peak_increase)]);
        push_row(&mut s, cells);
    }
    s
}

/// What the columns mean, printed under the table.
pub fn legend(repetitions: u32, memory_reset: bool, process_peak: Option<f64>) -> String {
    let peak = if memory_reset {
        "peak MB: how far one run raised the process's peak resident set size (VmHWM, reset before each run) above its size at the start of the run"
    } else {
        "peak MB: how far one run raised the process's lifetime peak resident set size (VmHWM could not be reset, so runs after a larger one show 0)"
    };
    let process = process_peak.map_or_else(String::new, |b| {
        format!(
            " For comparison with the paper's whole-process figures: the process's own peak RSS during a run was {:.1} MB on average.",
            b / 1e6
        )
    });
    format!(
        "Means over {repetitions} seeded repetitions. o e Θ ∅: input fractions of all cells. \
         Criteria over cells with input Θ/∅ and ground truth e/o (SEMANTICS §5); \
         a ratio undefined in every repetition is –. sec: wall-clock seconds of one run. {peak}.{process}\n"
    )
}

/// The means per level and over all levels ([`super::summary::means`]), one
/// decimal so that close methods can be told apart.
pub fn means_markdown(means: &[(Option<f64>, Row)]) -> String {
    let pct1 = |v: Option<f64>| percent(v, 1);
    let mut s = String::new();
    s.push_str("| Level | o | e | Θ | ∅ | Meth. | CorD | WroD | NotD | ACC | TP | FP | TN | FN | TPR | TNR |\n");
    s.push_str("|---|--:|--:|--:|--:|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
    for (level, r) in means {
        let f = &r.input;
        let mut cells = vec![level.map_or_else(|| "all".to_owned(), |l| format!("{:.0}%", l * 100.0))];
        cells.extend([f.occupied, f.empty, f.unknown, f.conflict].map(|x| pct1(Some(x))));
        cells.push(r.method.clone());
        cells.extend(r.metrics.criteria().map(pct1));
        push_row(&mut s, cells);
    }
    s
}

/// The line under the table that says how BK was configured.
pub fn configuration(wall_len: u32, overrides: &[(String, String)]) -> String {
    // The effective values: a later override of a name replaces the earlier one.
    let mut effective: Vec<(&str, &str)> = Vec::new();
    for (k, v) in overrides {
        match effective.iter_mut().find(|(name, _)| name == k) {
            Some(slot) => slot.1 = v,
            None => effective.push((k, v)),
        }
    }
    let set: Vec<String> = effective.iter().map(|(k, v)| format!("{k}={v}")).collect();
    format!(
        "BK: the built-in office rules with {} (default wall_len {wall_len}: half the grid width, rounded up).\n",
        set.join(", ")
    )
}

/// Mean over the table rows of the process's peak RSS during a run.
fn process_peak(rows: &[Row]) -> Option<f64> {
    let peaks: Vec<f64> = rows.iter().filter_map(|r| r.peak_rss).collect();
    (!peaks.is_empty()).then(|| peaks.iter().sum::<f64>() / peaks.len() as f64)
}

/// The whole report: the table, the means over the structures, the legend and
/// BK's configuration.
/// `rows` are [`summarise`]`(results)`.
pub fn report(
    results: &[CaseResult],
    rows: &[Row],
    seeds: u32,
    wall_len: u32,
    overrides: &[(String, String)],
) -> String {
    let reset = results.iter().flat_map(|r| &r.runs).all(|r| r.memory.reset);
    format!(
        "{}\nMeans over the structures, each counting once:\n\n{}\n{}{}",
        markdown(rows),
        means_markdown(&means(rows)),
        legend(seeds, reset, process_peak(rows)),
        configuration(wall_len, overrides)
    )
}
