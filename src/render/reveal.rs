//! The error picture of `bench reveal`: on the cells the thinned map left
//! uncertain and the full map observes, whether a derivation got them right,
//! wrong or left them undecided; the seen cells it changed; the full map pale
//! behind, so the errors can be placed in the building.

use super::legend::Entry;
use crate::eval::reveal::{outcome, Outcome};
use crate::map::{CategoricalMap, Cell, MassMap, State};
use image::{Rgb, RgbImage};

const RIGHT: [u8; 3] = [0, 170, 0];
const WRONG: [u8; 3] = [230, 0, 0];
const UNDECIDED: [u8; 3] = [255, 170, 0];
const REVISED_RIGHT: [u8; 3] = [0, 190, 230];
const REVISED_WRONG: [u8; 3] = [190, 0, 200];
const PALE_EMPTY: [u8; 3] = [250, 250, 250];
const PALE_OCCUPIED: [u8; 3] = [120, 120, 120];
const PALE_UNKNOWN: [u8; 3] = [205, 205, 205];

fn pixel(thinned: &crate::map::Mass, derived: State, full: State) -> [u8; 3] {
    match outcome(thinned, derived, full) {
        Outcome::Right => RIGHT,
        Outcome::Wrong => WRONG,
        Outcome::Undecided => UNDECIDED,
        Outcome::Revised if derived == full => REVISED_RIGHT,
        Outcome::Revised => REVISED_WRONG,
        Outcome::Other => match full {
            State::Empty => PALE_EMPTY,
            State::Occupied => PALE_OCCUPIED,
            _ => PALE_UNKNOWN,
        },
    }
}

/// The error picture of `derived` (from `thinned`) against `full`, `scale` pixels per cell.
/// The three maps must share their size (callers score them first, which checks it).
pub fn error_image(thinned: &MassMap, derived: &CategoricalMap, full: &CategoricalMap, scale: u32) -> RgbImage {
    let scale = scale.max(1);
    let h = full.height();
    RgbImage::from_fn(full.width() * scale, h * scale, |px, py| {
        let c = Cell::new(px / scale, h - 1 - py / scale);
        Rgb(pixel(thinned.get(c), *derived.get(c), *full.get(c)))
    })
}

/// What the colours of [`error_image`] mean.
pub fn error_legend() -> Vec<Entry> {
    vec![
        Entry::new(RIGHT, "revealed, right"),
        Entry::new(WRONG, "revealed, wrong"),
        Entry::new(UNDECIDED, "revealed, undecided"),
        Entry::new(REVISED_RIGHT, "seen cell changed, full map agrees"),
        Entry::new(REVISED_WRONG, "seen cell changed, full map disagrees"),
        Entry::new(PALE_EMPTY, "not scored: full map e"),
        Entry::new(PALE_OCCUPIED, "full map o"),
        Entry::new(PALE_UNKNOWN, "full map uncertain"),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{Grid, Mass};

    #[test]
    fn each_outcome_has_its_colour() {
        let lean = Mass::new(0.0, 0.2, 0.0, 0.8);
        let seen = Mass::categorical(State::Occupied);
        let thinned = Grid::from_cells(4, 1, vec![lean, lean, lean, seen]).expect("shape");
        let derived =
            Grid::from_cells(4, 1, vec![State::Empty, State::Occupied, State::Unknown, State::Empty]).expect("shape");
        let full = Grid::from_cells(4, 1, vec![State::Empty; 4]).expect("shape");
        let img = error_image(&thinned, &derived, &full, 1);
        let got: Vec<[u8; 3]> = (0..4).map(|x| img.get_pixel(x, 0).0).collect();
        assert_eq!(got, [RIGHT, WRONG, UNDECIDED, REVISED_RIGHT]);
    }
}
