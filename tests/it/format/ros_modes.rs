//! ROS maps in map_server's three modes, alpha included, and what the observed
//! cells between the thresholds become (SEMANTICS §2.5).

use crate::support::cli::gridlore;
use gridlore::format::ros::Ambiguous;
use gridlore::format::{read_map, read_map_with, AnyMap, ReadOptions};
use gridlore::map::{CategoricalMap, Cell, Grid, State};
use image::{GrayImage, Luma, Rgba, RgbaImage};
use std::path::{Path, PathBuf};

/// nav2_map_server's test map (test/test_constants.cpp, `g_valid_image_content`): 10 × 10
/// OccupancyGrid values, lower-left cell first, as its unit tests expect every mode to load.
const NAV2_TEST_CONTENT: [i8; 100] = [
    0, 0, 0, 0, 0, 0, 0, 0, 0, 0, //
    100, 100, 100, 100, 0, 0, 100, 100, 100, 0, //
    100, 100, 100, 100, 0, 0, 100, 100, 100, 0, //
    100, 0, 0, 0, 0, 0, 0, 0, 0, 0, //
    100, 0, 0, 0, 0, 0, 0, 0, 0, 0, //
    100, 0, 0, 0, 0, 0, 100, 100, 0, 0, //
    100, 0, 0, 0, 0, 0, 100, 100, 0, 0, //
    100, 0, 0, 0, 0, 0, 100, 100, 0, 0, //
    100, 0, 0, 0, 0, 0, 100, 100, 0, 0, //
    100, 0, 0, 0, 0, 0, 0, 0, 0, 0, //
];

fn yaml(dir: &Path, name: &str, image: &str, mode: &str) -> PathBuf {
    let path = dir.join(name);
    let text = format!(
        "image: {image}\nmode: {mode}\nresolution: 0.1\norigin: [2.0, 3.0, 1.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    );
    std::fs::write(&path, text).expect("write the YAML");
    path
}

/// The state map_server's value stands for.
fn state_of_value(v: i8) -> State {
    match v {
        -1 => State::Unknown,
        0 => State::Empty,
        100 => State::Occupied,
        _ => panic!("a three-valued test map"),
    }
}

/// An image `value` → pixel of the test content, top row first as images are.
fn picture<P: image::Pixel>(values: &[i8], mut pixel: impl FnMut(i8) -> P) -> image::ImageBuffer<P, Vec<P::Subpixel>> {
    image::ImageBuffer::from_fn(10, 10, |x, y| pixel(values[(9 - y as usize) * 10 + x as usize]))
}

#[test]
fn nav2_saved_maps_in_every_mode_read_back_as_nav2_test_content() {
    // Each mode's image as nav2's map_saver writes it (map_io.cpp, tryWriteMapToFile): trinary
    // grey 254 / 0 / 205; scale RGBA with grey (100 − v)/100, unknown transparent; raw grey v,
    // unknown 255. nav2's test loads each back to the same content; so must gridlore.
    let mut values = NAV2_TEST_CONTENT;
    values[45] = -1; // one unknown cell, so every mode's unknown is exercised
    let want: CategoricalMap =
        Grid::from_cells(10, 10, values.iter().map(|&v| state_of_value(v)).collect()).expect("10 × 10");
    let d = tempfile::tempdir().expect("tempdir");
    let trinary = picture(&values, |v| {
        Luma([[205u8, 254, 0][match v {
            -1 => 0,
            0 => 1,
            _ => 2,
        }]])
    });
    trinary.save(d.path().join("trinary.png")).expect("png");
    let scale = picture(&values, |v| match v {
        -1 => Rgba([128u8, 128, 128, 0]),
        v => {
            let grey = ((100.0 - f64::from(v)) / 100.0 * 255.0).round() as u8;
            Rgba([grey, grey, grey, 255])
        }
    });
    scale.save(d.path().join("scale.png")).expect("png");
    let raw: GrayImage = picture(&values, |v| Luma([if v < 0 { 255u8 } else { v as u8 }]));
    raw.save(d.path().join("raw.png")).expect("png");
    for mode in ["trinary", "scale", "raw"] {
        let y = yaml(d.path(), &format!("{mode}.yaml"), &format!("{mode}.png"), mode);
        match read_map(&y).expect(mode) {
            AnyMap::Categorical(m) => assert_eq!(m, want, "{mode}"),
            AnyMap::Mass(_) => panic!("{mode}: no graded cell, so a categorical map"),
        }
    }
}

#[test]
fn graded_cells_are_conflict_with_their_grade_or_unknown_when_asked() {
    // One row of greys in `mode: scale`, with nav2's values worked out by hand from
    // occupancy = 1 − grey/255 and rint((occupancy − 0.196)/(0.65 − 0.196) · 100):
    // 255 → 0 free; 205 → 0.196, rounds to 0: free; 204 → 0.2: 1; 200 → 0.2157: 4;
    // 128 → 0.498: 67; 90 → 0.647: 99; 89 → 0.651 > 0.65: occupied; transparent: unknown.
    let d = tempfile::tempdir().expect("tempdir");
    let greys = [255u8, 205, 204, 200, 128, 90, 89, 0];
    let mut img = RgbaImage::from_fn(9, 1, |x, _| match greys.get(x as usize) {
        Some(&g) => Rgba([g, g, g, 255]),
        None => Rgba([255, 255, 255, 0]),
    });
    img.save(d.path().join("row.png")).expect("png");
    let y = yaml(d.path(), "row.yaml", "row.png", "scale");
    let grades = [None, None, Some(1), Some(4), Some(67), Some(99), None, None, None];
    let states = [State::Empty, State::Empty, State::Conflict, State::Conflict, State::Conflict, State::Conflict]
        .into_iter()
        .chain([State::Occupied, State::Occupied, State::Unknown]);
    let AnyMap::Mass(masses) = read_map(&y).expect("scale map") else { panic!("graded cells make a mass map") };
    for (x, (want, grade)) in states.zip(grades).enumerate() {
        let m = masses.get(Cell::new(x as u32, 0));
        assert_eq!(m.categorize(), want, "cell {x}");
        if let Some(g) = grade {
            // Half on ∅, the rest split by the grade.
            assert_eq!(m.0, [0.5, (1.0 - g as f64 / 100.0) / 2.0, g as f64 / 200.0, 0.0], "cell {x}");
        } else {
            assert_eq!(m.get(want), 1.0, "cell {x}");
        }
    }
    // --ambiguous unknown: the same cells are Θ instead; nothing else changes.
    let unknown =
        read_map_with(&y, &ReadOptions { ambiguous: Ambiguous::Unknown, ..ReadOptions::default() }).expect("scale map");
    let unknown = unknown.into_categorical();
    for x in 0..9 {
        let c = Cell::new(x, 0);
        let conflict = masses.get(c).categorize();
        let want = if conflict == State::Conflict { State::Unknown } else { conflict };
        assert_eq!(*unknown.get(c), want, "cell {x}");
    }
    // Trinary: map_saver's grey 205 is unknown, other shades in the band are graded.
    let grey = GrayImage::from_fn(8, 1, |x, _| Luma([greys[x as usize]]));
    grey.save(d.path().join("grey.png")).expect("png");
    let t = yaml(d.path(), "trinary.yaml", "grey.png", "trinary");
    let trinary = read_map(&t).expect("trinary").into_categorical();
    let want = [State::Empty, State::Unknown, State::Conflict, State::Conflict, State::Conflict, State::Conflict];
    for (x, want) in want.into_iter().chain([State::Occupied, State::Occupied]).enumerate() {
        assert_eq!(*trinary.get(Cell::new(x as u32, 0)), want, "trinary cell {x}");
    }
    // With alpha, trinary averages it in as map_server does: (3·205/255 + 1)/4 is occupancy
    // 0.147, free; transparent white is 0.25, in the band but not opaque: unknown; transparent
    // black averages to black.
    img.put_pixel(7, 0, Rgba([0, 0, 0, 0]));
    img.save(d.path().join("row.png")).expect("png");
    let t = yaml(d.path(), "trinary.yaml", "row.png", "trinary");
    let trinary = read_map(&t).expect("trinary").into_categorical();
    assert_eq!(*trinary.get(Cell::new(1, 0)), State::Empty);
    assert_eq!(*trinary.get(Cell::new(8, 0)), State::Unknown);
    assert_eq!(*trinary.get(Cell::new(7, 0)), State::Occupied);
}

#[test]
fn the_shipped_scale_map_reads_as_the_office_map_and_derives_the_same() {
    // examples/ros/office_scale.yaml is examples/office.map drawn as a probabilistic grid
    // (examples/make_ros_scale.rs): its graded cells are office.map's conflicts.
    let office = gridlore::format::read_categorical(Path::new("examples/office.map")).expect("office");
    let scale = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/ros/office_scale.yaml");
    assert_eq!(read_map(&scale).expect("scale").into_categorical(), office);
    let d = tempfile::tempdir().expect("tempdir");
    let (from_scale, from_map) = (d.path().join("scale.map"), d.path().join("map.map"));
    for (input, out) in [("examples/ros/office_scale.yaml", &from_scale), ("examples/office.map", &from_map)] {
        let o = gridlore(&["solve", input, "-o", out.to_str().expect("utf-8")]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let derived = gridlore::format::read_categorical(&from_scale).expect("derived");
    assert_eq!(derived, gridlore::format::read_categorical(&from_map).expect("derived"));
    let conflicts = |m: &CategoricalMap| m.cells().iter().filter(|&&s| s == State::Conflict).count();
    assert!(conflicts(&derived) < conflicts(&office) / 2, "the rules settle most graded cells");
    // `--ambiguous unknown` reads them as Θ: no conflict is left to settle.
    let o = gridlore(&["--ambiguous", "unknown", "info", "examples/ros/office_scale.yaml", "--json"]);
    let info: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!(info["fractions"]["conflict"], 0.0);
    let f = office.fractions();
    assert!((info["fractions"]["unknown"].as_f64().expect("a number") - (f.unknown + f.conflict)).abs() < 1e-12);
}
