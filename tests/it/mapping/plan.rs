//! Floor plans to ground truth, and the simulated office experiment, on small synthetic plans.

use gridlore::map::{Mass, State};
use gridlore::mapping::carmen;
use gridlore::mapping::plan::{classify, load_plan, plan_frame, truth_map, PlanPixel, PlanStyle};
use gridlore::mapping::simulate::{office_experiment, SimOptions};
use gridlore::mapping::{FusionOptions, SensorModel};

/// A 100 × 60 pixel plan (bottom row first): a 10-pixel grey band outside, a black outer
/// wall, a thin inner wall of outside-grey fill (2 pixels) with a 12-pixel door, white rooms.
fn grey_plan() -> (u32, u32, Vec<u8>) {
    let (w, h) = (100u32, 60u32);
    let mut g = vec![255u8; (w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            let v = if x < 10 || y < 10 || x >= w - 10 || y >= h - 10 {
                180
            } else if x < 12 || y < 12 || x >= w - 12 || y >= h - 12 {
                0
            } else if (50..52).contains(&x) && !(25..37).contains(&y) {
                190
            } else {
                255
            };
            g[(y * w + x) as usize] = v;
        }
    }
    (w, h, g)
}

#[test]
fn plan_pixels_are_classified() {
    let (w, h, g) = grey_plan();
    let plan = classify(w, h, &g, &PlanStyle::default());
    let at = |x, y| *plan.get(gridlore::map::Cell::new(x, y));
    assert_eq!(at(3, 3), PlanPixel::Outside);
    assert_eq!(at(11, 30), PlanPixel::Wall);
    assert_eq!(at(50, 15), PlanPixel::Wall, "thin grey wall fill is wall, not outside");
    assert_eq!(at(50, 30), PlanPixel::Free, "the door");
    assert_eq!(at(30, 30), PlanPixel::Free);
}

#[test]
fn truth_maps_at_plan_and_coarser_resolution() {
    let (w, h, g) = grey_plan();
    let plan = classify(w, h, &g, &PlanStyle::default());
    let fine = truth_map(&plan, 0.05, &plan_frame(&plan, 0.05, 0.05, u64::MAX).expect("frame"));
    assert_eq!((fine.width(), fine.height()), (100, 60));
    assert_eq!(*fine.get(gridlore::map::Cell::new(3, 3)), State::Unknown);
    assert_eq!(*fine.get(gridlore::map::Cell::new(11, 30)), State::Occupied);
    assert_eq!(*fine.get(gridlore::map::Cell::new(30, 30)), State::Empty);
    // At 10 cm a cell holds 2 × 2 pixels; any wall pixel makes it occupied.
    let coarse = truth_map(&plan, 0.05, &plan_frame(&plan, 0.05, 0.1, u64::MAX).expect("frame"));
    assert_eq!((coarse.width(), coarse.height()), (50, 30));
    assert_eq!(*coarse.get(gridlore::map::Cell::new(25, 10)), State::Occupied, "pixels 50-51");
    assert_eq!(*coarse.get(gridlore::map::Cell::new(5, 5)), State::Occupied, "pixels 10-11: outer wall");
    assert_eq!(*coarse.get(gridlore::map::Cell::new(4, 15)), State::Unknown);
    assert_eq!(*coarse.get(gridlore::map::Cell::new(15, 15)), State::Empty);
}

#[test]
fn png_rows_are_read_top_down() {
    let (w, h, g) = grey_plan();
    // Mark the picture's top-left interior pixel black: it is cell (20, h−1−20) in the grid.
    let mut img = image::GrayImage::new(w, h);
    for y in 0..h {
        for x in 0..w {
            img.put_pixel(x, h - 1 - y, image::Luma([g[(y * w + x) as usize]]));
        }
    }
    img.put_pixel(20, 20, image::Luma([0]));
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("plan.png");
    img.save(&path).expect("save png");
    let plan = load_plan(&path, &PlanStyle::default()).expect("plan loads");
    assert_eq!(*plan.get(gridlore::map::Cell::new(20, h - 1 - 20)), PlanPixel::Wall);
    assert_eq!(*plan.get(gridlore::map::Cell::new(20, 20)), PlanPixel::Free);
    assert!(load_plan(&dir.path().join("missing.png"), &PlanStyle::default()).is_err());
}

#[test]
fn simulated_office_maps_the_plan() {
    let (w, h, g) = grey_plan();
    let plan = classify(w, h, &g, &PlanStyle::default());
    let options = SimOptions { waypoint_spacing: 1.0, clearance: 0.3, ..SimOptions::default() };
    let run = || {
        office_experiment(&plan, &options, 0.05, &SensorModel::default(), &FusionOptions::default(), &|_| {})
            .expect("simulation runs")
    };
    let ex = run();
    assert!(ex.drive.scans.len() > 20, "{} scans", ex.drive.scans.len());
    // The robot drove through both rooms (the door is 12 pixels = 0.6 m wide).
    assert!(ex.drive.true_poses.iter().any(|p| p.x < 2.4) && ex.drive.true_poses.iter().any(|p| p.x > 2.7));
    let input = ex.input.map(Mass::categorize);
    // Wall surfaces lie on cell borders, and the hit zone (±2.5 cm) plus 1 cm noise
    // reaches up to two cells into free space; judge free space from the third cell on.
    let near_wall = |x: u32, y: u32| {
        (-2i64..=2).any(|dx| (-2i64..=2).any(|dy| ex.truth.at(x as i64 + dx, y as i64 + dy) == Some(&State::Occupied)))
    };
    let (mut free, mut free_ok, mut outside_seen) = (0, 0, 0);
    for c in ex.truth.positions() {
        let (t, i) = (*ex.truth.get(c), *input.get(c));
        match t {
            State::Empty if !near_wall(c.x, c.y) => {
                free += 1;
                free_ok += usize::from(i == State::Empty);
            }
            State::Unknown => outside_seen += usize::from(i != State::Unknown),
            _ => {}
        }
    }
    assert!(free_ok as f64 > 0.97 * free as f64, "{free_ok} of {free} free cells mapped empty");
    assert_eq!(outside_seen, 0, "no beam leaves the building");
    // The inner wall is seen as occupied (or in conflict at its edges), not as free.
    let wall_free = (12..48)
        .filter(|y| !(25..37).contains(y))
        .any(|y| (50..52).all(|x| *input.get(gridlore::map::Cell::new(x, y)) == State::Empty));
    assert!(!wall_free);
    // Deterministic per seed, different across seeds.
    assert_eq!(run().input, ex.input);
    let other = SimOptions { seed: 2, ..options };
    let ex2 = office_experiment(&plan, &other, 0.05, &SensorModel::default(), &FusionOptions::default(), &|_| {})
        .expect("simulation runs");
    assert_ne!(ex2.input, ex.input);
}

/// A simulated drive written as a CARMEN log reads back as the same scans
/// (bit for bit: shortest round-trip numbers), with one TRUEPOS line per scan.
#[test]
fn simulated_scans_round_trip_through_a_carmen_log() {
    let (w, h, g) = grey_plan();
    let plan = classify(w, h, &g, &PlanStyle::default());
    let options = SimOptions { waypoint_spacing: 1.0, clearance: 0.3, ..SimOptions::default() };
    let d = gridlore::mapping::simulate::drive(&plan, &options).expect("drive");
    let mut log = Vec::new();
    carmen::write_log(&mut log, &d.scans, &d.true_poses, "test").expect("write");
    let back = carmen::read_scans(log.as_slice(), "mem.log").expect("reads back");
    // The same scans, each knowing its line of the log.
    assert!(back.iter().all(|s| s.line > 0));
    let back: Vec<carmen::Scan> = back.into_iter().map(|s| carmen::Scan { line: 0, ..s }).collect();
    assert_eq!(back, d.scans);
    let text = String::from_utf8(log).expect("utf-8");
    let truepos: Vec<&str> = text.lines().filter(|l| l.starts_with("TRUEPOS ")).collect();
    assert_eq!(truepos.len(), d.true_poses.len());
    let first: Vec<f64> = truepos[0].split(' ').skip(1).take(3).map(|v| v.parse().expect("number")).collect();
    assert_eq!(first, [d.true_poses[0].x, d.true_poses[0].y, d.true_poses[0].theta]);

    // A scan whose beams are not the FLASER layout of its count cannot be written.
    let mut odd = d.scans[0].clone();
    odd.angle_step *= 0.5;
    let err = carmen::write_log(&mut Vec::new(), &[odd], &[], "test").expect_err("refused");
    assert!(err.to_string().contains("not the FLASER layout"), "{err}");
}
