//! The thinned map lies on the whole log's grid, cell for cell.

use gridlore::bench::reveal::map_case;
use gridlore::mapping::log_map::log_frame;
use gridlore::mapping::{build_mass_map, FusionOptions, LogGrid, Pose, Scan, SensorModel, Thinning};
use std::path::Path;

/// A robot driving along x, scanning a wall 2 m ahead; every scan sees a little further.
pub fn corridor(n: usize) -> Vec<Scan> {
    (0..n)
        .map(|i| Scan {
            pose: Pose { x: 0.3 * i as f64, y: 0.0, theta: 0.0 },
            start_angle: -std::f64::consts::FRAC_PI_2,
            angle_step: std::f64::consts::PI / 36.0,
            ranges: (0..36).map(|b| 1.0 + 0.02 * ((b + i) % 7) as f64).collect(),
            timestamp: f64::NAN,
            line: i + 1,
        })
        .collect()
}

#[test]
fn thinned_and_full_maps_share_the_whole_logs_grid() {
    let scans = corridor(12);
    let (model, fusion, grid) =
        (SensorModel::default(), FusionOptions::default(), LogGrid { resolution: 0.1, ..LogGrid::default() });
    let path = Path::new("corridor.log");
    let frame = log_frame(path, &scans, &grid, &model).unwrap();
    for thinning in [Thinning::Keep(4), Thinning::First(0.5), Thinning::Beams(3)] {
        let case = map_case(path, &scans, &thinning, &grid, &model, &fusion, &|_| {}).unwrap();
        assert_eq!(case.frame, frame, "{thinning:?}: the frame is the whole log's");
        assert_eq!((case.thinned.width(), case.thinned.height()), (case.full.width(), case.full.height()));
        // Cell for cell: the thinned map is the kept scans fused on that very grid.
        let expected = build_mass_map(&thinning.apply(&scans), &frame, &model, &fusion, &|_| {});
        assert_eq!(case.thinned, expected, "{thinning:?}");
        assert_eq!(case.full, build_mass_map(&scans, &frame, &model, &fusion, &|_| {}).map(|m| m.categorize()));
    }
    // The first half sees less than the whole: some cell the full log fixes stays vacuous.
    let half = map_case(path, &scans, &Thinning::First(0.5), &grid, &model, &fusion, &|_| {}).unwrap();
    let revealed_vacuous = half
        .thinned
        .cells()
        .iter()
        .zip(half.full.cells())
        .filter(|(m, f)| **m == gridlore::map::Mass::VACUOUS && f.is_fixed())
        .count();
    assert!(revealed_vacuous > 0);
}
