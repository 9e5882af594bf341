//! A thinned log: fewer scans or fewer beams of the same log, for judging what
//! the rules derive against what the omitted scans reveal (`gridlore bench reveal`,
//! SEMANTICS §9). The grid stays the whole log's, so thinned and full maps share
//! their cells one for one.

use super::carmen::Scan;

/// Which part of a log is kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Thinning {
    /// Every k-th scan, the first included (`--keep 1/k`).
    Keep(usize),
    /// The first fraction of the scans, at least one (`--first 0.5`): space never seen stays unseen.
    First(f64),
    /// Every k-th beam of every scan, the first included (`--beams 1/k`).
    Beams(usize),
}

impl Thinning {
    /// The kept scans, in log order.
    pub fn apply(&self, scans: &[Scan]) -> Vec<Scan> {
        match *self {
            Thinning::Keep(k) => scans.iter().step_by(k.max(1)).cloned().collect(),
            Thinning::First(f) => scans[..first_count(scans.len(), f)].to_vec(),
            Thinning::Beams(k) => scans.iter().map(|s| every_kth_beam(s, k.max(1))).collect(),
        }
    }

    /// How it is written on the command line: `--keep 1/4`, `--first 0.5`, `--beams 1/4`.
    pub fn label(&self) -> String {
        match *self {
            Thinning::Keep(k) => format!("--keep 1/{k}"),
            Thinning::First(f) => format!("--first {f}"),
            Thinning::Beams(k) => format!("--beams 1/{k}"),
        }
    }
}

/// The number of scans in the first fraction `f` of `n`: ⌊f·n⌋, at least one of a non-empty log.
pub fn first_count(n: usize, f: f64) -> usize {
    ((f.clamp(0.0, 1.0) * n as f64).floor() as usize).clamp(n.min(1), n)
}

/// The scan with beams 0, k, 2k, … only; their directions are unchanged.
fn every_kth_beam(scan: &Scan, k: usize) -> Scan {
    Scan {
        ranges: scan.ranges.iter().step_by(k).copied().collect(),
        angle_step: scan.angle_step * k as f64,
        ..scan.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::Pose;

    fn scan(i: usize) -> Scan {
        Scan {
            pose: Pose { x: i as f64, y: 0.0, theta: 0.0 },
            start_angle: -1.0,
            angle_step: 0.1,
            ranges: (0..9).map(|b| b as f64).collect(),
            timestamp: f64::NAN,
            line: i + 1,
        }
    }

    #[test]
    fn keep_first_and_beams_choose_the_documented_parts() {
        let scans: Vec<Scan> = (0..10).map(scan).collect();
        let kept: Vec<usize> = Thinning::Keep(4).apply(&scans).iter().map(|s| s.line).collect();
        assert_eq!(kept, [1, 5, 9]);
        assert_eq!(Thinning::First(0.5).apply(&scans).len(), 5);
        assert_eq!(Thinning::First(0.0).apply(&scans).len(), 1);
        let thin = &Thinning::Beams(4).apply(&scans)[3];
        assert_eq!(thin.ranges, [0.0, 4.0, 8.0]);
        // Beam 2 of the thinned scan points where beam 8 of the original did.
        assert!((thin.beam_angle(2) - scans[3].beam_angle(8)).abs() < 1e-12);
    }
}
