//! ROS map_server maps: a YAML file naming a greyscale image plus thresholds.
//!
//! Pixels are read as map_server (nav2's `map_io`) reads them in the YAML's
//! `mode` — `trinary`, `scale` or `raw`, alpha included ([`Interpretation::read`]) — and
//! map_server's values become states: −1 Θ, 0 e, 100 o. A cell observed between
//! the thresholds becomes ∅ by default ([`Ambiguous`]): a map with such cells
//! is read as a mass map that keeps their grade. Resolution and origin are the
//! map's [`MapFrame`], read by [`super::read_frame`] and written back.

mod occupancy;

pub use occupancy::{Ambiguous, Interpretation, MapMode, Pixel, Reading};

use super::error::{FormatError, YamlProblem};
use super::pgm;
use super::yaml::{self, Entry};
use super::AnyMap;
use crate::format::output::{bytes_writer, write_together};
use crate::map::{CategoricalMap, Grid, MapFrame, State};
use std::path::{Path, PathBuf};

/// map_saver's values: 0 occupied, 254 free, 205 unknown.
const OCCUPIED_VALUE: u8 = 0;
const FREE_VALUE: u8 = 254;
const UNKNOWN_VALUE: u8 = 205;
/// Written into new YAML files: map_saver's thresholds.
const DEFAULT_OCCUPIED_THRESH: f64 = 0.65;
const DEFAULT_FREE_THRESH: f64 = 0.196;

/// What a map YAML says about its image.
#[derive(Clone, Debug, PartialEq)]
pub struct MapYaml {
    /// The image file: the YAML's `image`, joined to the YAML's folder unless absolute.
    pub image: PathBuf,
    /// Metres per cell (> 0).
    pub resolution: f64,
    /// `[x, y, yaw]` in metres and radians: the world pose of the outer corner of cell (0, 0).
    pub origin: [f64; 3],
    /// `mode`, `occupied_thresh`, `free_thresh` and `negate`: how pixels read.
    pub interpretation: Interpretation,
}

/// Reads the YAML at `path`, then its image, pixel by pixel as map_server reads
/// it ([`Interpretation::read`]); observed cells between the thresholds take
/// `ambiguous`'s state. A map without such cells is categorical; a map with them
/// is a mass map keeping their grades ([`Reading::mass`]). [`super::read_frame`]
/// reads the frame.
///
/// # Errors
/// Those of [`super::read_text`] and [`parse_yaml`] for the YAML; [`FormatError::Ros`] with
/// [`YamlProblem::UnsupportedImage`] for an image neither `.pgm` nor `.png`; the errors of [`pgm::read`] or
/// [`super::picture::read_png`] naming the image; [`FormatError::EmptyMap`] for an image without pixels.
pub fn read(path: &Path, options: &super::ReadOptions) -> Result<AnyMap, FormatError> {
    let ambiguous = options.ambiguous;
    let text = super::read_text(path)?;
    let meta = parse_yaml(&text, path)?;
    let (w, h, readings) = read_image(&meta.image, path, &meta.interpretation, options)?;
    let empty = || FormatError::EmptyMap { path: meta.image.clone() };
    if w == 0 || h == 0 {
        return Err(empty());
    }
    Ok(if readings.iter().any(|r| matches!(r, Reading::Graded(_))) {
        AnyMap::Mass(Grid::from_cells(w, h, readings.iter().map(|r| r.mass(ambiguous)).collect()).ok_or_else(empty)?)
    } else {
        let cells = readings.iter().map(|r| r.state(ambiguous)).collect();
        AnyMap::Categorical(Grid::from_cells(w, h, cells).ok_or_else(empty)?)
    })
}

/// The image file written beside a map YAML: same name, `.pgm`.
pub fn image_path_for(yaml: &Path) -> PathBuf {
    yaml.with_extension("pgm")
}

/// Writes the PGM (P5) and then the YAML that names it, with the map's frame
/// (or [`MapFrame::DEFAULT`]). A conflict has no ROS value: such cells are
/// written as unknown, with a warning.
///
/// # Errors
/// [`FormatError::Write`] naming the image or the YAML, whichever cannot be written.
pub fn write(path: &Path, map: &CategoricalMap, frame: Option<&MapFrame>) -> Result<Vec<String>, FormatError> {
    let frame = frame.unwrap_or(&MapFrame::DEFAULT);
    let image_path = image_path_for(path);
    let (w, h) = (map.width(), map.height());
    let mut pixels = Vec::with_capacity(map.len());
    let mut conflicts = 0usize;
    for y in (0..h).rev() {
        for s in map.row(y) {
            pixels.push(match s {
                State::Occupied => OCCUPIED_VALUE,
                State::Empty => FREE_VALUE,
                State::Unknown => UNKNOWN_VALUE,
                State::Conflict => {
                    conflicts += 1;
                    UNKNOWN_VALUE
                }
            });
        }
    }
    let pgm = pgm::encode_p5(w, h, &pixels);
    let image_name = image_path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let (resolution, [x, y, yaw]) = (frame.resolution, frame.origin);
    // `{:?}` prints the shortest text that reads back as the same f64, always with a decimal point.
    let yaml = format!(
        "image: {image_name}\nmode: trinary\nresolution: {resolution:?}\norigin: [{x:?}, {y:?}, {yaw:?}]\nnegate: 0\noccupied_thresh: {DEFAULT_OCCUPIED_THRESH}\nfree_thresh: {DEFAULT_FREE_THRESH}\n"
    );
    // The image first: a reader following the YAML never finds an older image.
    write_together(vec![(&image_path, bytes_writer(&pgm)), (path, bytes_writer(yaml.as_bytes()))])
        .map_err(|(p, e)| FormatError::write(&p, e))?;
    let mut warnings = Vec::new();
    if conflicts > 0 {
        warnings.push(format!(
            "{conflicts} conflict cell(s) written as unknown to `{}`: ROS maps have no conflict value",
            image_path.display()
        ));
    }
    Ok(warnings)
}

/// Every cell's reading, bottom row first (the grid's order), from an image's
/// samples in its own depth: rows top-down, `channels` per pixel (1 grey,
/// 2 grey + alpha, 3 RGB, 4 RGBA), `maxval` the value of white and of opaque.
fn readings<T: Copy + Into<f64>>(
    samples: &[T],
    width: u32,
    channels: usize,
    maxval: f64,
    how: &Interpretation,
) -> Vec<Reading> {
    let colours = if channels >= 3 { 3 } else { 1 };
    let row_len = (width as usize * channels).max(1);
    let mut cells = Vec::with_capacity(samples.len() / channels);
    for row in samples.chunks_exact(row_len).rev() {
        for p in row.chunks_exact(channels) {
            // map_server averages in floating point, not in integers.
            let colour = p[..colours].iter().map(|&v| v.into()).sum::<f64>() / colours as f64 / maxval;
            let alpha = channels.is_multiple_of(2).then(|| p[channels - 1].into() / maxval);
            cells.push(how.read(Pixel { colour, alpha }));
        }
    }
    cells
}

/// The image's width, height and readings. PNGs are read in their own depth
/// (8-bit images stay 8-bit: a large colour map is not widened in memory).
fn read_image(
    image: &Path,
    yaml: &Path,
    how: &Interpretation,
    options: &super::ReadOptions,
) -> Result<(u32, u32, Vec<Reading>), FormatError> {
    use image::DynamicImage as D;
    let ext = image.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("pgm") => {
            let pgm = pgm::read(image)?;
            Ok((pgm.width, pgm.height, readings(&pgm.pixels, pgm.width, 1, f64::from(pgm.maxval), how)))
        }
        Some("png") => {
            let png = super::picture::read_png_with(image, options)?;
            let (w, h) = (png.width(), png.height());
            let r = match png {
                D::ImageLuma8(b) => readings(b.as_raw(), w, 1, 255.0, how),
                D::ImageLumaA8(b) => readings(b.as_raw(), w, 2, 255.0, how),
                D::ImageRgb8(b) => readings(b.as_raw(), w, 3, 255.0, how),
                D::ImageRgba8(b) => readings(b.as_raw(), w, 4, 255.0, how),
                D::ImageLuma16(b) => readings(b.as_raw(), w, 1, 65535.0, how),
                D::ImageLumaA16(b) => readings(b.as_raw(), w, 2, 65535.0, how),
                D::ImageRgb16(b) => readings(b.as_raw(), w, 3, 65535.0, how),
                D::ImageRgba16(b) => readings(b.as_raw(), w, 4, 65535.0, how),
                other => readings(other.into_rgba16().as_raw(), w, 4, 65535.0, how),
            };
            Ok((w, h, r))
        }
        _ => Err(FormatError::Ros {
            path: yaml.to_path_buf(),
            problem: YamlProblem::UnsupportedImage(image.display().to_string()),
        }),
    }
}

/// Reads and checks the keys map_server requires.
///
/// # Errors
/// [`FormatError::Yaml`] naming the line: not `key: value`, a duplicate key, a bad value (e.g. `resolution: fine`) or a
/// mode other than `trinary`, `scale` and `raw`; [`FormatError::Ros`] for a missing required key ([`YamlProblem::MissingKey`])
/// or thresholds out of order ([`YamlProblem::BadThresholds`]).
pub fn parse_yaml(text: &str, path: &Path) -> Result<MapYaml, FormatError> {
    let at = |line: usize, problem: YamlProblem| FormatError::Yaml { path: path.to_path_buf(), line, problem };
    let entries = yaml::parse(text).map_err(|(line, p)| at(line, p))?;
    let find = |key: &'static str| -> Result<&Entry, FormatError> {
        entries
            .iter()
            .find(|e| e.key == key)
            .ok_or(FormatError::Ros { path: path.to_path_buf(), problem: YamlProblem::MissingKey(key) })
    };
    let bad = |e: &Entry, key: &'static str, expected: &'static str| {
        at(e.line, YamlProblem::BadValue { key, value: e.value.clone(), expected })
    };
    let number = |key: &'static str| -> Result<f64, FormatError> {
        let e = find(key)?;
        e.value.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| bad(e, key, "a number"))
    };

    let image = find("image")?;
    if image.value.is_empty() {
        return Err(bad(image, "image", "a file name"));
    }
    let image_path = Path::new(&image.value);
    let image_path = if image_path.is_absolute() {
        image_path.to_path_buf()
    } else {
        path.parent().unwrap_or(Path::new("")).join(image_path)
    };
    let resolution = number("resolution")?;
    if resolution <= 0.0 {
        return Err(bad(find("resolution")?, "resolution", "a positive number"));
    }
    let origin_entry = find("origin")?;
    let origin = yaml::parse_list(&origin_entry.value)
        .and_then(|v| <[f64; 3]>::try_from(v).ok())
        .filter(|v| v.iter().all(|x| x.is_finite()))
        .ok_or_else(|| bad(origin_entry, "origin", "a list `[x, y, yaw]`"))?;
    let occupied_thresh = number("occupied_thresh")?;
    let free_thresh = number("free_thresh")?;
    if !(0.0 <= free_thresh && free_thresh <= occupied_thresh && occupied_thresh <= 1.0) {
        return Err(FormatError::Ros {
            path: path.to_path_buf(),
            problem: YamlProblem::BadThresholds { free: free_thresh, occupied: occupied_thresh },
        });
    }
    let negate_entry = find("negate")?;
    let negate = yaml::parse_bool(&negate_entry.value).ok_or_else(|| bad(negate_entry, "negate", "0 or 1"))?;
    let mode = match entries.iter().find(|e| e.key == "mode") {
        None => MapMode::Trinary,
        Some(e) => MapMode::parse(&e.value).ok_or_else(|| at(e.line, YamlProblem::UnsupportedMode(e.value.clone())))?,
    };
    let interpretation = Interpretation { mode, occupied_thresh, free_thresh, negate };
    Ok(MapYaml { image: image_path, resolution, origin, interpretation })
}
