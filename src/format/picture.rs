//! Categorical maps as PNG pictures in the paper's colours, one pixel per
//! cell, top row of the picture = y = h−1.

use super::error::FormatError;
use super::ReadOptions;
use crate::format::output::write_atomically;
use crate::map::{CategoricalMap, Cell, Grid};
use crate::render::palette::state_of_colour;
use image::{ImageFormat, RgbImage};
use std::path::Path;

/// Pixels a picture map may have: 2³² (65536², 32 GiB of 16-bit RGBA while decoding).
pub const MAX_PICTURE_CELLS: u64 = 1 << 32;

/// A categorical map from a picture in the paper's colours.
///
/// # Errors
/// Those of [`read_rgb`]; [`FormatError::EmptyMap`] for a picture without pixels; [`FormatError::UnknownColour`] naming
/// the first pixel (and its cell) in no map colour.
pub fn read(path: &Path) -> Result<CategoricalMap, FormatError> {
    read_with(path, &ReadOptions::default())
}

/// [`read`] within the limits of `options` (checked on the picture's header, before decoding).
///
/// # Errors
/// Those of [`read`] and [`read_png_with`].
pub fn read_with(path: &Path, options: &ReadOptions) -> Result<CategoricalMap, FormatError> {
    let img = read_png_with(path, options)?.to_rgb8();
    let (w, h) = img.dimensions();
    if w == 0 || h == 0 {
        return Err(FormatError::EmptyMap { path: path.to_path_buf() });
    }
    let mut cells = Vec::with_capacity(w as usize * h as usize);
    for y in 0..h {
        let py = h - 1 - y;
        for px in 0..w {
            let rgb = img.get_pixel(px, py).0;
            match state_of_colour(rgb) {
                Some(s) => cells.push(s),
                None => {
                    return Err(FormatError::UnknownColour {
                        path: path.to_path_buf(),
                        px,
                        py,
                        cell: Cell::new(px, y),
                        rgb,
                    })
                }
            }
        }
    }
    Grid::from_cells(w, h, cells).ok_or(FormatError::EmptyMap { path: path.to_path_buf() })
}

/// Writes `map` atomically as an 8-bit RGB PNG, one pixel per cell in the paper's colours (SEMANTICS §2.4).
///
/// # Errors
/// [`FormatError::Write`] when the PNG cannot be encoded or written.
pub fn write(path: &Path, map: &CategoricalMap) -> Result<(), FormatError> {
    write_png(path, &crate::render::categorical_image(map, 1))
}

/// Any PNG file as 8-bit RGB pixels, an alpha channel dropped.
///
/// # Errors
/// Those of [`read_png`].
pub fn read_rgb(path: &Path) -> Result<RgbImage, FormatError> {
    Ok(read_png(path)?.to_rgb8())
}

/// Any PNG file as decoded, in its own colour type and depth (a ROS map's image keeps its alpha).
///
/// # Errors
/// [`FormatError::NotFound`], [`FormatError::IsDirectory`] or [`FormatError::Read`] for the file; [`FormatError::Png`]
/// when it does not decode as PNG; [`FormatError::TooLarge`] above [`MAX_PICTURE_CELLS`] pixels.
pub fn read_png(path: &Path) -> Result<image::DynamicImage, FormatError> {
    read_png_with(path, &ReadOptions::default())
}

/// [`read_png`] within the limits of `options`, checked on the header before any pixel is decoded (a 4.7 KB PNG may
/// claim 60000 × 60000 16-bit RGBA pixels, 28.8 GB).
///
/// # Errors
/// Those of [`read_png`]; [`FormatError::TooManyCells`] above `options.max_cells`, [`FormatError::DecodeTooLarge`]
/// when decoding would allocate more than `options.max_decode_bytes`.
pub fn read_png_with(path: &Path, options: &ReadOptions) -> Result<image::DynamicImage, FormatError> {
    let bytes = super::read_bytes(path)?;
    let png = |error| FormatError::Png { path: path.to_path_buf(), error };
    let (w, h, need) = {
        use image::ImageDecoder;
        let decoder = image::codecs::png::PngDecoder::new(std::io::Cursor::new(&bytes)).map_err(png)?;
        let (w, h) = decoder.dimensions();
        (w, h, decoder.total_bytes())
    };
    let cells = u64::from(w) * u64::from(h);
    if cells > MAX_PICTURE_CELLS {
        return Err(FormatError::TooLarge { path: path.to_path_buf(), width: w.into(), height: h.into() });
    }
    if let Some(limit) = options.max_cells.filter(|&limit| cells > limit) {
        return Err(FormatError::TooManyCells { path: path.to_path_buf(), width: w, height: h, limit });
    }
    if let Some(limit) = options.max_decode_bytes.filter(|&limit| need > limit) {
        return Err(FormatError::DecodeTooLarge { path: path.to_path_buf(), width: w, height: h, need, limit });
    }
    // The image crate refuses by default to allocate more than 512 MB, which a
    // 13000² map already needs: allow what the picture's own size needs (the
    // header's pixels at its colour type and depth), and a little for the decoder.
    let mut reader = image::ImageReader::with_format(std::io::Cursor::new(&bytes), ImageFormat::Png);
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(need + (1 << 20));
    limits.max_image_width = Some(w);
    limits.max_image_height = Some(h);
    reader.limits(limits);
    reader.decode().map_err(png)
}

/// Writes any RGB picture as PNG, atomically.
///
/// # Errors
/// [`FormatError::Write`] when the PNG cannot be encoded or written.
pub fn write_png(path: &Path, img: &RgbImage) -> Result<(), FormatError> {
    write_atomically(path, |w| img.write_to(w, ImageFormat::Png).map_err(std::io::Error::other))
        .map_err(|e| FormatError::write(path, e))
}
