//! Evidential mapping with known poses on a synthetic square room: a robot inside a
//! 4 m × 4 m room whose walls run through the centres of cell columns/rows 19 and 100
//! of a 6 m × 6 m grid at 5 cm.

use gridlore::map::{Mass, State};
use gridlore::mapping::carmen::{beam_layout, read_log, Pose, Scan};
use gridlore::mapping::grid_mapping::scan_evidence;
use gridlore::mapping::{build_mass_map, FusionOptions, GridFrame, SensorModel};

const WALL: f64 = 2.025;
const NO_RETURN: f64 = 81.91;

fn frame() -> GridFrame {
    GridFrame { origin: [-3.0, -3.0], resolution: 0.05, width: 120, height: 120 }
}

/// The distance from (x, y) along `angle` to the room's walls.
fn room_range(x: f64, y: f64, angle: f64) -> f64 {
    let (c, s) = (angle.cos(), angle.sin());
    let tx = if c > 1e-12 {
        (WALL - x) / c
    } else if c < -1e-12 {
        (-WALL - x) / c
    } else {
        f64::INFINITY
    };
    let ty = if s > 1e-12 {
        (WALL - y) / s
    } else if s < -1e-12 {
        (-WALL - y) / s
    } else {
        f64::INFINITY
    };
    tx.min(ty)
}

fn room_scan(x: f64, y: f64, theta: f64) -> Scan {
    let (start_angle, angle_step) = beam_layout(181);
    let ranges = (0..181).map(|i| room_range(x, y, theta + start_angle + angle_step * i as f64)).collect();
    Scan { pose: Pose { x, y, theta }, start_angle, angle_step, ranges, timestamp: 0.0, line: 0 }
}

/// Writes the scans as a CARMEN log into a temporary folder and reads them back, so the
/// test covers the whole path from log text to map.
fn through_log(scans: &[Scan]) -> Vec<Scan> {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("room.log");
    let mut text = String::from("# synthetic square room\n");
    for s in scans {
        let r: Vec<String> = s.ranges.iter().map(|r| format!("{r:.4}")).collect();
        let p = s.pose;
        text += &format!("FLASER {} {} {} {} {} 0 0 0 1.0 test 1.0\n", r.len(), r.join(" "), p.x, p.y, p.theta);
        text += "ODOM 0 0 0 0 0 0 1.0 test 1.0\n";
    }
    std::fs::write(&path, text).expect("write log");
    read_log(&path).expect("log parses")
}

fn room_scans() -> Vec<Scan> {
    let mut scans = Vec::new();
    for (x, y) in [(0.0, 0.0), (0.6, 0.4), (-0.5, 0.3), (0.2, -0.7)] {
        for k in 0..4 {
            scans.push(room_scan(x, y, k as f64 * std::f64::consts::FRAC_PI_2));
        }
    }
    through_log(&scans)
}

fn states() -> gridlore::map::CategoricalMap {
    let scans = room_scans();
    build_mass_map(&scans, &frame(), &SensorModel::default(), &FusionOptions::default(), &|_| {}).map(Mass::categorize)
}

#[test]
fn walls_occupied_room_empty_beyond_unknown() {
    let map = states();
    let (mut inside, mut inside_empty) = (0, 0);
    let (mut wall, mut wall_occupied) = (0, 0);
    let (mut beyond, mut beyond_unknown, mut beyond_empty) = (0, 0, 0);
    for c in map.positions() {
        let s = *map.get(c);
        let (x, y) = (c.x as i64, c.y as i64);
        let ring = |lo: i64, hi: i64| x >= lo && x <= hi && y >= lo && y <= hi;
        if ring(23, 96) {
            inside += 1;
            inside_empty += usize::from(s == State::Empty);
        } else if ring(19, 100) && !ring(20, 99) && x != y && x + y != 119 {
            // The wall ring, corners left out (beams hit them at grazing angles).
            wall += 1;
            wall_occupied += usize::from(s == State::Occupied);
        } else if !ring(18, 101) {
            beyond += 1;
            beyond_unknown += usize::from(s == State::Unknown);
            beyond_empty += usize::from(s == State::Empty);
        }
    }
    assert!(inside_empty as f64 >= 0.98 * inside as f64, "{inside_empty} of {inside} inside cells empty");
    assert!(wall_occupied as f64 >= 0.9 * wall as f64, "{wall_occupied} of {wall} wall cells occupied");
    assert_eq!(beyond_empty, 0, "no beam passes a wall");
    assert!(beyond_unknown as f64 >= 0.99 * beyond as f64, "{beyond_unknown} of {beyond} beyond cells unknown");
}

#[test]
fn disagreeing_scans_leave_conflict() {
    // Three scans see an obstacle 1 m ahead (a person), three later ones see the wall.
    let mut scans = Vec::new();
    for _ in 0..3 {
        let mut s = room_scan(0.0, 0.0, 0.0);
        s.ranges[90] = 1.025; // straight ahead: the centre of cell x = 80
        scans.push(s);
    }
    for _ in 0..3 {
        scans.push(room_scan(0.0, 0.0, 0.0));
    }
    let map = build_mass_map(&scans, &frame(), &SensorModel::default(), &FusionOptions::default(), &|_| {});
    let person = map.get(gridlore::map::Cell::new(80, 60));
    assert_eq!(person.categorize(), State::Conflict, "{person:?}");
    // The same scans in the other order give the same masses: the fusion is commutative.
    scans.reverse();
    let reversed = build_mass_map(&scans, &frame(), &SensorModel::default(), &FusionOptions::default(), &|_| {});
    for (a, b) in map.cells().iter().zip(reversed.cells()) {
        for k in 0..4 {
            assert!((a.0[k] - b.0[k]).abs() < 1e-12);
        }
    }
}

#[test]
fn forgetting_lets_recent_scans_win() {
    let mut scans = Vec::new();
    for _ in 0..3 {
        let mut s = room_scan(0.0, 0.0, 0.0);
        s.ranges[90] = 1.025;
        scans.push(s);
    }
    for _ in 0..30 {
        scans.push(room_scan(0.0, 0.0, 0.0));
    }
    let fusion = FusionOptions { forgetting: 0.3, ..FusionOptions::default() };
    let map = build_mass_map(&scans, &frame(), &SensorModel::default(), &fusion, &|_| {});
    assert_eq!(map.get(gridlore::map::Cell::new(80, 60)).categorize(), State::Empty);
}

#[test]
fn max_range_readings_are_free_space_never_hits() {
    let mut scan = room_scan(0.0, 0.0, 0.0);
    scan.ranges.iter_mut().for_each(|r| *r = NO_RETURN);
    let model = SensorModel { free_cutoff: 1.0, ..SensorModel::default() };
    let big = GridFrame { origin: [-5.0, -5.0], resolution: 0.05, width: 200, height: 200 };
    let scans = vec![scan; 4];
    let map = build_mass_map(&scans, &big, &model, &FusionOptions::default(), &|_| {}).map(Mass::categorize);
    let count = |s| map.cells().iter().filter(|&&c| c == s).count();
    assert_eq!(count(State::Occupied), 0);
    assert_eq!(count(State::Conflict), 0);
    // Free up to the 1 m cut-off in front of the robot, nothing beyond it.
    assert_eq!(*map.get(gridlore::map::Cell::new(100 + 15, 100)), State::Empty);
    assert_eq!(*map.get(gridlore::map::Cell::new(100 + 25, 100)), State::Unknown);
    assert_eq!(*map.get(gridlore::map::Cell::new(100 - 10, 100)), State::Unknown, "nothing behind the laser");
}

#[test]
fn one_scan_gives_one_mass_per_cell() {
    // Next to the laser every beam of the scan crosses the same cell; it still gets the
    // mass of one pass, and the wall cell the mass of one hit.
    let scan = room_scan(0.0, 0.0, 0.0);
    let keys = scan_evidence(&scan, &frame(), &SensorModel::default());
    let mut cells: Vec<u64> = keys.iter().map(|k| k / 2).collect();
    cells.dedup();
    assert_eq!(cells.len(), keys.len(), "one key per cell");
    let fusion = FusionOptions::default();
    let model = SensorModel::default();
    let map = build_mass_map(&[scan], &frame(), &model, &fusion, &|_| {});
    let near = map.get(gridlore::map::Cell::new(60, 60));
    let e = model.free_mass * (1.0 - fusion.scan_discount);
    assert!((near.get(State::Empty) - e).abs() < 1e-12, "{near:?}");
    let wall = map.get(gridlore::map::Cell::new(100, 60));
    let o = model.occupied_mass * (1.0 - fusion.scan_discount);
    assert!((wall.get(State::Occupied) - o).abs() < 1e-12, "{wall:?}");
}

#[test]
fn fused_mass_follows_the_closed_form() {
    // n_o hits and n_e passes: m(∅) = P_o·P_e with P = 1 − (1 − m)^n (see grid_mapping).
    let model = SensorModel::default();
    let fusion = FusionOptions::default();
    let (o1, e1) = (model.occupied_mass * 0.9, model.free_mass * 0.9);
    let mut scans = Vec::new();
    for _ in 0..2 {
        let mut s = room_scan(0.0, 0.0, 0.0);
        s.ranges[90] = 1.025;
        scans.push(s);
    }
    for _ in 0..5 {
        scans.push(room_scan(0.0, 0.0, 0.0));
    }
    let m = *build_mass_map(&scans, &frame(), &model, &fusion, &|_| {}).get(gridlore::map::Cell::new(80, 60));
    let (po, pe) = (1.0 - (1.0 - o1).powi(2), 1.0 - (1.0 - e1).powi(5));
    let expected = [po * pe, (1.0 - po) * pe, po * (1.0 - pe), (1.0 - po) * (1.0 - pe)];
    for k in 0..4 {
        assert!((m.0[k] - expected[k]).abs() < 1e-12, "{m:?} vs {expected:?}");
    }
}

#[test]
fn automatic_extent_covers_poses_and_hits() {
    let scans = room_scans();
    let model = SensorModel::default();
    let f =
        GridFrame::around_scans(&scans, 0.05, 0.0, 0.1, u64::MAX, |r| model.is_hit(r)).expect("size").expect("frame");
    // The hits lie on the walls at ±2.025 m (up to the log's 0.1 mm rounding); with the
    // 0.1 m margin the grid spans ±2.125 m, 85 cells (86 when rounding tips it over).
    assert!((f.origin[0] + 2.125).abs() < 1e-3 && (f.origin[1] + 2.125).abs() < 1e-3, "{f:?}");
    assert!((85..=86).contains(&f.width) && f.width == f.height, "{f:?}");
}
