//! The picture `explain --all` writes: which rule decided each changed cell.

use crate::explain::Decision;
use crate::map::{CategoricalMap, State};
use image::{Rgb, RgbImage};

/// A distinct colour per rule: a fixed palette of eight saturated colours
/// (from "tab10"), repeated after the eighth rule. None is red, pink or grey, so
/// a rule's cells never look like the pale state colours of unchanged cells.
pub fn rule_colour(i: usize) -> [u8; 3] {
    const PALETTE: [[u8; 3]; 8] = [
        [31, 119, 180],
        [44, 160, 44],
        [255, 127, 14],
        [148, 103, 189],
        [23, 190, 207],
        [140, 86, 75],
        [188, 189, 34],
        [0, 0, 128],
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
        img.put_pixel(c.x, h - 1 - c.y, Rgb(pale(*map.get(c))));
    }
    for d in decisions {
        let colour = d.rule.as_ref().and_then(|r| names.iter().position(|n| n == r)).map_or(UNDECIDED, rule_colour);
        img.put_pixel(d.cell.0, h - 1 - d.cell.1, Rgb(colour));
    }
    img
}

/// A changed cell no single rule decided.
const UNDECIDED: [u8; 3] = [0, 0, 0];

/// An unchanged cell: a pale version of its state's colour.
fn pale(s: State) -> [u8; 3] {
    match s {
        State::Empty => [255, 255, 255],
        State::Occupied => [150, 150, 150],
        State::Unknown => [215, 215, 215],
        State::Conflict => [255, 200, 200],
    }
}

/// The legend of [`decision_image`]: each rule's colour, then the unchanged states.
pub fn decision_legend(names: &[&str]) -> Vec<super::legend::Entry> {
    use super::legend::Entry;
    let mut entries: Vec<Entry> =
        names.iter().enumerate().map(|(i, n)| Entry::new(rule_colour(i), format!("rule {n}"))).collect();
    entries.push(Entry::new(UNDECIDED, "changed, no single rule"));
    for (s, label) in [
        (State::Empty, "unchanged empty"),
        (State::Occupied, "unchanged occupied"),
        (State::Unknown, "unchanged unknown"),
        (State::Conflict, "unchanged conflict"),
    ] {
        entries.push(Entry::new(pale(s), label));
    }
    entries
}
