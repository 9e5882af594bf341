//! Line plots of quality criteria against the uncertainty level, one line per
//! (method, criterion), drawn with `plotters` once for both outputs: SVG for
//! documents and PNG for viewers and reports.

mod raster;

use image::RgbImage;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::sync::Once;

/// One line of the plot.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The method's label (`BL`, `BK`); each method has its own colour.
    pub method: String,
    /// `ACC` or `CorD` (any name; the first criterion is drawn solid, the
    /// others dashed).
    pub criterion: String,
    /// (uncertainty level, value), both fractions in [0, 1]; undefined points left out.
    pub points: Vec<(f64, f64)>,
    /// The spread of each point, (lowest, highest) — e.g. over seeds — drawn as an
    /// error bar; empty for none, else one per point.
    pub spread: Vec<(f64, f64)>,
}

/// A plot that could not be drawn (only a broken embedded font can cause it).
#[derive(Debug, thiserror::Error)]
#[error("cannot draw the plot: {0}")]
pub struct PlotError(String);

const WIDTH: u32 = 720;
const HEIGHT: u32 = 440;
const LEGEND_WIDTH: u32 = 170;
const NOTE_HEIGHT: u32 = 18;
const FONT: &str = "sans-serif";
const PALETTE: [RGBColor; 6] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x8c, 0x56, 0x4b),
];

/// The plot as SVG text.
pub fn svg(title: &str, series: &[Series], notes: &[&str]) -> Result<String, PlotError> {
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size(notes)).into_drawing_area();
        draw(&root, title, series, notes)?;
        root.present().map_err(|e| PlotError(e.to_string()))?;
    }
    Ok(text)
}

/// The same plot as an RGB picture.
pub fn png(title: &str, series: &[Series], notes: &[&str]) -> Result<RgbImage, PlotError> {
    let (w, h) = size(notes);
    let mut pixels = vec![255u8; w as usize * h as usize * 3];
    {
        let root = raster::Raster(BitMapBackend::with_buffer(&mut pixels, (w, h))).into_drawing_area();
        draw(&root, title, series, notes)?;
        root.present().map_err(|e| PlotError(e.to_string()))?;
    }
    RgbImage::from_raw(w, h, pixels).ok_or_else(|| PlotError("picture buffer of the wrong size".into()))
}

fn size(notes: &[&str]) -> (u32, u32) {
    (WIDTH, HEIGHT + NOTE_HEIGHT * notes.len() as u32)
}

/// The x axis: the levels widened to whole 5 % steps with at least 2.5 points
/// of margin; the y axis: values and spreads widened to whole tens of percent,
/// at least 20 points tall. Both in percent.
fn ranges(series: &[Series]) -> ((f64, f64), (f64, f64)) {
    let bounds = |values: &mut dyn Iterator<Item = f64>| {
        values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
    };
    let (lo, hi) = bounds(&mut series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let x = if lo.is_finite() {
        let lo = ((lo - 0.025) * 20.0).floor().max(0.0);
        let hi = ((hi + 0.025) * 20.0).ceil().clamp(lo + 1.0, 20.0);
        (lo * 5.0, hi * 5.0)
    } else {
        (0.0, 30.0)
    };
    let (lo, hi) = bounds(
        &mut series.iter().flat_map(|s| s.points.iter().map(|p| p.1).chain(s.spread.iter().flat_map(|b| [b.0, b.1]))),
    );
    let y = if lo.is_finite() {
        let lo = ((lo - 0.02) * 10.0).floor().clamp(0.0, 9.0);
        let hi = ((hi + 0.02) * 10.0).ceil().clamp(lo + 1.0, 10.0);
        let lo = lo.min(hi - 2.0).max(0.0);
        (lo * 10.0, hi * 10.0)
    } else {
        (0.0, 100.0)
    };
    (x, y)
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // For the SVG's text layout. The embedded font parses (a unit test draws with
        // it), so this cannot fail.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, crate::render::font::DEJAVU_SANS);
    });
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    series: &[Series],
    notes: &[&str],
) -> Result<(), PlotError> {
    register_font();
    let fail = |e: DrawingAreaErrorKind<DB::ErrorType>| PlotError(e.to_string());
    root.fill(&WHITE).map_err(fail)?;
    let (main, notes_area) = root.split_vertically(HEIGHT);
    let (plot_area, legend_area) = main.split_horizontally(WIDTH - LEGEND_WIDTH);
    let ((x0, x1), (y0, y1)) = ranges(series);

    let mut chart = ChartBuilder::on(&plot_area)
        .caption(title, (FONT, 15))
        .margin(12)
        .x_label_area_size(46)
        .y_label_area_size(54)
        // A hair past the top so that the last step is a tick too.
        .build_cartesian_2d((x0..x1 + 1e-9).step(5.0), (y0..y1 + 1e-9).step(10.0))
        .map_err(fail)?;
    let percent = |v: &f64| format!("{v:.0}%");
    chart
        .configure_mesh()
        .disable_x_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(0xe0, 0xe0, 0xe0))
        .x_label_formatter(&percent)
        .y_label_formatter(&percent)
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 12))
        .x_desc("uncertain cells in the input (requested level)")
        .y_desc("criterion")
        .draw()
        .map_err(fail)?;

    let methods = distinct(series.iter().map(|s| s.method.as_str()));
    let criteria = distinct(series.iter().map(|s| s.criterion.as_str()));
    for (i, line) in series.iter().enumerate() {
        let colour = PALETTE[position(&methods, &line.method) % PALETTE.len()];
        let solid = position(&criteria, &line.criterion) == 0;
        let stroke = colour.stroke_width(2);
        let points: Vec<(f64, f64)> = line.points.iter().map(|&(x, y)| (x * 100.0, y * 100.0)).collect();
        if solid {
            chart.draw_series(LineSeries::new(points.clone(), stroke)).map_err(fail)?;
        } else {
            chart.draw_series(DashedLineSeries::new(points.clone(), 6, 4, stroke)).map_err(fail)?;
        }
        let bars = points
            .iter()
            .zip(&line.spread)
            .map(|(&(x, y), &(a, b))| ErrorBar::new_vertical(x, a * 100.0, y, b * 100.0, colour.stroke_width(1), 8));
        chart.draw_series(bars).map_err(fail)?;
        if solid {
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled()))).map_err(fail)?;
        } else {
            let square = |p| EmptyElement::at(p) + Rectangle::new([(-4, -4), (4, 4)], WHITE.filled());
            chart.draw_series(points.iter().map(|&p| square(p))).map_err(fail)?;
            let outline = |p| EmptyElement::at(p) + Rectangle::new([(-4, -4), (4, 4)], stroke);
            chart.draw_series(points.iter().map(|&p| outline(p))).map_err(fail)?;
        }

        // The legend entry, beside the plot.
        let y = 52 + 20 * i as i32;
        let sample = [(4, y), (34, y)];
        if solid {
            legend_area.draw(&PathElement::new(sample, stroke)).map_err(fail)?;
        } else {
            legend_area.draw(&DashedPathElement::new(sample, 6, 4, stroke)).map_err(fail)?;
        }
        let label = format!("{} {}", line.method, line.criterion);
        let style = TextStyle::from((FONT, 12)).pos(Pos::new(HPos::Left, VPos::Center));
        legend_area.draw(&Text::new(label, (42, y), style)).map_err(fail)?;
    }
    for (k, note) in notes.iter().enumerate() {
        let at = (66, NOTE_HEIGHT as i32 * k as i32);
        notes_area.draw(&Text::new(note.to_string(), at, (FONT, 11))).map_err(fail)?;
    }
    Ok(())
}

fn distinct<'a>(items: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    for i in items {
        if !out.contains(&i) {
            out.push(i);
        }
    }
    out
}

fn position(items: &[&str], item: &str) -> usize {
    items.iter().position(|i| *i == item).unwrap_or(0)
}
