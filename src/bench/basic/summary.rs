//! Averaging the runs of Table 2 per (structure, level, method), then per level
//! and over all levels, each structure counting once.

use super::CaseResult;
use crate::bench::memory::MemoryUse;
use crate::bench::run::Run;
use crate::eval::Metrics;
use crate::map::Fractions;

/// One row of the summary table: a method on a (structure, level), averaged
/// over the repetitions.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Row {
    /// The structure's name; `all` in the rows of [`means`].
    pub structure: String,
    /// The requested uncertainty fraction (0.05 = 5 %); NaN in the all-levels rows of [`means`].
    pub level: f64,
    /// The method's table label (`BL`, `BK`).
    pub method: String,
    /// How many runs were averaged (summed over the rows [`means`] merges).
    pub repetitions: usize,
    /// Mean input fractions o, e, Θ, ∅.
    pub input: Fractions,
    /// Each criterion is the mean of the repetitions where it is defined;
    /// `None` when it is defined in none.
    pub metrics: Metrics,
    /// Mean wall-clock seconds of a run's `derive`.
    pub seconds: f64,
    /// Mean peak-RSS increase of a run, in bytes.
    pub peak_increase: Option<f64>,
    /// Mean peak RSS of the process during a run, in bytes.
    pub peak_rss: Option<f64>,
}

/// The mean of the values that are present.
fn mean_defined(values: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let (sum, n) = values.flatten().fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    mean_defined(values.map(Some)).unwrap_or(0.0)
}

/// Each criterion's mean over the metrics where it is defined; the mean
/// count of uncertain cells, rounded down.
fn mean_metrics(all: &[&Metrics]) -> Metrics {
    let criteria: Vec<[Option<f64>; 10]> = all.iter().map(|m| m.criteria()).collect();
    Metrics::from_criteria(
        std::array::from_fn(|i| mean_defined(criteria.iter().map(|c| c[i]))),
        all.iter().map(|m| m.uncertain).sum::<usize>() / all.len().max(1),
    )
}

/// Averages the results per (structure, level, method), in the order the
/// cases and methods were given.
pub fn summarise(results: &[CaseResult]) -> Vec<Row> {
    let mut groups: Vec<(&str, f64, Vec<&CaseResult>)> = Vec::new();
    for r in results {
        match groups.last_mut() {
            Some((s, l, g)) if *s == r.case.structure && *l == r.case.level => g.push(r),
            _ => groups.push((&r.case.structure, r.case.level, vec![r])),
        }
    }
    let mut rows = Vec::new();
    for (structure, level, group) in groups {
        let fr: Vec<Fractions> = group.iter().map(|r| r.case.input.fractions()).collect();
        let input = Fractions {
            empty: mean(fr.iter().map(|f| f.empty)),
            occupied: mean(fr.iter().map(|f| f.occupied)),
            unknown: mean(fr.iter().map(|f| f.unknown)),
            conflict: mean(fr.iter().map(|f| f.conflict)),
        };
        let method_count = group.first().map_or(0, |r| r.runs.len());
        for m in 0..method_count {
            let runs: Vec<&Run> = group.iter().filter_map(|r| r.runs.get(m)).collect();
            let metrics = mean_metrics(&runs.iter().map(|r| &r.metrics).collect::<Vec<_>>());
            let bytes =
                |f: fn(&MemoryUse) -> Option<u64>| mean_defined(runs.iter().map(|r| f(&r.memory).map(|b| b as f64)));
            rows.push(Row {
                structure: structure.to_owned(),
                level,
                method: runs.first().map_or_else(String::new, |r| r.method.clone()),
                repetitions: runs.len(),
                input,
                metrics,
                seconds: mean(runs.iter().map(|r| r.seconds)),
                peak_increase: bytes(|m| m.increase),
                peak_rss: bytes(|m| m.peak_rss),
            });
        }
    }
    rows
}

/// The rows' means per (level, method), then over all levels per method,
/// each structure counting once: the "on average" of the paper's Table 2.
/// `structure` is `all`; a level of `None` is the mean over every level.
pub fn means(rows: &[Row]) -> Vec<(Option<f64>, Row)> {
    let mut keys: Vec<(Option<f64>, &str)> = Vec::new();
    for r in rows {
        for key in [(Some(r.level), r.method.as_str()), (None, r.method.as_str())] {
            if !keys.contains(&key) {
                keys.push(key);
            }
        }
    }
    // Levels in order of first appearance, the all-levels rows last.
    keys.sort_by_key(|(level, _)| level.is_none());
    keys.into_iter()
        .map(|(level, method)| {
            let group: Vec<&Row> =
                rows.iter().filter(|r| r.method == method && level.is_none_or(|l| r.level == l)).collect();
            (level, mean_row(&group, level.unwrap_or(f64::NAN)))
        })
        .collect()
}

fn mean_row(group: &[&Row], level: f64) -> Row {
    let input = |f: fn(&Fractions) -> f64| mean(group.iter().map(|r| f(&r.input)));
    Row {
        structure: "all".to_owned(),
        level,
        method: group.first().map_or_else(String::new, |r| r.method.clone()),
        repetitions: group.iter().map(|r| r.repetitions).sum(),
        input: Fractions {
            empty: input(|f| f.empty),
            occupied: input(|f| f.occupied),
            unknown: input(|f| f.unknown),
            conflict: input(|f| f.conflict),
        },
        metrics: mean_metrics(&group.iter().map(|r| &r.metrics).collect::<Vec<_>>()),
        seconds: mean(group.iter().map(|r| r.seconds)),
        peak_increase: mean_defined(group.iter().map(|r| r.peak_increase)),
        peak_rss: mean_defined(group.iter().map(|r| r.peak_rss)),
    }
}
