//! Command-line options of the laser sensor model and of the scan fusion, shared by
//! `map-log` and `simulate`.

use gridlore::mapping::{FusionOptions, SensorModel};

#[derive(clap::Args, Clone, Debug)]
pub struct SensorArgs {
    /// Mass on "occupied" one scan puts on the cells around a hit.
    #[arg(long, default_value_t = SensorModel::default().occupied_mass)]
    sensor_occupied: f64,
    /// Mass on "empty" one scan puts on the cells a beam crosses before its hit.
    #[arg(long, default_value_t = SensorModel::default().free_mass)]
    sensor_free: f64,
    /// Length (m) of the beam segment around the hit whose cells count as hit.
    #[arg(long, default_value_t = SensorModel::default().hit_thickness)]
    sensor_hit_thickness: f64,
    /// Readings shorter than this (m) are ignored.
    #[arg(long, default_value_t = SensorModel::default().min_range)]
    sensor_min_range: f64,
    /// Returns beyond this range (m) mark no obstacle (treated as no return).
    #[arg(long, default_value_t = SensorModel::default().max_range)]
    sensor_max_range: f64,
    /// Readings at or beyond this range (m) mean "no return".
    #[arg(long, default_value_t = SensorModel::default().no_return_range)]
    sensor_no_return: f64,
    /// How far (m) a reading without return counts as free space.
    #[arg(long, default_value_t = SensorModel::default().free_cutoff)]
    sensor_free_cutoff: f64,
    /// α of the discounting of each scan's masses (0 = full trust).
    #[arg(long, default_value_t = FusionOptions::default().scan_discount)]
    scan_discount: f64,
    /// Discount of a cell's accumulated mass before each scan that sees it (0 = none).
    #[arg(long, default_value_t = FusionOptions::default().forgetting)]
    forgetting: f64,
}

/// A fusion option outside [0, 1).
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("`--{name}` must lie in [0, 1), not {value}")]
#[diagnostic(code(gridlore::cli::bad_discount))]
pub struct BadDiscount {
    name: &'static str,
    value: f64,
}

impl SensorArgs {
    /// The checked sensor model and fusion options.
    pub fn model(&self) -> miette::Result<(SensorModel, FusionOptions)> {
        let model = SensorModel {
            occupied_mass: self.sensor_occupied,
            free_mass: self.sensor_free,
            hit_thickness: self.sensor_hit_thickness,
            min_range: self.sensor_min_range,
            max_range: self.sensor_max_range,
            no_return_range: self.sensor_no_return,
            free_cutoff: self.sensor_free_cutoff,
        };
        model.validate()?;
        for (name, value) in [("scan-discount", self.scan_discount), ("forgetting", self.forgetting)] {
            if !(0.0..1.0).contains(&value) {
                return Err(BadDiscount { name, value }.into());
            }
        }
        Ok((model, FusionOptions { scan_discount: self.scan_discount, forgetting: self.forgetting }))
    }
}

/// A bar over the scans on stderr, drawn only when stderr is a terminal.
pub fn scan_progress(total: usize, message: &str) -> indicatif::ProgressBar {
    super::progress::bar(total as u64, "{msg} {wide_bar} {pos}/{len} scans").with_message(message.to_string())
}

/// "o 5.0 %, e 57.0 %, unknown 28.0 %, conflict 10.0 %".
pub fn fractions_line(f: &gridlore::map::Fractions) -> String {
    format!(
        "o {:.1} %, e {:.1} %, unknown {:.1} %, conflict {:.1} %",
        100.0 * f.occupied,
        100.0 * f.empty,
        100.0 * f.unknown,
        100.0 * f.conflict
    )
}
