//! Categorical maps as PNG pictures in the paper's colours, one pixel per
//! cell, top row of the picture = y = h−1.

use super::error::FormatError;
use crate::map::{CategoricalMap, Cell, Grid, State};
use crate::output::write_atomically;
use image::{ImageFormat, Rgb, RgbImage};
use std::path::Path;

/// The paper's colour of a state: black o, white e, grey Θ, red ∅.
pub const fn colour(s: State) -> [u8; 3] {
    match s {
        State::Empty => [255, 255, 255],
        State::Occupied => [0, 0, 0],
        State::Unknown => [128, 128, 128],
        State::Conflict => [255, 0, 0],
    }
}

/// The state of a paper colour, if it is one.
pub fn state_of_colour(rgb: [u8; 3]) -> Option<State> {
    State::ALL.into_iter().find(|s| colour(*s) == rgb)
}

pub fn read(path: &Path) -> Result<CategoricalMap, FormatError> {
    let bytes = super::read_bytes(path)?;
    let img = image::load_from_memory_with_format(&bytes, ImageFormat::Png)
        .map_err(|error| FormatError::Png {
            path: path.to_path_buf(),
            error,
        })?
        .to_rgb8();
    let (w, h) = img.dimensions();
    if w == 0 || h == 0 {
        return Err(FormatError::EmptyMap {
            path: path.to_path_buf(),
        });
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
    Grid::from_cells(w, h, cells).ok_or(FormatError::EmptyMap {
        path: path.to_path_buf(),
    })
}

/// The picture of a map, one pixel per cell.
pub fn to_image(map: &CategoricalMap) -> RgbImage {
    let h = map.height();
    RgbImage::from_fn(map.width(), h, |px, py| {
        Rgb(colour(*map.get(Cell::new(px, h - 1 - py))))
    })
}

pub fn write(path: &Path, map: &CategoricalMap) -> Result<(), FormatError> {
    write_png(path, &to_image(map))
}

/// Writes any RGB picture as PNG, atomically.
pub fn write_png(path: &Path, img: &RgbImage) -> Result<(), FormatError> {
    write_atomically(path, |w| {
        img.write_to(w, ImageFormat::Png)
            .map_err(std::io::Error::other)
    })
    .map_err(|e| FormatError::write(path, e))
}
