//! Picture sheets and the SVG plot.

use gridlore::format::parse_text_map as parse;
use gridlore::map::{Cell, State};
use gridlore::render::palette;
use gridlore::render::plot::{svg, Series};
use gridlore::render::sheet::sheet;

fn colour(s: State) -> Rgb<u8> {
    Rgb(palette::colour(s))
}
use image::Rgb;

#[test]
fn paper_colours() {
    assert_eq!(colour(State::Occupied), Rgb([0, 0, 0]));
    assert_eq!(colour(State::Empty), Rgb([255, 255, 255]));
    assert_eq!(colour(State::Unknown), Rgb([128, 128, 128]));
    assert_eq!(colour(State::Conflict), Rgb([255, 0, 0]));
}

/// Every map's cells appear somewhere in the sheet with their colours, the
/// top row of the map (y = h − 1) above the bottom row.
#[test]
fn sheet_draws_every_panel_top_row_up() {
    let a = parse("#!\n?.\n").expect("map");
    let b = parse("..\n..\n").expect("map");
    assert_eq!(*a.get(Cell::new(0, 1)), State::Occupied);
    let img = sheet("title", &[("input", &a), ("derived", &b)], 10);
    let has = |c: Rgb<u8>| img.pixels().any(|p| *p == c);
    for s in State::ALL {
        assert!(has(colour(s)), "{s} missing");
    }
    // Find the red (∅) block of panel one: (1,1) top-right; black (0,1) is left of it.
    let (rx, ry) = img
        .enumerate_pixels()
        .find(|(_, _, p)| **p == colour(State::Conflict))
        .map(|(x, y, _)| (x, y))
        .expect("red cell");
    assert_eq!(*img.get_pixel(rx - 1, ry), colour(State::Occupied));
    assert_eq!(*img.get_pixel(rx, ry + 10), colour(State::Empty));
    assert_eq!(*img.get_pixel(rx - 1, ry + 10), colour(State::Unknown));
    assert!(img.width() >= 2 * 20 + 3 * 8);
}

fn plot_series() -> Vec<Series> {
    vec![
        Series {
            method: "BL".into(),
            criterion: "ACC".into(),
            points: vec![(0.05, 0.9), (0.15, 0.92), (0.25, 0.95)],
            spread: vec![(0.85, 0.93), (0.9, 0.94), (0.93, 0.97)],
        },
        Series {
            method: "BK".into(),
            criterion: "CorD".into(),
            points: vec![(0.05, 0.8), (0.15, 0.7), (0.25, 0.6)],
            spread: Vec::new(),
        },
    ]
}

/// The texts of an SVG's `<text>` elements.
fn svg_texts(svg: &str) -> Vec<&str> {
    svg.split("<text").skip(1).filter_map(|t| Some(t.split_once('>')?.1.split_once("</text>")?.0.trim())).collect()
}

#[test]
fn plot_has_a_line_and_legend_entry_per_series() {
    let text = svg("t", &plot_series(), &["BL: the baseline"]).expect("svg");
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    let texts = svg_texts(&text);
    assert!(texts.contains(&"BL ACC") && texts.contains(&"BK CorD"), "{texts:?}");
    assert!(texts.contains(&"BL: the baseline"));
    // x ticks every 5 points over the levels; y ticks every 10 over the values (0.6 to 0.97), not 0–100.
    for tick in ["0%", "5%", "25%", "30%", "50%", "60%", "100%"] {
        assert!(texts.contains(&tick), "tick {tick} in {texts:?}");
    }
    assert!(!texts.contains(&"40%") && !texts.contains(&"35%"), "the axes fit the data: {texts:?}");
    // BL (the first method) is blue, BK red; only BL has spreads: three error bars, each three
    // strokes and a ring round the point.
    let thin = |colour: &str| text.matches(&format!(r#"stroke="{colour}" stroke-width="1""#)).count();
    assert_eq!(thin("#1F77B4"), 12, "one error bar per point with a spread");
    assert_eq!(thin("#D62728"), 0);
    assert_eq!(text.matches(r##"fill="#1F77B4""##).count(), 3, "a filled dot per solid-line point");
}

#[test]
fn plot_picture_matches_the_svg_layout() {
    let notes = ["BL: the baseline"];
    let img = gridlore::render::plot::png("t", &plot_series(), &notes).expect("png");
    assert_eq!((img.width(), img.height()), (720, 458), "as tall as the SVG with one note line");
    let text = svg("t", &plot_series(), &notes).expect("svg");
    assert!(text.starts_with(r#"<svg width="720" height="458""#), "{}", &text[..60]);
    let count = |rgb: [u8; 3]| img.pixels().filter(|p| p.0 == rgb).count();
    assert!(count([0x1f, 0x77, 0xb4]) > 200, "the BL line");
    assert!(count([0xd6, 0x27, 0x28]) > 100, "the BK line");
    // Text is drawn: dark pixels in the legend strip right of the plot.
    let legend_ink = img.enumerate_pixels().filter(|(x, _, p)| *x > 600 && p.0[0] < 100 && p.0[1] < 100).count();
    assert!(legend_ink > 50, "legend labels drawn ({legend_ink} dark pixels)");
}
