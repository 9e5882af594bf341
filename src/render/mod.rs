//! Pictures of maps for people: categorical maps in the paper's colours,
//! mass maps with every cell's four masses visible. The top row of a picture
//! is y = h−1, as in the paper's figures.

pub mod decisions;
pub mod font;
pub mod palette;
pub mod plot;
pub mod sheet;

use crate::map::{CategoricalMap, Cell, Mass, MassMap, State};
use image::{Rgb, RgbImage};
use palette::colour;

/// The background of the mass bars: a blue that none of the four state colours is.
const BAR_BACKGROUND: [u8; 3] = [70, 120, 210];
/// Quadrant order in a cell (top-left, top-right, bottom-left, bottom-right),
/// as in the legend of the paper's Fig. 1: e and o above, Θ and ∅ below.
const QUADRANTS: [State; 4] = [State::Empty, State::Occupied, State::Unknown, State::Conflict];

/// A categorical map, each cell a `scale` × `scale` square (scale 0 counts as 1).
pub fn categorical_image(map: &CategoricalMap, scale: u32) -> RgbImage {
    let scale = scale.max(1);
    let h = map.height();
    RgbImage::from_fn(map.width() * scale, h * scale, |px, py| {
        let cell = Cell::new(px / scale, h - 1 - py / scale);
        Rgb(colour(*map.get(cell)))
    })
}

/// A mass map. Below scale 4 each cell is the mass-weighted blend of the state
/// colours (white·m(e) + black·m(o) + grey·m(Θ) + red·m(∅)). From scale 4 on,
/// each cell is split into four quadrants, one per state, each holding a bar in
/// the state's colour whose height is the state's mass, on a blue background.
pub fn mass_image(map: &MassMap, scale: u32) -> RgbImage {
    let scale = scale.max(1);
    let h = map.height();
    RgbImage::from_fn(map.width() * scale, h * scale, |px, py| {
        let m = map.get(Cell::new(px / scale, h - 1 - py / scale));
        if scale < 4 {
            Rgb(blend(m))
        } else {
            Rgb(quadrant_pixel(m, px % scale, py % scale, scale))
        }
    })
}

/// The mass-weighted mix of the four state colours.
pub fn blend(m: &Mass) -> [u8; 3] {
    let mut rgb = [0.0f64; 3];
    for s in State::ALL {
        let weight = m.get(s).clamp(0.0, 1.0);
        for (c, v) in rgb.iter_mut().zip(colour(s)) {
            *c += weight * v as f64;
        }
    }
    rgb.map(|c| c.round().clamp(0.0, 255.0) as u8)
}

/// The pixel at (dx, dy) inside a cell drawn as four mass bars.
fn quadrant_pixel(m: &Mass, dx: u32, dy: u32, scale: u32) -> [u8; 3] {
    let half = scale / 2;
    let (qx, ox) = if dx < half { (0, dx) } else { (1, dx - half) };
    let (qy, oy) = if dy < half { (0, dy) } else { (1, dy - half) };
    let size = if qx == 0 { half } else { scale - half };
    let tall = if qy == 0 { half } else { scale - half };
    // A one-pixel gap at the right and bottom edge of each cell keeps cells apart.
    if (qx == 1 && ox + 1 == size) || (qy == 1 && oy + 1 == tall) {
        return [40, 40, 40];
    }
    let state = QUADRANTS[qy * 2 + qx];
    let bar = (m.get(state).clamp(0.0, 1.0) * tall as f64).round() as u32;
    // The bar grows from the bottom of its quadrant.
    if oy >= tall - bar {
        colour(state)
    } else {
        BAR_BACKGROUND
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Grid;

    #[test]
    fn top_row_of_picture_is_top_row_of_map() {
        let map = Grid::from_cells(1, 2, vec![State::Empty, State::Occupied]).expect("shape");
        let img = categorical_image(&map, 2);
        assert_eq!(img.dimensions(), (2, 4));
        assert_eq!(img.get_pixel(0, 0).0, [0, 0, 0]);
        assert_eq!(img.get_pixel(1, 3).0, [255, 255, 255]);
    }

    #[test]
    fn blend_weights_colours_by_mass() {
        assert_eq!(blend(&Mass::new(0.0, 1.0, 0.0, 0.0)), [255, 255, 255]);
        assert_eq!(blend(&Mass::new(0.5, 0.0, 0.5, 0.0)), [128, 0, 0]);
        assert_eq!(blend(&Mass::VACUOUS), [128, 128, 128]);
    }
}
