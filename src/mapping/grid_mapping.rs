//! Evidential occupancy grid mapping with known poses.
//!
//! Each scan is first reduced to one piece of evidence per cell (a hit anywhere in the
//! cell wins over passes of other beams of the same scan), so a scan contributes bounded
//! evidence however many of its beams cross a cell. The scan's masses are discounted
//! (Shafer's α-discounting, Shafer 1976 / Smets 1993), because consecutive scans from
//! nearly the same pose are far from the independent sources the conjunctive rule
//! assumes. The scans are then fused into the map with the conjunctive rule
//! (`Mass::combine`) in scan order, so scans that disagree leave mass on ∅.
//!
//! Without forgetting, the fused mass of a cell depends only on how many scans hit it
//! (n_o) and how many passed it (n_e): with per-scan masses o' and e',
//! m(∅) = P_o·P_e, m(o) = P_o·(1−P_e), m(e) = (1−P_o)·P_e, m(Θ) = (1−P_o)·(1−P_e) where
//! P_o = 1 − (1−o')^n_o and P_e = 1 − (1−e')^n_e. A cell therefore categorises as ∅ when
//! both kinds of evidence are established (P ≥ ½), so conflict marks genuine
//! disagreement between scans (moving people, doors, pose error at wall edges) rather
//! than mere length of the log. Optional forgetting (`FusionOptions::forgetting`, the
//! temporal discounting of the accumulated map of Moras et al., 2011) lets recent scans
//! outweigh old ones.

use super::carmen::Scan;
use super::frame::GridFrame;
use super::sensor::{Evidence, SensorModel};
use crate::map::{Grid, Mass, MassMap};
use rayon::prelude::*;

/// How scans are combined into the map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FusionOptions {
    /// α of the discounting of every scan's masses (0 = trust each scan fully).
    pub scan_discount: f64,
    /// Discount applied to a cell's accumulated mass before each scan that observes it
    /// (0 = no forgetting; the map then is independent of the scan order).
    pub forgetting: f64,
}

impl Default for FusionOptions {
    /// α = 0.1 (a scan's evidence is worth 90 % of the beam model's): together with the
    /// sensor defaults a hit gives m(o) = 0.54, a pass m(e) = 0.27, so one hit or three
    /// passes establish a state. No forgetting: a static building, and
    /// order-independence makes the map reproducible.
    fn default() -> FusionOptions {
        FusionOptions { scan_discount: 0.1, forgetting: 0.0 }
    }
}

/// The cells one scan says something about, as sorted keys `index·2 + (1 if free)`,
/// with a hit winning over a pass in the same cell.
pub fn scan_evidence(scan: &Scan, frame: &GridFrame, model: &SensorModel) -> Vec<u64> {
    let mut keys = Vec::with_capacity((scan.ranges.len() * 32).min(COMPACT_AT));
    let mut compact_at = COMPACT_AT;
    let origin = [scan.pose.x, scan.pose.y];
    let width = frame.width as u64;
    for (i, &range) in scan.ranges.iter().enumerate() {
        model.beam(frame, origin, scan.beam_angle(i), range, |x, y, e| {
            let index = y as u64 * width + x as u64;
            keys.push(index * 2 + u64::from(e == Evidence::Free));
        });
        // A scan of 200,000 long beams crosses its cells thousands of times: deduplicated as it goes, its keys
        // stay within twice its distinct cells (the result is the same as deduplicating once at the end).
        if keys.len() >= compact_at {
            compact(&mut keys);
            compact_at = compact_at.max(2 * keys.len());
        }
    }
    compact(&mut keys);
    keys
}

/// Keys past which a scan's evidence is deduplicated before more are added (8 MB).
const COMPACT_AT: usize = 1 << 20;

fn compact(keys: &mut Vec<u64>) {
    keys.sort_unstable();
    // After sorting, the hit key (even) of a cell precedes its free key (odd).
    keys.dedup_by_key(|k| *k / 2);
}

/// Memory per cell of a mapping job: the mass map's four f64 (32 bytes), the
/// categorical map written from it (1), and room for the per-scan evidence.
pub const BYTES_PER_CELL: u64 = 40;

/// How many scans are rasterised in parallel before they are fused in order, at most.
const BATCH: usize = 64;
/// How many beams a batch holds at most (64 scans of 1,024 beams): a log of huge scans is rasterised a few at a
/// time, so the batch's evidence stays bounded.
const BATCH_BEAMS: usize = 64 << 10;

/// `scans` in the batches they are rasterised in: consecutive, at most 64 scans and about 65,536
/// beams each (one scan at least).
pub fn batches(scans: &[Scan]) -> impl Iterator<Item = &[Scan]> {
    let mut rest = scans;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        let mut beams = 0;
        let mut n = 0;
        while n < rest.len().min(BATCH) && (n == 0 || beams + rest[n].ranges.len() <= BATCH_BEAMS) {
            beams += rest[n].ranges.len();
            n += 1;
        }
        let (batch, after) = rest.split_at(n);
        rest = after;
        Some(batch)
    })
}

/// Builds the evidential map of `scans` in `frame`. `progress` is called with the
/// number of scans fused so far.
pub fn build_mass_map(
    scans: &[Scan],
    frame: &GridFrame,
    model: &SensorModel,
    fusion: &FusionOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> MassMap {
    let mut fuser = Fuser::new(frame, model, fusion);
    let mut done = 0;
    for batch in batches(scans) {
        for keys in &rasterise(batch, frame, model) {
            fuser.fuse(keys, |_| {});
        }
        done += batch.len();
        progress(done);
    }
    fuser.map
}

/// The evidence of some scans ([`scan_evidence`]), rasterised in parallel, in scan order.
pub fn rasterise(scans: &[Scan], frame: &GridFrame, model: &SensorModel) -> Vec<Vec<u64>> {
    scans.par_iter().map(|scan| scan_evidence(scan, frame, model)).collect()
}

/// Scans fused into a map one at a time, in order (what [`build_mass_map`] does):
/// the map after the first n scans is the map of those n scans in the same grid.
pub struct Fuser {
    /// The map fused so far.
    pub map: MassMap,
    hit: Mass,
    free: Mass,
    forgetting: f64,
}

impl Fuser {
    /// A vacuous map of the frame's size.
    pub fn new(frame: &GridFrame, model: &SensorModel, fusion: &FusionOptions) -> Fuser {
        Fuser {
            map: Grid::filled(frame.width, frame.height, Mass::VACUOUS),
            hit: model.mass(Evidence::Hit, fusion.scan_discount),
            free: model.mass(Evidence::Free, fusion.scan_discount),
            forgetting: fusion.forgetting,
        }
    }

    /// Fuses one scan's evidence ([`scan_evidence`]); `touched` is told the linear index of every cell it observes.
    pub fn fuse(&mut self, keys: &[u64], mut touched: impl FnMut(usize)) {
        let cells = self.map.cells_mut();
        for &key in keys {
            let index = (key / 2) as usize;
            let cell = &mut cells[index];
            let observed = if key % 2 == 0 { &self.hit } else { &self.free };
            *cell = discount(cell, self.forgetting).combine(observed);
            touched(index);
        }
    }
}

/// Shafer's discounting: a fraction `alpha` of every focal mass moves to Θ.
pub fn discount(m: &Mass, alpha: f64) -> Mass {
    if alpha == 0.0 {
        return *m;
    }
    let keep = 1.0 - alpha;
    let [c, e, o, _] = m.0;
    let (c, e, o) = (c * keep, e * keep, o * keep);
    Mass::new(c, e, o, 1.0 - c - e - o)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mapping::carmen::Pose;

    fn scan(beams: usize, range: f64) -> Scan {
        Scan {
            pose: Pose { x: 10.0, y: 10.0, theta: 0.3 },
            start_angle: -std::f64::consts::PI,
            angle_step: 2.0 * std::f64::consts::PI / beams as f64,
            ranges: (0..beams).map(|i| range * (0.5 + 0.5 * ((i * 7919) % 101) as f64 / 100.0)).collect(),
            timestamp: f64::NAN,
            line: 0,
        }
    }

    #[test]
    fn evidence_deduplicated_as_it_goes_is_that_of_one_dedup_at_the_end() {
        let frame = GridFrame { origin: [0.0, 0.0], resolution: 0.05, width: 400, height: 400 };
        let model = SensorModel::default();
        // 20,000 beams of up to 9 m cross far more than COMPACT_AT cells, so the keys are compacted on the way.
        let s = scan(20_000, 9.0);
        let mut all = Vec::new();
        let width = u64::from(frame.width);
        for (i, &range) in s.ranges.iter().enumerate() {
            model.beam(&frame, [s.pose.x, s.pose.y], s.beam_angle(i), range, |x, y, e| {
                all.push((y as u64 * width + x as u64) * 2 + u64::from(e == Evidence::Free));
            });
        }
        assert!(all.len() > 2 * COMPACT_AT, "{} keys: the test must compact", all.len());
        compact(&mut all);
        assert_eq!(scan_evidence(&s, &frame, &model), all);
    }

    #[test]
    fn batches_bound_beams_and_keep_the_order() {
        let scans: Vec<Scan> = [10, 200_000, 5, 5, 70_000, 1].iter().map(|&b| scan(b, 1.0)).collect();
        let sizes: Vec<Vec<usize>> = batches(&scans).map(|b| b.iter().map(|s| s.ranges.len()).collect()).collect();
        assert_eq!(sizes, vec![vec![10], vec![200_000], vec![5, 5], vec![70_000], vec![1]]);
        let many: Vec<Scan> = (0..130).map(|_| scan(180, 1.0)).collect();
        let counts: Vec<usize> = batches(&many).map(<[Scan]>::len).collect();
        assert_eq!(counts, vec![64, 64, 2]);
    }
}
