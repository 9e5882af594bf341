//! The picture `explain --all` writes: which rule decided each changed cell.

use crate::explain::Decision;
use crate::map::{CategoricalMap, State};
use image::{Rgb, RgbImage};

/// A distinct colour per rule: a fixed palette of eight (the "tab10"
/// qualitative colours without grey and olive), repeated after the eighth rule.
pub fn rule_colour(i: usize) -> [u8; 3] {
    const PALETTE: [[u8; 3]; 8] = [
        [31, 119, 180],
        [44, 160, 44],
        [214, 39, 40],
        [255, 127, 14],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [23, 190, 207],
    ];
    PALETTE[i % PALETTE.len()]
}

/// Changed cells in their deciding rule's colour (rule `i` of `names` gets
/// [`rule_colour`]`(i)`, black when no single rule decided); unchanged cells
/// in pale versions of the paper's colours. One pixel per cell, top row y = h−1.
pub fn decision_image(map: &CategoricalMap, decisions: &[Decision], names: &[&str]) -> RgbImage {
    let (w, h) = (map.width(), map.height());
    let mut img = RgbImage::new(w, h);
    for c in map.positions() {
        let pale = match map.get(c) {
            State::Empty => [255, 255, 255],
            State::Occupied => [150, 150, 150],
            State::Unknown => [215, 215, 215],
            State::Conflict => [255, 200, 200],
        };
        img.put_pixel(c.x, h - 1 - c.y, Rgb(pale));
    }
    for d in decisions {
        let colour = d.rule.as_ref().and_then(|r| names.iter().position(|n| n == r)).map_or([0, 0, 0], rule_colour);
        img.put_pixel(d.cell.0, h - 1 - d.cell.1, Rgb(colour));
    }
    img
}
