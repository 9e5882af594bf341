//! A hand-written SVG line plot of quality criteria against the uncertainty
//! level, one line per (method, criterion).

use std::fmt::Write;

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

const W: f64 = 720.0;
const H: f64 = 440.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 190.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;
const PALETTE: [&str; 6] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"];

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The SVG text. The x axis spans the levels with a margin of 5 percentage
/// points; the y axis spans the values and their spreads, widened to whole
/// tens of percent. `notes` are lines under the axis label (what labels mean).
pub fn svg(title: &str, series: &[Series], notes: &[&str]) -> String {
    let xs = series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)));
    let (lo, hi) = if lo.is_finite() { ((lo - 0.05).max(0.0), (hi + 0.05).min(1.0)) } else { (0.0, 0.3) };
    let ys = series.iter().flat_map(|s| s.points.iter().map(|p| p.1).chain(s.spread.iter().flat_map(|b| [b.0, b.1])));
    let (ylo, yhi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| (lo.min(y), hi.max(y)));
    let (ylo, yhi) = if ylo.is_finite() {
        // Whole tens of percent around the data, at least 20 points tall.
        let lo = ((ylo - 0.02) * 10.0).floor().clamp(0.0, 9.0);
        let hi = ((yhi + 0.02) * 10.0).ceil().clamp(lo + 1.0, 10.0);
        let lo = lo.min(hi - 2.0).max(0.0);
        (lo as i64, hi as i64)
    } else {
        (0, 10)
    };
    let height = H + 18.0 * notes.len() as f64;
    let pw = W - LEFT - RIGHT;
    let ph = H - TOP - BOTTOM;
    let px = |x: f64| LEFT + (x - lo) / (hi - lo).max(1e-9) * pw;
    let py = |y: f64| TOP + (yhi as f64 / 10.0 - y) / ((yhi - ylo) as f64 / 10.0) * ph;

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{height}" viewBox="0 0 {W} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{W}" height="{height}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
        LEFT + pw / 2.0,
        escape(title)
    );
    // Grid lines and y ticks every 10 %.
    for i in ylo..=yhi {
        let v = i as f64 / 10.0;
        let y = py(v);
        let _ = writeln!(
            s,
            r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#e0e0e0"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}%</text>"##,
            LEFT + pw,
            LEFT - 6.0,
            y + 4.0,
            i * 10
        );
    }
    // x ticks every 5 percentage points.
    let first = (lo * 20.0).ceil() as i64;
    let last = (hi * 20.0).floor() as i64;
    for k in first..=last {
        let v = k as f64 / 20.0;
        let x = px(v);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="black"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{}%</text>"##,
            TOP + ph,
            TOP + ph + 5.0,
            TOP + ph + 19.0,
            k * 5
        );
    }
    let _ = writeln!(s, r#"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">uncertain cells in the input (requested level)</text>"#,
        LEFT + pw / 2.0,
        H - 18.0
    );
    for (k, note) in notes.iter().enumerate() {
        let _ =
            writeln!(s, r#"<text x="{LEFT}" y="{:.1}" font-size="11">{}</text>"#, H + 18.0 * k as f64, escape(note));
    }
    let _ = writeln!(
        s,
        r#"<text transform="translate(18 {:.1}) rotate(-90)" text-anchor="middle">criterion</text>"#,
        TOP + ph / 2.0
    );

    let methods: Vec<&str> = dedup(series.iter().map(|s| s.method.as_str()));
    let criteria: Vec<&str> = dedup(series.iter().map(|s| s.criterion.as_str()));
    for (i, line) in series.iter().enumerate() {
        let colour = PALETTE[position(&methods, &line.method) % PALETTE.len()];
        let solid = position(&criteria, &line.criterion) == 0;
        let dash = if solid { "" } else { r#" stroke-dasharray="6 4""# };
        let pts: Vec<String> = line.points.iter().map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y))).collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>"#,
            pts.join(" ")
        );
        for (&(x, _), &(a, b)) in line.points.iter().zip(&line.spread) {
            let (x, ya, yb) = (px(x), py(a), py(b));
            let _ = writeln!(
                s,
                r#"<path d="M{:.1},{ya:.1}H{:.1}M{x:.1},{ya:.1}V{yb:.1}M{:.1},{yb:.1}H{:.1}" stroke="{colour}" stroke-width="1.5" fill="none"/>"#,
                x - 4.0,
                x + 4.0,
                x - 4.0,
                x + 4.0
            );
        }
        for &(x, y) in &line.points {
            let _ = if solid {
                writeln!(s, r#"<circle cx="{:.1}" cy="{:.1}" r="4" fill="{colour}"/>"#, px(x), py(y))
            } else {
                writeln!(
                    s,
                    r#"<rect x="{:.1}" y="{:.1}" width="8" height="8" fill="white" stroke="{colour}" stroke-width="2"/>"#,
                    px(x) - 4.0,
                    py(y) - 4.0
                )
            };
        }
        // Legend entry.
        let ly = TOP + 10.0 + i as f64 * 20.0;
        let lx = LEFT + pw + 15.0;
        let _ = writeln!(
            s,
            r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{colour}" stroke-width="2"{dash}/><text x="{}" y="{}">{} {}</text>"#,
            lx + 30.0,
            lx + 38.0,
            ly + 4.0,
            escape(&line.method),
            escape(&line.criterion)
        );
    }
    s.push_str("</svg>\n");
    s
}

fn dedup<'a>(items: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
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
