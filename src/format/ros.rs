//! ROS map_server maps: a YAML file naming a greyscale image plus thresholds.
//!
//! Reading follows map_server's `trinary` mode: with v the pixel value and
//! maxval the image's maximum, p = (maxval − v)/maxval (p = v/maxval when
//! `negate`), and p > occupied_thresh → o, p < free_thresh → e, else Θ.
//! `scale` mode thresholds the same way; its in-between shades are Θ here,
//! since a categorical map has no grades. Resolution and origin are the
//! map's [`MapFrame`], read by [`super::read_frame`] and written back.

use super::error::{FormatError, YamlProblem};
use super::pgm::{self, Pgm};
use super::yaml::{self, Entry};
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
    /// A pixel whose occupancy p is above this is o (0 ≤ `free_thresh` ≤ this ≤ 1).
    pub occupied_thresh: f64,
    /// A pixel whose occupancy p is below this is e.
    pub free_thresh: f64,
    /// True: p = v/maxval instead of (maxval − v)/maxval, so white is occupied.
    pub negate: bool,
}

/// Reads the YAML at `path`, then its image, classified as map_server's `trinary` mode does;
/// [`super::read_frame`] reads the frame.
///
/// # Errors
/// Those of [`super::read_text`] and [`parse_yaml`] for the YAML; [`FormatError::Ros`] with
/// [`YamlProblem::UnsupportedImage`] for an image neither `.pgm` nor `.png`; the errors of [`pgm::read`] or
/// [`super::picture::read_rgb`] naming the image; [`FormatError::EmptyMap`] for an image without pixels.
pub fn read(path: &Path) -> Result<CategoricalMap, FormatError> {
    let text = super::read_text(path)?;
    let meta = parse_yaml(&text, path)?;
    let image = read_image(&meta.image, path)?;
    if image.width == 0 || image.height == 0 {
        return Err(FormatError::EmptyMap { path: meta.image });
    }
    Ok(classify(&image, &meta))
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

fn classify(image: &Pgm, meta: &MapYaml) -> CategoricalMap {
    let max = image.maxval as f64;
    let (w, h) = (image.width, image.height);
    let mut cells = Vec::with_capacity(w as usize * h as usize);
    for y in 0..h {
        let py = h - 1 - y;
        for px in 0..w {
            let v = image.get(px, py) as f64;
            let p = if meta.negate { v / max } else { (max - v) / max };
            cells.push(if p > meta.occupied_thresh {
                State::Occupied
            } else if p < meta.free_thresh {
                State::Empty
            } else {
                State::Unknown
            });
        }
    }
    Grid::from_cells(w, h, cells).unwrap_or_else(|| Grid::filled(w, h, State::Unknown))
}

fn read_image(image: &Path, yaml: &Path) -> Result<Pgm, FormatError> {
    let ext = image.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("pgm") => pgm::read(image),
        Some("png") => {
            let rgb = super::picture::read_rgb(image)?;
            // map_server averages the colour channels.
            let pixels = rgb.pixels().map(|p| (p[0] as u16 + p[1] as u16 + p[2] as u16) / 3).collect();
            Ok(Pgm { width: rgb.width(), height: rgb.height(), maxval: 255, pixels })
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
/// mode other than `trinary` and `scale`; [`FormatError::Ros`] for a missing required key ([`YamlProblem::MissingKey`])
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
    if let Some(mode) = entries.iter().find(|e| e.key == "mode") {
        if !matches!(mode.value.as_str(), "trinary" | "scale") {
            return Err(at(mode.line, YamlProblem::UnsupportedMode(mode.value.clone())));
        }
    }
    Ok(MapYaml { image: image_path, resolution, origin, occupied_thresh, free_thresh, negate })
}
