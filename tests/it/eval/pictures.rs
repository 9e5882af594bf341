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

#[test]
fn plot_has_a_line_and_legend_entry_per_series() {
    let series = vec![
        Series {
            method: "BL".into(),
            criterion: "ACC".into(),
            points: vec![(0.05, 0.9), (0.15, 0.92), (0.25, 0.95)],
            spread: vec![(0.85, 0.93), (0.9, 0.94), (0.93, 0.97)],
        },
        Series {
            method: "BL".into(),
            criterion: "CorD".into(),
            points: vec![(0.05, 0.8), (0.15, 0.7), (0.25, 0.6)],
            spread: Vec::new(),
        },
    ];
    let text = svg("t", &series, &["BL: the baseline"]);
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    assert_eq!(text.matches("<polyline").count(), 2);
    assert_eq!(text.matches("stroke-dasharray").count(), 2, "CorD line and its legend entry");
    assert!(text.contains(">BL ACC<") && text.contains(">BL CorD<"));
    // x ticks every 5 points over the levels; y ticks every 10 over the values (0.6 to 0.97), not 0–100.
    for tick in [">0%<", ">5%<", ">25%<", ">50%<", ">60%<", ">100%<"] {
        assert!(text.contains(tick), "tick {tick}");
    }
    assert!(!text.contains(">40%<"), "the y axis fits the data");
    assert_eq!(text.matches("<path d=\"M").count(), 3, "one error bar per point with a spread");
    assert!(text.contains(">BL: the baseline<"));
}
