//! The paper's office experiment with known ground truth: a simulated robot with a
//! 180° laser drives a coverage tour through a floor plan; its noisy scans, placed at
//! noisy pose estimates, are mapped like a real log, and the plan gives the truth.

use super::carmen::{beam_layout, Pose, Scan};
use super::frame::{GridFrame, GridTooLarge};
use super::grid_mapping::{build_mass_map, FusionOptions};
use super::plan::{plan_frame, truth_map, FloorPlan, PlanPixel};
use super::raycast::traverse;
use super::sensor::SensorModel;
use super::tour::{coverage_tour, TourOptions};
use crate::generate::rng::Rng;
use crate::map::{CategoricalMap, Fractions, MassMap, State};
use rayon::prelude::*;

/// The range a simulated reading without return reports (as a SICK LMS does).
pub const NO_RETURN: f64 = 81.91;

/// Parameters of the simulated robot; see `Default`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimOptions {
    /// Seed of the pose and range noise (the tour itself is deterministic).
    pub seed: u64,
    /// Metres per plan pixel.
    pub plan_resolution: f64,
    /// Distance (m) the robot keeps from walls.
    pub clearance: f64,
    /// Spacing (m) of the tour's waypoint lattice.
    pub waypoint_spacing: f64,
    /// Distance (m) driven between scans.
    pub scan_spacing: f64,
    /// Largest heading change (rad) between scans; turns on the spot add scans.
    pub max_turn: f64,
    /// Beams per scan over 180°.
    pub beams: usize,
    /// Farthest return (m) of the simulated laser.
    pub laser_range: f64,
    /// Standard deviation (m) of the range noise.
    pub range_noise: f64,
    /// Standard deviation (m) of the position error of the pose estimate.
    pub position_noise: f64,
    /// Standard deviation (rad) of the heading error of the pose estimate.
    pub heading_noise: f64,
    /// Correlation of the pose error from one scan to the next (0 = independent): the
    /// error of a SLAM estimate drifts rather than jumps.
    pub noise_correlation: f64,
    /// The most cells the map may have (a tiny resolution is refused before allocating).
    pub max_cells: u64,
}

impl Default for SimOptions {
    /// A Pioneer-like robot with a SICK LMS (181 beams, 1°, ±1 cm) whose pose estimate
    /// is off by about 1 cm and 0.1° (a well-converged SLAM), the error drifting over ~10
    /// scans; 0.25 m between scans (5 Hz at 1.25 m/s), waypoints every 2 m, 0.35 m from
    /// walls. With these, office_a maps to about 4 % conflict, as the paper's office map.
    fn default() -> SimOptions {
        SimOptions {
            seed: 1,
            plan_resolution: 0.05,
            clearance: 0.35,
            waypoint_spacing: 2.0,
            scan_spacing: 0.25,
            max_turn: 15f64.to_radians(),
            beams: 181,
            laser_range: 30.0,
            range_noise: 0.01,
            position_noise: 0.01,
            heading_noise: 0.1f64.to_radians(),
            noise_correlation: 0.9,
            max_cells: u64::MAX,
        }
    }
}

/// Why a simulation cannot run.
#[derive(Clone, Debug, PartialEq, thiserror::Error, miette::Diagnostic)]
pub enum SimError {
    /// No free pixel keeps `clearance` from every wall: e.g. `--clearance 5` in a plan of narrow corridors.
    #[error("the robot fits nowhere in the plan with {clearance} m clearance")]
    #[diagnostic(
        code(gridlore::mapping::no_room),
        help("lower the clearance or check that free space is white (≥ 250)")
    )]
    NoRoom {
        /// The clearance asked for, in metres.
        clearance: f64,
    },
    /// An option out of range: e.g. a `scan_spacing` of 0, a negative noise, or a `noise_correlation` of 1.
    #[error("`{name}` must be a positive number, not {value}")]
    #[diagnostic(code(gridlore::mapping::simulate_option))]
    BadOption {
        /// The option's field name (`scan_spacing`, `resolution`).
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// The map would have more cells than `max_cells` allows: e.g. `--resolution 1e-6`.
    #[error("at {resolution} m per cell the map would be {:.3e} × {:.3e} cells, more than the {} cells allowed", too_large.width, too_large.height, too_large.max_cells)]
    #[diagnostic(
        code(gridlore::mapping::simulate_too_large),
        help("use a coarser --resolution, or raise --max-memory")
    )]
    TooLarge {
        /// The cell size asked for, in metres.
        resolution: f64,
        /// The size the grid would have, and the bound.
        too_large: GridTooLarge,
    },
}

/// The simulated drive: true poses and the scans as the mapper sees them.
#[derive(Clone, Debug)]
pub struct Drive {
    /// Where the robot really was at each scan.
    pub true_poses: Vec<Pose>,
    /// The scans, with the (noisy) estimated pose of each.
    pub scans: Vec<Scan>,
}

/// Everything the office experiment produces.
#[derive(Clone, Debug)]
pub struct Experiment {
    /// The grid of both the map and the truth: origin at the plan's bottom-left corner.
    pub frame: GridFrame,
    /// The robot's true poses and its scans.
    pub drive: Drive,
    /// The evidential map built from the scans.
    pub input: MassMap,
    /// The ground truth: walls o, free space e, outside Θ.
    pub truth: CategoricalMap,
}

impl SimOptions {
    fn validate(&self) -> Result<(), SimError> {
        for (name, value) in [
            ("plan_resolution", self.plan_resolution),
            ("waypoint_spacing", self.waypoint_spacing),
            ("scan_spacing", self.scan_spacing),
            ("max_turn", self.max_turn),
            ("laser_range", self.laser_range),
            ("beams", self.beams as f64),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(SimError::BadOption { name, value });
            }
        }
        for (name, value) in [
            ("clearance", self.clearance),
            ("range_noise", self.range_noise),
            ("position_noise", self.position_noise),
            ("heading_noise", self.heading_noise),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SimError::BadOption { name, value });
            }
        }
        if !(0.0..1.0).contains(&self.noise_correlation) {
            return Err(SimError::BadOption { name: "noise_correlation", value: self.noise_correlation });
        }
        Ok(())
    }
}

/// Runs the whole experiment: drive, map at `resolution`, truth in the same frame.
///
/// # Errors
/// Those of [`experiment_frame`] and [`drive`]: an option out of range, a map too large, no room for the robot.
pub fn office_experiment(
    plan: &FloorPlan,
    options: &SimOptions,
    resolution: f64,
    model: &SensorModel,
    fusion: &FusionOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Experiment, SimError> {
    let frame = experiment_frame(plan, options, resolution)?;
    let drive = drive(plan, options)?;
    let input = build_mass_map(&drive.scans, &frame, model, fusion, progress);
    let truth = truth_map(plan, options.plan_resolution, &frame);
    Ok(Experiment { frame, drive, input, truth })
}

/// The state fractions of `input` over the cells inside the building: those
/// whose ground truth is e or o (the truth is Θ outside the plan).
pub fn inside_fractions(input: &CategoricalMap, truth: &CategoricalMap) -> Fractions {
    let inside: Vec<State> =
        input.cells().iter().zip(truth.cells()).filter(|(_, t)| t.is_fixed()).map(|(i, _)| *i).collect();
    let share = |s: State| inside.iter().filter(|&&c| c == s).count() as f64 / inside.len().max(1) as f64;
    Fractions {
        empty: share(State::Empty),
        occupied: share(State::Occupied),
        unknown: share(State::Unknown),
        conflict: share(State::Conflict),
    }
}

/// The frame the experiment maps into, after checking every option: errors
/// come here, before any work (or any output folder) is made.
///
/// # Errors
/// [`SimError::BadOption`] for an option out of range or a `resolution` that is not finite and positive;
/// [`SimError::TooLarge`] when the map would have more than `max_cells` cells.
pub fn experiment_frame(plan: &FloorPlan, options: &SimOptions, resolution: f64) -> Result<GridFrame, SimError> {
    options.validate()?;
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(SimError::BadOption { name: "resolution", value: resolution });
    }
    plan_frame(plan, options.plan_resolution, resolution, options.max_cells)
        .map_err(|too_large| SimError::TooLarge { resolution, too_large })
}

/// Drives the robot through the plan and records its scans.
///
/// # Errors
/// [`SimError::BadOption`] for an option out of range; [`SimError::NoRoom`] when no free pixel keeps `clearance` from
/// every wall.
pub fn drive(plan: &FloorPlan, options: &SimOptions) -> Result<Drive, SimError> {
    options.validate()?;
    let res = options.plan_resolution;
    let tour_options = TourOptions {
        clearance: options.clearance / res,
        spacing: ((options.waypoint_spacing / res).round() as usize).max(1),
    };
    let tour = coverage_tour(plan, &tour_options).ok_or(SimError::NoRoom { clearance: options.clearance })?;
    let w = plan.width() as usize;
    let points: Vec<[f64; 2]> =
        tour.iter().map(|&i| [((i % w) as f64 + 0.5) * res, ((i / w) as f64 + 0.5) * res]).collect();
    let true_poses = poses_along(&points, options);
    // The pose error: a stationary AR(1) process per coordinate.
    let mut rng = Rng::new(options.seed);
    let rho = options.noise_correlation;
    let innovation = (1.0 - rho * rho).sqrt();
    let sigma = [options.position_noise, options.position_noise, options.heading_noise];
    let mut error = sigma.map(|s| gaussian(&mut rng, s));
    let estimates: Vec<Pose> = true_poses
        .iter()
        .map(|p| {
            for k in 0..3 {
                error[k] = rho * error[k] + innovation * gaussian(&mut rng, sigma[k]);
            }
            Pose { x: p.x + error[0], y: p.y + error[1], theta: p.theta + error[2] }
        })
        .collect();
    let (start_angle, angle_step) = beam_layout(options.beams);
    let scans = true_poses
        .par_iter()
        .zip(&estimates)
        .enumerate()
        .map(|(k, (truth, estimate))| {
            // One random stream per scan keeps the parallel simulation deterministic.
            let mut rng = Rng::new(options.seed ^ (k as u64 + 1).wrapping_mul(0x9e37_79b9_7f4a_7c15));
            let ranges = (0..options.beams)
                .map(|i| {
                    let angle = truth.theta + start_angle + angle_step * i as f64;
                    match cast(plan, res, [truth.x, truth.y], angle, options.laser_range) {
                        Some(r) => (r + gaussian(&mut rng, options.range_noise)).max(0.0),
                        None => NO_RETURN,
                    }
                })
                .collect();
            Scan { pose: *estimate, start_angle, angle_step, ranges, timestamp: k as f64 * 0.2, line: 0 }
        })
        .collect();
    Ok(Drive { true_poses, scans })
}

/// Poses every `scan_spacing` metres along the polyline, heading along the path; turns
/// sharper than `max_turn` between two scans are done on the spot with extra scans.
fn poses_along(points: &[[f64; 2]], options: &SimOptions) -> Vec<Pose> {
    let Some(&first) = points.first() else {
        return Vec::new();
    };
    // Positions resampled by arc length.
    let mut samples = vec![first];
    let mut carried = 0.0;
    for pair in points.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        let mut t = options.scan_spacing - carried;
        while t <= len {
            let f = t / len;
            samples.push([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]);
            t += options.scan_spacing;
        }
        carried = len - (t - options.scan_spacing);
    }
    let mut poses: Vec<Pose> = Vec::with_capacity(samples.len());
    let mut heading = 0.0;
    for (k, p) in samples.iter().enumerate() {
        if let Some(q) = samples.get(k + 1) {
            heading = (q[1] - p[1]).atan2(q[0] - p[0]);
        }
        if let Some(prev) = poses.last().copied() {
            let turn = wrap(heading - prev.theta);
            let extra = (turn.abs() / options.max_turn).ceil() as usize;
            for j in 1..extra {
                poses.push(Pose { x: prev.x, y: prev.y, theta: wrap(prev.theta + turn * j as f64 / extra as f64) });
            }
        }
        poses.push(Pose { x: p[0], y: p[1], theta: heading });
    }
    poses
}

fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    a - t * ((a + t / 2.0) / t).floor()
}

/// The distance (m) from `origin` along `angle` to the first wall pixel, if within `range`.
fn cast(plan: &FloorPlan, res: f64, origin: [f64; 2], angle: f64, range: f64) -> Option<f64> {
    let from = [origin[0] / res, origin[1] / res];
    let to = [from[0] + range / res * angle.cos(), from[1] + range / res * angle.sin()];
    let cells = plan.cells();
    let w = plan.width() as usize;
    let mut hit = None;
    traverse(from, to, plan.width(), plan.height(), |c| {
        if cells[c.y as usize * w + c.x as usize] == PlanPixel::Wall {
            hit = Some(c.enter * range);
            return false;
        }
        true
    });
    hit
}

/// A sample of N(0, sigma²) by the Box–Muller transform. Kept by hand rather than
/// `rand_distr::Normal` (a ziggurat): the simulated offices, and with them every
/// figure of docs/RESULTS.md measured on them, are defined by this stream.
fn gaussian(rng: &mut Rng, sigma: f64) -> f64 {
    let u1 = 1.0 - rng.unit(); // in (0, 1]: the logarithm stays finite
    let u2 = rng.unit();
    sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}
