//! Pictures of maps for people: categorical maps in the paper's colours,
//! mass maps with every cell's four masses visible. The top row of a picture
//! is y = h−1, as in the paper's figures.

pub mod decisions;
pub mod font;
pub mod legend;
pub mod palette;
pub mod plot;
pub mod reveal;
pub mod sheet;

use crate::map::{CategoricalMap, Cell, Mass, MassMap, State};
use image::{Rgb, RgbImage};
use palette::colour;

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

/// A mass map. Each cell is the mass-weighted blend of the state colours
/// (white·m(e) + black·m(o) + grey·m(Θ) + red·m(∅)); from scale 4 on, the
/// cell is split into four quadrants (e, o above; Θ, ∅ below, as in the paper's
/// Fig. 1), each holding a bar in its state's colour whose height is the mass,
/// drawn over the blend, so any mass of 5 % or more shows at least one pixel.
/// From scale 8 on, a dark line at the right and bottom keeps cells apart.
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

/// What a [`mass_image`] at `scale` shows, for its legend.
pub fn mass_notes(scale: u32) -> Vec<&'static str> {
    if scale < 4 {
        vec!["each cell: the mass-weighted blend of the four colours (scale 4 and up shows each mass)"]
    } else {
        vec!["each cell: four bars over the blend of the colours, m(e) and m(o) above, m(Θ) and m(∅) below; a bar's height is its mass"]
    }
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
    if scale >= 8 && ((qx == 1 && ox + 1 == size) || (qy == 1 && oy + 1 == tall)) {
        return [40, 40, 40];
    }
    // The separator takes the last row of the lower quadrants.
    let room = if scale >= 8 && qy == 1 { tall - 1 } else { tall };
    let state = QUADRANTS[qy * 2 + qx];
    let mass = m.get(state).clamp(0.0, 1.0);
    let mut bar = (mass * room as f64).round() as u32;
    if mass >= 0.05 {
        bar = bar.max(1);
    }
    // The bar grows from the bottom of its room.
    if oy < room && oy >= room - bar {
        colour(state)
    } else {
        blend(m)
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
    fn every_mass_of_five_percent_shows_at_every_scale_from_four() {
        // The case: m(∅) = 0.7 vanished under the cell separator at scale 4.
        for scale in 4..=12 {
            for (i, s) in QUADRANTS.iter().enumerate() {
                for share in [0.05, 0.3, 0.7, 1.0] {
                    let mut v = [0.0; 4];
                    v[s.mask() as usize] = share;
                    let other = QUADRANTS[(i + 1) % 4];
                    v[other.mask() as usize] = 1.0 - share;
                    let map = Grid::from_cells(1, 1, vec![Mass(v)]).expect("shape");
                    let img = mass_image(&map, scale);
                    let (qx, qy) = ((i % 2) as u32, (i / 2) as u32);
                    let half = scale / 2;
                    let (x0, y0) = (qx * half, qy * half);
                    let (x1, y1) = (if qx == 0 { half } else { scale }, if qy == 0 { half } else { scale });
                    let shown = (x0..x1).any(|x| (y0..y1).any(|y| img.get_pixel(x, y).0 == colour(*s)));
                    // A colour equal to the blend shows nothing; the paper's grey Θ over a grey
                    // blend is the one case, and there the cell's colour is Θ's itself.
                    let blended = blend(&Mass(v)) == colour(*s);
                    assert!(shown || blended, "{s:?} at {share} on scale {scale}");
                }
            }
        }
    }

    #[test]
    fn blend_weights_colours_by_mass() {
        assert_eq!(blend(&Mass::new(0.0, 1.0, 0.0, 0.0)), [255, 255, 255]);
        assert_eq!(blend(&Mass::new(0.5, 0.0, 0.5, 0.0)), [128, 0, 0]);
        assert_eq!(blend(&Mass::VACUOUS), [128, 128, 128]);
    }
}
