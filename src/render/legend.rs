//! Legends: a strip under a picture saying what each colour means, so that a
//! picture read on its own (in a report, a chat, a paper) needs no other text.

use super::font;
use super::palette::colour;
use crate::map::State;
use image::{Rgb, RgbImage};

/// One swatch of a legend.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// The colour shown.
    pub colour: [u8; 3],
    /// What it stands for.
    pub label: String,
}

impl Entry {
    /// A swatch of `colour` labelled `label`.
    pub fn new(colour: [u8; 3], label: impl Into<String>) -> Entry {
        Entry { colour, label: label.into() }
    }
}

/// The four states in the paper's colours (SEMANTICS §2.4).
pub fn states() -> Vec<Entry> {
    [
        (State::Empty, "empty"),
        (State::Occupied, "occupied"),
        (State::Unknown, "unknown (Θ)"),
        (State::Conflict, "conflict (∅)"),
    ]
    .into_iter()
    .map(|(s, label)| Entry::new(colour(s), label))
    .collect()
}

const SIZE: f32 = 13.0;
const PAD: u32 = 6;
const SWATCH: u32 = 12;
const BACKGROUND: Rgb<u8> = Rgb([245, 245, 245]);
const INK: Rgb<u8> = Rgb([20, 20, 20]);
/// The narrowest legend strip: a picture of a tiny map gets a wider strip (and is padded to it).
const MIN_WIDTH: u32 = 360;

/// `img` with a legend strip below it: the swatches left to right, wrapped to
/// the picture's width, then one line per note. A picture narrower than the
/// legend needs is padded on the right with the strip's background.
pub fn append(img: &RgbImage, entries: &[Entry], notes: &[&str]) -> RgbImage {
    let width = img.width().max(MIN_WIDTH);
    let line = font::line_height(SIZE).max(SWATCH) + PAD;
    // Lay the swatches out in rows first, so the strip's height is known.
    let mut rows: Vec<Vec<(u32, &Entry)>> = vec![Vec::new()];
    let mut x = PAD;
    for e in entries {
        let w = SWATCH + 4 + font::text_width(&e.label, SIZE) + 2 * PAD;
        if x + w > width && x > PAD {
            rows.push(Vec::new());
            x = PAD;
        }
        if let Some(row) = rows.last_mut() {
            row.push((x, e));
        }
        x += w;
    }
    let rows: Vec<_> = rows.into_iter().filter(|r| !r.is_empty()).collect();
    let notes: Vec<String> = notes.iter().flat_map(|n| wrap(n, width - 2 * PAD)).collect();
    let strip = PAD + line * (rows.len() + notes.len()) as u32;
    let mut out = RgbImage::from_pixel(width, img.height() + strip, BACKGROUND);
    image::imageops::replace(&mut out, img, 0, 0);
    let mut y = img.height() + PAD;
    for row in &rows {
        for &(x, e) in row {
            let top = y + (line - PAD - SWATCH) / 2;
            for dy in 0..SWATCH {
                for dx in 0..SWATCH {
                    let edge = dx == 0 || dy == 0 || dx + 1 == SWATCH || dy + 1 == SWATCH;
                    out.put_pixel(x + dx, top + dy, if edge { Rgb([90, 90, 90]) } else { Rgb(e.colour) });
                }
            }
            font::draw_text(&mut out, x + SWATCH + 4, y, &e.label, SIZE, INK);
        }
        y += line;
    }
    for note in &notes {
        font::draw_text(&mut out, PAD, y, note, SIZE, INK);
        y += line;
    }
    out
}

/// `text` broken into lines no wider than `width` pixels, at blanks.
fn wrap(text: &str, width: u32) -> Vec<String> {
    let mut lines = Vec::new();
    let mut current = String::new();
    for word in text.split_whitespace() {
        let candidate = if current.is_empty() { word.to_string() } else { format!("{current} {word}") };
        if font::text_width(&candidate, SIZE) > width && !current.is_empty() {
            lines.push(std::mem::replace(&mut current, word.to_string()));
        } else {
            current = candidate;
        }
    }
    if !current.is_empty() {
        lines.push(current);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_legend_keeps_the_picture_and_shows_every_swatch() {
        let img = RgbImage::from_pixel(40, 30, Rgb([1, 2, 3]));
        let out = append(&img, &states(), &["a note"]);
        assert_eq!(out.width(), MIN_WIDTH);
        assert!(out.height() > 30 + 2 * SWATCH);
        assert!((0..40).all(|x| (0..30).all(|y| out.get_pixel(x, y).0 == [1, 2, 3])), "the picture is unchanged");
        let long = "a note long enough to need more than one line in a legend strip of the narrowest width";
        assert!(append(&img, &[], &[long]).height() > append(&img, &[], &["short"]).height());
        assert!(wrap(long, 200).iter().all(|l| font::text_width(l, SIZE) <= 200));
        for e in states() {
            assert!(out.pixels().any(|p| p.0 == e.colour), "swatch of {}", e.label);
        }
    }
}
