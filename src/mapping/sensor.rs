//! The evidential inverse sensor model of a laser beam.
//!
//! A beam that returns at range r is evidence that the cells it crosses before the hit
//! are empty and that the cells around the hit are occupied; it says nothing about the
//! cells beyond (Θ). A reading without return (at or beyond `no_return_range`, or beyond
//! the usable `max_range`) is evidence of free space only, up to `free_cutoff`, never of
//! an obstacle.

use super::frame::GridFrame;
use super::raycast::traverse;
use crate::map::Mass;

/// What one beam says about one cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Evidence {
    /// The beam ended in this cell (or within the hit thickness of it).
    Hit,
    /// The beam passed through this cell.
    Free,
}

/// Parameters of the inverse sensor model; see `Default` for the values and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorModel {
    /// Mass on {o} that one scan puts on a cell around a hit.
    pub occupied_mass: f64,
    /// Mass on {e} that one scan puts on a cell a beam crossed before its hit.
    pub free_mass: f64,
    /// Length (m) of the beam segment centred on the hit whose cells count as hit.
    pub hit_thickness: f64,
    /// Readings shorter than this (m) are dropouts and ignored.
    pub min_range: f64,
    /// Returns beyond this range (m) are too unreliable to mark an obstacle; they are
    /// treated like readings without return.
    pub max_range: f64,
    /// Readings at or beyond this range (m) mean "no return" (SICK LMS: 81.83 m).
    pub no_return_range: f64,
    /// How far (m) a reading without return is taken as evidence of free space.
    pub free_cutoff: f64,
}

impl Default for SensorModel {
    /// Defaults for a SICK LMS 2xx on an indoor robot, mapped at a few cm per cell:
    ///
    /// - `occupied_mass` 0.6, `free_mass` 0.3: a hit is stronger evidence than a pass
    ///   (a beam may pass a cell it only grazes, but it ends only where something is).
    ///   Under the conjunctive rule the categorical state of a cell then flips to o
    ///   after one hit and to e after three passes (with the default scan discount α = 0.1),
    ///   so a wall cell that one scan grazes
    ///   stays o, and only repeated disagreement leaves conflict.
    /// - `hit_thickness` 0.05 m: range noise (~1 cm) plus the pose error of corrected
    ///   logs (a few cm); one cell at 5 cm.
    /// - `max_range` 40 m: half the nominal 80 m, beyond which returns of dark surfaces
    ///   are sparse and 1° beams are more than 0.7 m apart.
    /// - `no_return_range` 81.8 m: the "no return" value of the CARMEN logs.
    /// - `free_cutoff` 5 m: a missing return may come from glass or a black surface, so
    ///   free space is only assumed over the distance where such surfaces still reflect.
    fn default() -> SensorModel {
        SensorModel {
            occupied_mass: 0.6,
            free_mass: 0.3,
            hit_thickness: 0.05,
            min_range: 0.02,
            max_range: 40.0,
            no_return_range: 81.8,
            free_cutoff: 5.0,
        }
    }
}

/// Why a sensor model cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error, miette::Diagnostic)]
pub enum ModelError {
    /// A mass outside [0, 1], or NaN: e.g. `--sensor-occupied 1.5`.
    #[error("`{name}` must lie in [0, 1], not {value}")]
    #[diagnostic(code(gridlore::mapping::sensor_mass))]
    MassOutOfRange {
        /// The parameter: `occupied_mass` or `free_mass`.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A length that is negative, infinite or NaN: e.g. `--sensor-max-range -1`.
    #[error("`{name}` must be a finite number ≥ 0, not {value}")]
    #[diagnostic(code(gridlore::mapping::sensor_length))]
    BadLength {
        /// The parameter, e.g. `max_range`.
        name: &'static str,
        /// The value given, in metres.
        value: f64,
    },
}

impl SensorModel {
    /// Checks that the masses are masses and the lengths are lengths.
    ///
    /// # Errors
    /// [`ModelError::MassOutOfRange`] for an `occupied_mass` or `free_mass` outside [0, 1] or NaN;
    /// [`ModelError::BadLength`] for a length (`hit_thickness`, a range, `free_cutoff`) that is negative, infinite or
    /// NaN.
    pub fn validate(&self) -> Result<(), ModelError> {
        for (name, value) in [("occupied_mass", self.occupied_mass), ("free_mass", self.free_mass)] {
            if !(0.0..=1.0).contains(&value) {
                return Err(ModelError::MassOutOfRange { name, value });
            }
        }
        for (name, value) in [
            ("hit_thickness", self.hit_thickness),
            ("min_range", self.min_range),
            ("max_range", self.max_range),
            ("no_return_range", self.no_return_range),
            ("free_cutoff", self.free_cutoff),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(ModelError::BadLength { name, value });
            }
        }
        Ok(())
    }

    /// True if a reading marks an obstacle at its range.
    pub fn is_hit(&self, range: f64) -> bool {
        range >= self.min_range && range <= self.max_range && range < self.no_return_range
    }

    /// The mass one scan puts on a cell with this evidence, after discounting the scan
    /// with α = `discount` (Shafer's discounting: a fraction α of every focal mass moves
    /// to Θ).
    pub fn mass(&self, evidence: Evidence, discount: f64) -> Mass {
        let keep = 1.0 - discount;
        match evidence {
            Evidence::Hit => {
                let o = keep * self.occupied_mass;
                Mass::new(0.0, 0.0, o, 1.0 - o)
            }
            Evidence::Free => {
                let e = keep * self.free_mass;
                Mass::new(0.0, e, 0.0, 1.0 - e)
            }
        }
    }

    /// Calls `out` with every cell of `frame` the beam says something about, in order
    /// along the beam. `origin` is the sensor position (m), `angle` the beam direction.
    pub fn beam(
        &self,
        frame: &GridFrame,
        origin: [f64; 2],
        angle: f64,
        range: f64,
        mut out: impl FnMut(u32, u32, Evidence),
    ) {
        if !range.is_finite() || range < self.min_range {
            return;
        }
        let hit = self.is_hit(range);
        let (free_until, length) = if hit {
            let half = self.hit_thickness / 2.0;
            (range - half, range + half)
        } else {
            (self.free_cutoff, self.free_cutoff)
        };
        if length <= 0.0 {
            return;
        }
        let (dx, dy) = (angle.cos(), angle.sin());
        let to = [origin[0] + length * dx, origin[1] + length * dy];
        let (a, b) = (frame.to_cell_units(origin), frame.to_cell_units(to));
        traverse(a, b, frame.width, frame.height, |c| {
            // A cell is free only if the beam leaves it before the hit zone begins; the
            // cell of the end point is always hit (the zone may be thinner than a cell).
            let evidence =
                if hit && (c.exit * length > free_until || c.exit >= 1.0) { Evidence::Hit } else { Evidence::Free };
            out(c.x, c.y, evidence);
            true
        });
    }
}
