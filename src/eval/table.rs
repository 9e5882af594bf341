//! The Markdown table in the layout of the paper's Table 2.

use super::bench::Row;

/// Formats a fraction as a whole percentage, `–` when undefined.
fn pct(v: Option<f64>) -> String {
    v.map_or_else(|| "–".to_owned(), |v| format!("{:.0}%", v * 100.0))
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
        let m = &r.metrics;
        let cells = [
            bench,
            o,
            e,
            t,
            c,
            r.method.clone(),
            pct(m.cor_d),
            pct(m.wro_d),
            pct(m.not_d),
            pct(m.acc),
            pct(m.tp),
            pct(m.fp),
            pct(m.tn),
            pct(m.fn_),
            pct(m.tpr),
            pct(m.tnr),
            seconds(r.seconds),
            megabytes(r.peak_increase),
        ];
        s.push_str("| ");
        s.push_str(&cells.join(" | "));
        s.push_str(" |\n");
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

/// A percentage with one decimal, `–` when undefined.
fn pct1(v: Option<f64>) -> String {
    v.map_or_else(|| "–".to_owned(), |v| format!("{:.1}%", v * 100.0))
}

/// The means per level and over all levels ([`super::bench::means`]), one
/// decimal so that close methods can be told apart.
pub fn means_markdown(means: &[(Option<f64>, Row)]) -> String {
    let mut s = String::new();
    s.push_str("| Level | o | e | Θ | ∅ | Meth. | CorD | WroD | NotD | ACC | TP | FP | TN | FN | TPR | TNR |\n");
    s.push_str("|---|--:|--:|--:|--:|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
    for (level, r) in means {
        let m = &r.metrics;
        let cells = [
            level.map_or_else(|| "all".to_owned(), |l| format!("{:.0}%", l * 100.0)),
            pct1(Some(r.input.occupied)),
            pct1(Some(r.input.empty)),
            pct1(Some(r.input.unknown)),
            pct1(Some(r.input.conflict)),
            r.method.clone(),
            pct1(m.cor_d),
            pct1(m.wro_d),
            pct1(m.not_d),
            pct1(m.acc),
            pct1(m.tp),
            pct1(m.fp),
            pct1(m.tn),
            pct1(m.fn_),
            pct1(m.tpr),
            pct1(m.tnr),
        ];
        s.push_str("| ");
        s.push_str(&cells.join(" | "));
        s.push_str(" |\n");
    }
    s
}
