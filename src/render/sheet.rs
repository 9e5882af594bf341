//! Picture sheets like the paper's Fig. 5: input | derived (one per method) |
//! ground truth, side by side, each panel labelled.

use super::font;
use crate::map::CategoricalMap;
use image::{Rgb, RgbImage};

const MARGIN: u32 = 8;
/// Label size in pixels.
const FONT_SIZE: f32 = 15.0;
const BACKGROUND: Rgb<u8> = Rgb([230, 230, 230]);
const FRAME: Rgb<u8> = Rgb([60, 60, 60]);
const INK: Rgb<u8> = Rgb([0, 0, 0]);

/// Draws `map` with its top-left at (x0, y0), `scale` pixels per cell, the
/// top row of the map (y = h−1) at the top.
fn draw_map(img: &mut RgbImage, x0: u32, y0: u32, map: &CategoricalMap, scale: u32) {
    for c in map.positions() {
        let px = x0 + c.x * scale;
        let py = y0 + (map.height() - 1 - c.y) * scale;
        let col = Rgb(super::palette::colour(*map.get(c)));
        for dy in 0..scale {
            for dx in 0..scale {
                img.put_pixel(px + dx, py + dy, col);
            }
        }
    }
}

/// A sheet with a title line and one labelled panel per map, left to right.
/// All maps are drawn at `scale` pixels per cell with a one-pixel frame.
pub fn sheet(title: &str, panels: &[(&str, &CategoricalMap)], scale: u32) -> RgbImage {
    let scale = scale.max(1);
    let line = font::line_height(FONT_SIZE) + MARGIN;
    let panel_w = |m: &CategoricalMap| {
        (m.width() * scale + 2).max(panels.iter().map(|(l, _)| font::text_width(l, FONT_SIZE)).max().unwrap_or(0))
    };
    let width = MARGIN
        + panels.iter().map(|(_, m)| panel_w(m) + MARGIN).sum::<u32>().max(font::text_width(title, FONT_SIZE) + MARGIN);
    let map_h = panels.iter().map(|(_, m)| m.height() * scale + 2).max().unwrap_or(0);
    let height = MARGIN + 2 * line + map_h + MARGIN;
    let mut img = RgbImage::from_pixel(width, height, BACKGROUND);
    font::draw_text(&mut img, MARGIN, MARGIN, title, FONT_SIZE, INK);
    let mut x = MARGIN;
    for (label, map) in panels {
        let w = panel_w(map);
        let label_x = x + (w - font::text_width(label, FONT_SIZE)) / 2;
        font::draw_text(&mut img, label_x, MARGIN + line, label, FONT_SIZE, INK);
        let top = MARGIN + 2 * line;
        let (fw, fh) = (map.width() * scale + 2, map.height() * scale + 2);
        let fx = x + (w - fw) / 2;
        for dx in 0..fw {
            img.put_pixel(fx + dx, top, FRAME);
            img.put_pixel(fx + dx, top + fh - 1, FRAME);
        }
        for dy in 0..fh {
            img.put_pixel(fx, top + dy, FRAME);
            img.put_pixel(fx + fw - 1, top + dy, FRAME);
        }
        draw_map(&mut img, fx + 1, top + 1, map, scale);
        x += w + MARGIN;
    }
    super::legend::append(&img, &super::legend::states(), &[])
}
