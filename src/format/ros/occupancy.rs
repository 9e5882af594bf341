//! From a map image's pixels to cells: first the reading map_server (nav2's
//! `map_io`) gives a pixel in each `mode`, then gridlore's state or masses.
//!
//! map_server reduces a pixel to an `OccupancyGrid` value: −1 unknown, 0 free,
//! 100 occupied and, in `scale` and `raw` modes, grades in between. A grade is
//! an *observed* cell the sensors could not settle: in the evidential model that
//! is conflict, not ignorance, so by default it becomes ∅ ([`Ambiguous`]).

use crate::map::{Mass, State};

/// How map_server turns pixels into occupancy (the YAML's `mode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MapMode {
    /// Three values by the thresholds; map_saver's default.
    #[default]
    Trinary,
    /// Shades between the thresholds are graded 0–100; a pixel that is not opaque is unknown.
    Scale,
    /// The grey value itself is the occupancy in percent (0–100); above 100 unknown.
    Raw,
}

impl MapMode {
    /// The mode named in a YAML file, or `None` for any other word.
    pub fn parse(word: &str) -> Option<MapMode> {
        match word {
            "trinary" => Some(MapMode::Trinary),
            "scale" => Some(MapMode::Scale),
            "raw" => Some(MapMode::Raw),
            _ => None,
        }
    }
}

/// What an observed but ambiguous cell (between the thresholds) becomes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Ambiguous {
    /// ∅: observed, contradictory; the rules may settle it.
    #[default]
    Conflict,
    /// Θ, as map_server's trinary mode reads it.
    Unknown,
}

impl Ambiguous {
    /// The state an ambiguous cell takes.
    pub fn state(self) -> State {
        match self {
            Ambiguous::Conflict => State::Conflict,
            Ambiguous::Unknown => State::Unknown,
        }
    }
}

/// How a YAML says pixels read: its mode, thresholds and `negate`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interpretation {
    /// The YAML's `mode` (trinary when absent).
    pub mode: MapMode,
    /// Occupancy above this is occupied.
    pub occupied_thresh: f64,
    /// Occupancy below this is free.
    pub free_thresh: f64,
    /// True: white is occupied.
    pub negate: bool,
}

/// A pixel as map_server sees it: the mean of its colour channels and its
/// alpha (if the image has one), both scaled to [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pixel {
    /// The mean of R, G and B (the grey value of a greyscale image), 0 black to 1 white.
    pub colour: f64,
    /// Alpha: 1 opaque, 0 transparent; `None` for an image without alpha.
    pub alpha: Option<f64>,
}

/// map_saver's grey for an unknown cell, 205 of 255.
const UNKNOWN_GREY: f64 = 205.0 / 255.0;

/// One cell as read: map_server's value, told apart from the observed in-between cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reading {
    /// −1: nothing known (map_saver's grey, a transparent pixel, a raw value above 100).
    Unknown,
    /// 0.
    Free,
    /// 100.
    Occupied,
    /// Observed between the thresholds: the occupancy's place between them in percent, 1–99.
    Graded(u8),
}

impl Interpretation {
    /// The reading of one pixel, as nav2's `loadMapFromFile` computes it, with
    /// the in-between cells kept as [`Reading::Graded`] (see SEMANTICS §2.5).
    pub fn read(&self, px: Pixel) -> Reading {
        let opaque = px.alpha.is_none_or(|a| a >= 1.0);
        match self.mode {
            MapMode::Trinary => {
                // map_server averages alpha in with the colour channels in this mode.
                let shade = px.alpha.map_or(px.colour, |a| (3.0 * px.colour + a) / 4.0);
                match self.threshold(self.occupancy(shade)) {
                    // map_server reads these as −1; gridlore keeps map_saver's grey and
                    // see-through pixels unknown and grades the other shades.
                    Err(_) if !opaque || (px.colour - UNKNOWN_GREY).abs() < 1e-9 => Reading::Unknown,
                    Err(grade) => Reading::Graded(grade),
                    Ok(r) => r,
                }
            }
            MapMode::Scale if !opaque => Reading::Unknown,
            MapMode::Scale => {
                let occupancy = self.occupancy(px.colour);
                match self.threshold(occupancy) {
                    Ok(r) => r,
                    // map_server rounds the place in the band to 0–100: the ends are free and occupied.
                    Err(_) => match self.place(occupancy).round() {
                        p if p <= 0.0 => Reading::Free,
                        p if p >= 100.0 => Reading::Occupied,
                        p => Reading::Graded(p as u8),
                    },
                }
            }
            MapMode::Raw => {
                // nav2 reads the grey value as the percentage itself, `negate` not applied.
                let value = (px.colour * 255.0).round();
                if value > 100.0 {
                    return Reading::Unknown;
                }
                self.threshold(value / 100.0).unwrap_or_else(Reading::Graded)
            }
        }
    }

    /// The occupancy of a shade: 1 − shade, or the shade itself when `negate`.
    fn occupancy(&self, shade: f64) -> f64 {
        if self.negate {
            shade
        } else {
            1.0 - shade
        }
    }

    /// Free or occupied by the thresholds, or the grade (1–99) of an occupancy between them.
    fn threshold(&self, occupancy: f64) -> Result<Reading, u8> {
        if occupancy > self.occupied_thresh {
            Ok(Reading::Occupied)
        } else if occupancy < self.free_thresh {
            Ok(Reading::Free)
        } else {
            Err(self.place(occupancy).round().clamp(1.0, 99.0) as u8)
        }
    }

    /// Where an occupancy lies between the thresholds, 0 at `free_thresh` to 100 at `occupied_thresh`.
    fn place(&self, occupancy: f64) -> f64 {
        let band = self.occupied_thresh - self.free_thresh;
        if band > 0.0 {
            (occupancy - self.free_thresh) / band * 100.0
        } else {
            50.0
        }
    }
}

impl Reading {
    /// The cell's state; an in-between cell takes `ambiguous`'s.
    pub fn state(self, ambiguous: Ambiguous) -> State {
        match self {
            Reading::Unknown => State::Unknown,
            Reading::Free => State::Empty,
            Reading::Occupied => State::Occupied,
            Reading::Graded(_) => ambiguous.state(),
        }
    }

    /// The cell's masses: one-hot on its state; an in-between cell with grade g
    /// keeps half its mass on `ambiguous`'s state and splits the other half by
    /// q = g/100: m(o) = q/2, m(e) = (1 − q)/2, so it categorizes to that state
    /// (SEMANTICS §1.5) and the grade stays for fusion.
    pub fn mass(self, ambiguous: Ambiguous) -> Mass {
        match self {
            Reading::Graded(g) => {
                let q = f64::from(g) / 100.0;
                let mut m = Mass::new(0.0, (1.0 - q) / 2.0, q / 2.0, 0.0);
                m.0[ambiguous.state().mask() as usize] = 0.5;
                m
            }
            r => Mass::categorical(r.state(ambiguous)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn interp(mode: MapMode) -> Interpretation {
        Interpretation { mode, occupied_thresh: 0.65, free_thresh: 0.196, negate: false }
    }

    fn grey(v: u8) -> Pixel {
        Pixel { colour: f64::from(v) / 255.0, alpha: None }
    }

    #[test]
    fn every_grey_of_every_mode_reads_as_nav2_reads_it_apart_from_the_grades() {
        // nav2's value for each 8-bit grey, written out from its formulas by mode:
        // trinary −1/0/100; scale rint((occ − 0.196)/0.454·100) in the band; raw the grey itself.
        for v in 0..=255u8 {
            let occ = 1.0 - f64::from(v) / 255.0;
            let trinary = interp(MapMode::Trinary).read(grey(v));
            let want = if occ > 0.65 {
                Reading::Occupied
            } else if occ < 0.196 {
                Reading::Free
            } else if v == 205 {
                Reading::Unknown
            } else {
                trinary
            };
            assert_eq!(trinary, want, "trinary {v}");
            assert!(!matches!(trinary, Reading::Graded(g) if !(1..=99).contains(&g)));
            let scale = interp(MapMode::Scale).read(grey(v));
            let nav2 = if occ > 0.65 {
                100
            } else if occ < 0.196 {
                0
            } else {
                ((occ - 0.196) / (0.65 - 0.196) * 100.0).round() as i32
            };
            let want = match nav2 {
                0 => Reading::Free,
                100 => Reading::Occupied,
                g => Reading::Graded(g as u8),
            };
            assert_eq!(scale, want, "scale {v}");
            let raw = interp(MapMode::Raw).read(grey(v));
            let want = match v {
                0..=19 => Reading::Free,
                66..=100 => Reading::Occupied,
                101.. => Reading::Unknown,
                _ => raw,
            };
            assert_eq!(raw, want, "raw {v}");
        }
    }

    #[test]
    fn grades_grow_with_occupancy_between_the_thresholds() {
        // 0.196·255 = 50: grey 204 is occupancy 0.2 (just inside), 90 is 0.647.
        let t = interp(MapMode::Trinary);
        assert_eq!(t.read(grey(204)), Reading::Graded(1));
        assert_eq!(t.read(grey(128)), Reading::Graded(67));
        assert_eq!(t.read(grey(90)), Reading::Graded(99));
        let r = interp(MapMode::Raw);
        assert_eq!(r.read(grey(20)), Reading::Graded(1));
        assert_eq!(r.read(grey(42)), Reading::Graded(49));
        assert_eq!(r.read(grey(65)), Reading::Graded(99));
    }

    #[test]
    fn alpha_as_nav2_reads_it() {
        let see_through = |colour: f64, alpha: f64| Pixel { colour, alpha: Some(alpha) };
        // Scale: any transparency is unknown, whatever the colour.
        let s = interp(MapMode::Scale);
        assert_eq!(s.read(see_through(0.0, 0.5)), Reading::Unknown);
        assert_eq!(s.read(see_through(1.0, 254.0 / 255.0)), Reading::Unknown);
        assert_eq!(s.read(see_through(0.0, 1.0)), Reading::Occupied);
        // Trinary averages alpha in: opaque white stays free, transparent white is in the band.
        let t = interp(MapMode::Trinary);
        assert_eq!(t.read(see_through(1.0, 1.0)), Reading::Free);
        assert_eq!(t.read(see_through(1.0, 0.0)), Reading::Unknown);
        assert_eq!(t.read(see_through(0.0, 0.0)), Reading::Occupied);
    }

    #[test]
    fn graded_masses_categorize_to_the_chosen_state_for_every_grade() {
        for g in 1..=99 {
            for ambiguous in [Ambiguous::Conflict, Ambiguous::Unknown] {
                let m = Reading::Graded(g).mass(ambiguous);
                m.validate().expect("a mass function");
                assert_eq!(m.categorize(), ambiguous.state(), "grade {g}");
                assert!((m.get(State::Occupied) - f64::from(g) / 200.0).abs() < 1e-12);
            }
        }
    }
}
