//! Text in pictures: DejaVu Sans (embedded, licence in `DejaVuSans.LICENSE`),
//! rasterized by `ab_glyph` with anti-aliasing, so labels and legends read as
//! real text at any size and in any case.

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use image::{Rgb, RgbImage};
use std::sync::OnceLock;

/// The font file, compiled in so that a picture never depends on the fonts a machine has.
pub(crate) const DEJAVU_SANS: &[u8] = include_bytes!("DejaVuSans.ttf");

/// The parsed font; `None` only if the embedded file were broken (then text is left out).
fn font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(DEJAVU_SANS).ok()).as_ref()
}

/// The height of a line of text of `size` pixels (ascent to descent), in whole pixels.
pub fn line_height(size: f32) -> u32 {
    font().map_or(0, |f| {
        let s = f.as_scaled(PxScale::from(size));
        (s.ascent() - s.descent()).ceil() as u32
    })
}

/// The size (line height, as every function here takes it) of text whose em is
/// `em` pixels, as SVG's `font-size` means it.
pub fn size_for_em(em: f32) -> f32 {
    font().map_or(em, |f| em * f.height_unscaled() / f.units_per_em().unwrap_or(f.height_unscaled()))
}

/// Width in pixels of `text` drawn at `size` pixels.
pub fn text_width(text: &str, size: f32) -> u32 {
    let Some(f) = font() else { return 0 };
    let s = f.as_scaled(PxScale::from(size));
    let mut width = 0.0f32;
    let mut previous = None;
    for ch in text.chars() {
        let id = s.glyph_id(ch);
        if let Some(p) = previous {
            width += s.kern(p, id);
        }
        width += s.h_advance(id);
        previous = Some(id);
    }
    width.ceil() as u32
}

/// Draws `text` at `size` pixels with the top of its line box at (x, y),
/// blending each glyph's coverage over the picture; pixels outside are skipped.
pub fn draw_text(img: &mut RgbImage, x: u32, y: u32, text: &str, size: f32, colour: Rgb<u8>) {
    coverage(text, size, |gx, gy, a| {
        let (px, py) = (i64::from(x) + gx, i64::from(y) + gy);
        if px < 0 || py < 0 || px >= i64::from(img.width()) || py >= i64::from(img.height()) {
            return;
        }
        let under = img.get_pixel_mut(px as u32, py as u32);
        for (u, c) in under.0.iter_mut().zip(colour.0) {
            *u = (f32::from(*u) * (1.0 - a) + f32::from(c) * a).round() as u8;
        }
    });
}

/// Calls `ink(x, y, coverage)` for every pixel `text` at `size` pixels covers,
/// relative to the top left of its line box, with coverage in [0, 1].
pub fn coverage(text: &str, size: f32, mut ink: impl FnMut(i64, i64, f32)) {
    let Some(f) = font() else { return };
    let scale = PxScale::from(size);
    let s = f.as_scaled(scale);
    let baseline = s.ascent();
    let mut caret = 0.0f32;
    let mut previous = None;
    for ch in text.chars() {
        let id = s.glyph_id(ch);
        if let Some(p) = previous {
            caret += s.kern(p, id);
        }
        let glyph = id.with_scale_and_position(scale, point(caret, baseline));
        caret += s.h_advance(id);
        previous = Some(id);
        let Some(outline) = f.outline_glyph(glyph) else { continue };
        let bounds = outline.px_bounds();
        outline.draw(|gx, gy, c| {
            ink(bounds.min.x as i64 + i64::from(gx), bounds.min.y as i64 + i64::from(gy), c.clamp(0.0, 1.0))
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_drawn_inside_its_measured_box() {
        let (w, h) = (text_width("Empty ∅ Θ", 14.0), line_height(14.0));
        assert!(w > 40 && h >= 14, "{w} × {h}");
        let mut img = RgbImage::from_pixel(w + 20, h + 20, Rgb([255, 255, 255]));
        draw_text(&mut img, 10, 10, "Empty ∅ Θ", 14.0, Rgb([0, 0, 0]));
        let inked: Vec<(u32, u32)> =
            img.enumerate_pixels().filter(|(_, _, p)| p.0 != [255, 255, 255]).map(|(x, y, _)| (x, y)).collect();
        assert!(inked.len() > 50, "glyphs drawn");
        assert!(inked.iter().all(|&(x, y)| (9..=11 + w).contains(&x) && (9..=11 + h).contains(&y)));
        // Lower case has its own glyphs: "e" and "E" differ.
        assert_ne!(text_width("eeee", 14.0), text_width("EEEE", 14.0));
    }
}
