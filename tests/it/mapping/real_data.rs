//! Maps of the real logs in `data/`; `#[ignore]`d because they take seconds: `cargo test --release --test it mapping::real_data -- --ignored --nocapture`.

use gridlore::map::CategoricalMap;
use gridlore::mapping::{build_mass_map, read_log, FusionOptions, GridFrame, SensorModel};
use std::path::Path;

const LOGS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/data/logs");

fn map_log(name: &str) -> Option<CategoricalMap> {
    let path = Path::new(LOGS).join(name);
    if !path.exists() {
        eprintln!("skipped: {} is absent", path.display());
        return None;
    }
    let start = std::time::Instant::now();
    let scans = read_log(&path).expect("log parses");
    let model = SensorModel::default();
    let frame = GridFrame::around_scans(&scans, 0.05, 0.001, 0.05, u64::MAX, |r| model.is_hit(r))
        .expect("size")
        .expect("log has hits");
    let mass = build_mass_map(&scans, &frame, &model, &FusionOptions::default(), &|_| {});
    let map = mass.map(|m| m.categorize());
    let f = map.fractions();
    eprintln!(
        "{name}: {} scans, {}x{} cells, o {:.1}% e {:.1}% unknown {:.1}% conflict {:.1}% in {:.2?}",
        scans.len(),
        map.width(),
        map.height(),
        100.0 * f.occupied,
        100.0 * f.empty,
        100.0 * f.unknown,
        100.0 * f.conflict,
        start.elapsed()
    );
    Some(map)
}

#[test]
#[ignore = "takes seconds; run with --ignored"]
fn intel_map_resembles_the_papers_input() {
    let Some(map) = map_log("intel.gfs.log") else {
        return;
    };
    let f = map.fractions();
    // The paper: 569 × 567 cells, 5 % o, 57 % e, 28 % Θ, 10 % ∅.
    assert!((540..=600).contains(&map.width()) && (540..=600).contains(&map.height()));
    assert!(f.empty > 0.45 && f.empty < 0.70, "empty {}", f.empty);
    assert!(f.occupied > 0.02 && f.occupied < 0.12, "occupied {}", f.occupied);
}

#[test]
#[ignore = "takes seconds; run with --ignored"]
fn aces_and_freiburg_map() {
    for name in ["aces-corrected.log.gz", "freiburg-101-corrected.log.gz"] {
        if let Some(map) = map_log(name) {
            let f = map.fractions();
            assert!(f.empty > 0.05 && f.occupied > 0.005, "{name}: {f:?}");
        }
    }
}

#[test]
#[ignore = "takes seconds; run with --ignored"]
fn lab_plan_aligns_to_the_intel_map() {
    use gridlore::mapping::align::{align_plan, AlignOptions};
    use gridlore::mapping::plan::{load_plan, PlanStyle};
    let plan_path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/plans/lab_intel.png");
    let Some(map) = map_log("intel.gfs.log") else {
        return;
    };
    let plan = load_plan(Path::new(plan_path), &PlanStyle::default()).expect("plan loads");
    let found = align_plan(&plan, &map, &AlignOptions::default()).expect("walls");
    eprintln!("alignment {:?}: agreement {:.3}", found.transform, found.agreement);
    // The drawn plan is about 0.042 m per pixel (0.85 cells at 5 cm).
    assert!((found.transform.scale - 0.85).abs() < 0.05, "{:?}", found.transform);
    assert!(found.agreement > 0.8, "agreement {}", found.agreement);
}

/// A resolution too fine for the whole log fails without any one scan too:
/// the search for a culprit is one more bounds pass, not one per scan (it
/// once recursed scan by scan, cloning the rest: more than 15 s on the 910
/// scans of the Intel log, now a fraction of a second).
#[test]
fn a_too_fine_resolution_on_a_long_log_is_refused_with_no_culprit() {
    let scans = read_log(Path::new("data/logs/intel.gfs.log")).expect("the shipped log");
    let model = SensorModel::default();
    let err = GridFrame::around_scans(&scans, 1e-7, 0.001, 0.05, 1 << 40, |r| model.is_hit(r))
        .expect_err("far more cells than allowed");
    assert_eq!(err.culprit, None, "no single scan is to blame");
    assert!(err.width * err.height > (1u64 << 40) as f64);
}
