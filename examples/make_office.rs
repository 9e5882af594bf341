//! Writes `examples/office.map` (+ `office.png`, + the ground truth
//! `office_truth.map`): a simulated fused laser map of an office floor.
//! Run: `cargo run --release --example make_office`.
//!
//! The simulation follows the paper's office experiment in spirit (Section 6.2):
//! a robot with a 180° laser scanner (1° steps, 8 m range, 5 cm cells) drives
//! along the corridor and into some rooms, twice. Each drive gives one
//! evidential map (free and occupied evidence per cell from beam counts);
//! the second drive has a pose error (a small shift and rotation), and people
//! walk in the corridor during the first. The two maps are fused with the
//! conjunctive rule and categorized, so conflicts appear along walls and where
//! people stood, unknown cells in rooms behind closed doors, in shadows and at
//! the sparse far ends of the beams.

use gridlore::format::{write_categorical, write_mass};
use gridlore::generate::rng::Rng;
use gridlore::map::{categorize, fuse, CategoricalMap, Cell, Grid, Mass, MassMap, State};
use std::f64::consts::PI;
use std::path::Path;

const W: u32 = 240;
const H: u32 = 180;
const MAX_RANGE: f64 = 160.0; // 8 m in 5 cm cells
const RANGE_NOISE: f64 = 0.35; // cells, standard deviation

/// Walls, rooms, doors and furniture; true = occupied. Origin bottom-left.
fn ground_truth() -> Grid<bool> {
    let mut g = Grid::filled(W, H, false);
    let mut rect = |x0: u32, y0: u32, x1: u32, y1: u32, v: bool| {
        for y in y0..y1 {
            for x in x0..x1 {
                *g.get_mut(Cell::new(x, y)) = v;
            }
        }
    };
    // Outer walls, 3 cells thick.
    rect(0, 0, W, 3, true);
    rect(0, H - 3, W, H, true);
    rect(0, 0, 3, H, true);
    rect(W - 3, 0, W, H, true);
    // Corridor y 78..100 between two long walls.
    rect(0, 75, W, 78, true);
    rect(0, 100, W, 103, true);
    // Rooms below (x splits) and above.
    for x in [80, 150] {
        rect(x, 0, x + 3, 78, true);
    }
    for x in [60, 115, 170] {
        rect(x, 100, x + 3, H, true);
    }
    // Doors (gaps of 16 cells = 80 cm) in the corridor walls; closed doors stay walls.
    let open_below = [(30, true), (110, true), (190, false)];
    let open_above = [(25, true), (80, true), (135, true), (200, true)];
    for (x, open) in open_below {
        if open {
            rect(x, 75, x + 16, 78, false);
        }
    }
    for (x, open) in open_above {
        if open {
            rect(x, 100, x + 16, 103, false);
        }
    }
    // A door between two rooms above and a cut-out corner in the corridor.
    rect(115, 140, 118, 156, false);
    rect(0, 78, 12, 100, true);
    // Furniture: desks, a cupboard, a round pillar.
    rect(15, 20, 45, 32, true);
    rect(95, 15, 125, 25, true);
    rect(100, 45, 112, 60, true);
    rect(8, 150, 30, 160, true);
    rect(130, 160, 160, 172, true);
    rect(185, 120, 200, 150, true);
    rect(215, 160, 232, 172, true);
    for y in 85..93 {
        for x in 160..168 {
            let (dx, dy) = (x as f64 - 163.5, y as f64 - 88.5);
            if dx * dx + dy * dy <= 14.0 {
                *g.get_mut(Cell::new(x, y)) = true;
            }
        }
    }
    g
}

/// A robot pose in cells and radians.
#[derive(Clone, Copy)]
struct Pose {
    x: f64,
    y: f64,
    heading: f64,
}

/// The drive: waypoints, with poses every 6 cells along the straight legs.
fn path(waypoints: &[(f64, f64)]) -> Vec<Pose> {
    let mut poses = Vec::new();
    for leg in waypoints.windows(2) {
        let ((x0, y0), (x1, y1)) = (leg[0], leg[1]);
        let len = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
        let heading = (y1 - y0).atan2(x1 - x0);
        let steps = (len / 6.0).ceil().max(1.0) as usize;
        for i in 0..steps {
            let t = i as f64 / steps as f64;
            poses.push(Pose { x: x0 + t * (x1 - x0), y: y0 + t * (y1 - y0), heading });
        }
    }
    poses
}

/// A standard normal sample by Box–Muller from the library's splitmix64. Not
/// `mapping::simulate`'s: this one clamps u at 1e-12 where that one takes
/// 1 − u, and the shipped `office.map` (and every figure made from it) was
/// drawn with this one.
fn normal(rng: &mut Rng) -> f64 {
    let (u, v) = (rng.unit().max(1e-12), rng.unit());
    (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
}

/// Free and occupied beam counts per cell of one drive.
struct Counts {
    free: Grid<u32>,
    occupied: Grid<u32>,
}

/// Simulates one drive. The beams travel in `world` from the true poses; the
/// map is drawn from the believed poses (true pose + `shift`, + `turn` radians).
fn drive(world: &Grid<bool>, poses: &[Pose], shift: (f64, f64), turn: f64, rng: &mut Rng) -> Counts {
    let mut c = Counts { free: Grid::filled(W, H, 0), occupied: Grid::filled(W, H, 0) };
    for p in poses {
        for beam in 0..=180 {
            let angle = p.heading + (beam as f64 - 90.0).to_radians();
            let Some(range) = cast(world, p.x, p.y, angle) else {
                continue;
            };
            let measured = (range + RANGE_NOISE * normal(rng)).max(0.0);
            let (bx, by, ba) = (p.x + shift.0, p.y + shift.1, angle + turn);
            mark(&mut c, bx, by, ba, measured);
        }
    }
    c
}

/// The distance to the first occupied cell along a ray, if within range.
fn cast(world: &Grid<bool>, x: f64, y: f64, angle: f64) -> Option<f64> {
    let (dx, dy) = (angle.cos(), angle.sin());
    let mut t = 0.0;
    while t < MAX_RANGE {
        let (cx, cy) = ((x + t * dx).floor() as i64, (y + t * dy).floor() as i64);
        match world.at(cx, cy) {
            Some(true) | None => return Some(t),
            Some(false) => {}
        }
        t += 0.2;
    }
    None
}

/// Free evidence along the beam up to `range`, occupied evidence at its end.
fn mark(c: &mut Counts, x: f64, y: f64, angle: f64, range: f64) {
    let (dx, dy) = (angle.cos(), angle.sin());
    let mut last = None;
    let mut t = 0.0;
    while t < range {
        let cell = ((x + t * dx).floor() as i64, (y + t * dy).floor() as i64);
        if Some(cell) != last && c.free.contains(cell.0, cell.1) {
            *c.free.get_mut(Cell::new(cell.0 as u32, cell.1 as u32)) += 1;
        }
        last = Some(cell);
        t += 0.2;
    }
    let end = ((x + range * dx).floor() as i64, (y + range * dy).floor() as i64);
    if c.occupied.contains(end.0, end.1) {
        *c.occupied.get_mut(Cell::new(end.0 as u32, end.1 as u32)) += 1;
    }
}

/// One drive's evidential map: simple support for e and o from the beam
/// counts, combined by Dempster's (normalised) rule within the drive.
fn masses(c: &Counts) -> MassMap {
    let mut m = Grid::filled(W, H, Mass::VACUOUS);
    for cell in c.free.positions().collect::<Vec<_>>() {
        let (nf, no) = (*c.free.get(cell), *c.occupied.get(cell));
        let se = 0.95 * (1.0 - 0.55f64.powi(nf as i32));
        let so = 0.95 * (1.0 - 0.35f64.powi(no as i32));
        let k = 1.0 - se * so;
        let e = se * (1.0 - so) / k;
        let o = so * (1.0 - se) / k;
        *m.get_mut(cell) = Mass::new(0.0, e, o, 1.0 - e - o);
    }
    m
}

fn main() -> miette::Result<()> {
    let truth = ground_truth();
    // People standing in the corridor during the first drive only.
    let mut busy = truth.clone();
    for (px, py) in [(70u32, 86u32), (128, 92), (205, 83)] {
        for y in py..py + 4 {
            for x in px..px + 4 {
                *busy.get_mut(Cell::new(x, y)) = true;
            }
        }
    }
    let first = path(&[
        (20.0, 89.0),
        (38.0, 89.0),
        (38.0, 40.0),
        (60.0, 45.0),
        (38.0, 40.0),
        (38.0, 89.0),
        (118.0, 89.0),
        (118.0, 40.0),
        (135.0, 60.0),
        (118.0, 40.0),
        (118.0, 89.0),
        (230.0, 89.0),
    ]);
    let second = path(&[
        (228.0, 90.0),
        (208.0, 90.0),
        (208.0, 135.0),
        (225.0, 140.0),
        (208.0, 135.0),
        (208.0, 90.0),
        (143.0, 90.0),
        (143.0, 125.0),
        (143.0, 90.0),
        (33.0, 90.0),
        (33.0, 130.0),
        (45.0, 135.0),
        (33.0, 130.0),
        (33.0, 90.0),
    ]);
    let mut rng = Rng::new(2024);
    let m1 = masses(&drive(&busy, &first, (0.0, 0.0), 0.0, &mut rng));
    let m2 = masses(&drive(&truth, &second, (1.4, -1.2), 0.9f64.to_radians(), &mut rng));
    let fused = fuse([("drive-1", m1), ("drive-2", m2)])?.ok_or_else(|| miette::miette!("nothing fused"))?;
    let map = categorize(&fused);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    write_categorical(&dir.join("office.map"), &map, None)?;
    write_categorical(&dir.join("office.png"), &map, None)?;
    let truth_map: CategoricalMap = truth.map(|&o| if o { State::Occupied } else { State::Empty });
    write_categorical(&dir.join("office_truth.map"), &truth_map, None)?;
    if std::env::args().any(|a| a == "--masses") {
        write_mass(&dir.join("office_fused.npy"), &fused, None)?;
    }
    let f = map.fractions();
    println!(
        "office: {W}×{H}, e {:.1} %, o {:.1} %, Θ {:.1} %, ∅ {:.1} %",
        f.empty * 100.0,
        f.occupied * 100.0,
        f.unknown * 100.0,
        f.conflict * 100.0
    );
    Ok(())
}
