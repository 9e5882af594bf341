//! `gridlore solve --tile N` end to end: the same derived map and report as
//! without tiles for every tile size, a `.npy` map read and a `.npy` output
//! written a window at a time (state codes), and clear refusals.

use crate::support::cli::{arg as s, flat_text, gridlore, succeed as run};
use gridlore::format::{read_map, AnyMap};

/// `solve --json`'s object without the seconds, which differ from run to run.
fn report(out: &std::process::Output) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    v.as_object_mut().expect("object").remove("seconds");
    v
}

#[test]
fn tiles_of_every_size_give_the_whole_maps_result() {
    let d = tempfile::tempdir().expect("tempdir");
    for map in ["examples/office.map", "examples/chairs.map", "examples/road.map"] {
        let whole_out = d.path().join("whole.map");
        let whole = run(&["solve", map, "--json", "-o", &s(&whole_out)]);
        for tile in ["7", "40", "1000"] {
            let tiled_out = d.path().join(format!("tiled{tile}.map"));
            let tiled = run(&["solve", map, "--json", "--tile", tile, "-o", &s(&tiled_out)]);
            assert_eq!(report(&tiled), report(&whole), "{map} --tile {tile}");
            assert_eq!(std::fs::read(&tiled_out).expect("tiled"), std::fs::read(&whole_out).expect("whole"));
        }
        // A memory limit that holds one tile at a time: the same again.
        let one = run(&["solve", map, "--json", "--tile", "40", "--threads", "2", "--max-memory", "6M"]);
        assert_eq!(report(&one), report(&whole), "{map}, one tile at a time");
    }
}

#[test]
fn a_npy_map_is_read_and_written_a_window_at_a_time_with_the_same_result() {
    let d = tempfile::tempdir().expect("tempdir");
    let codes = d.path().join("g.npy");
    run(&["generate", "--size", "300x220", "--seed", "3", "-o", &s(&codes)]);
    let whole_out = d.path().join("whole.map");
    let whole = run(&["solve", &s(&codes), "--json", "-o", &s(&whole_out)]);
    let tiled_out = d.path().join("tiled.npy");
    let picture = d.path().join("derived.png");
    let tiled = run(&[
        "solve",
        &s(&codes),
        "--json",
        "--tile",
        "64",
        "--threads",
        "2",
        "-o",
        &s(&tiled_out),
        "--picture",
        &s(&picture),
    ]);
    // The picture is drawn from the derived map read back: 300 × 220 cells at 4 pixels, a legend below.
    let png = image::open(&picture).expect("picture");
    assert_eq!(png.width(), 1200);
    assert_eq!(report(&tiled), report(&whole));
    // One byte a cell: state codes, the derived map's.
    assert_eq!(std::fs::metadata(&tiled_out).expect("meta").len(), 128 + 300 * 220);
    let derived = read_map(&tiled_out).expect("read");
    assert!(matches!(derived, AnyMap::Categorical(_)));
    assert_eq!(derived, read_map(&whole_out).expect("whole"));
    // The text report names the tiles.
    let text = run(&["solve", &s(&codes), "--tile", "64"]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("tiled: 20 tiles of 64 × 64 cells"), "{text}");
}

#[test]
fn auto_tiles_a_large_map_and_leaves_a_small_one_whole_with_the_same_result() {
    let d = tempfile::tempdir().expect("tempdir");
    let big = d.path().join("big.npy");
    run(&["generate", "--size", "1100x1000", "--seed", "5", "-o", &s(&big)]);
    let (whole_out, auto_out) = (d.path().join("whole.map"), d.path().join("auto.map"));
    let whole = run(&["solve", &s(&big), "--json", "--threads", "2", "-o", &s(&whole_out)]);
    let auto = run(&["solve", &s(&big), "--json", "--threads", "2", "--tile", "auto", "-o", &s(&auto_out)]);
    assert_eq!(report(&auto), report(&whole));
    assert_eq!(std::fs::read(&auto_out).expect("auto"), std::fs::read(&whole_out).expect("whole"));
    // Tiled when two threads are there: four tiles of 550, two at a time (the stage seconds
    // of the report are 0, as for every tiled derivation).
    let seconds = |out: &std::process::Output| -> serde_json::Value {
        serde_json::from_slice::<serde_json::Value>(&out.stdout).expect("json")["seconds"]["ground"].clone()
    };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert_eq!(seconds(&auto) == serde_json::json!(0.0), cores >= 2, "{}", String::from_utf8_lossy(&auto.stdout));
    let text = flat_text(&run(&["solve", &s(&big), "--threads", "2", "--tile", "auto"]));
    assert_eq!(text.contains("tiled:4tilesof550×550cells"), cores >= 2, "{text}");
    // A map read whole (a PNG) takes its share of --max-memory before the side is chosen: with
    // that share and one window of 256 cells a side, no even division fits (the smallest, 275,
    // would, were the share left out) and the largest side that fits is taken.
    let png = d.path().join("big.png");
    run(&["convert", &s(&big), "-o", &s(&png)]);
    let map = match read_map(&png).expect("png") {
        AnyMap::Categorical(m) => m,
        AnyMap::Mass(m) => gridlore::map::categorize(&m),
    };
    let share = gridlore::ground::estimate::map_bytes(&map);
    let program = gridlore::check::analyse(gridlore::OFFICE_RULES, &[]).expect("office").program;
    let plan = gridlore::tile::Plan::new(&program, 1100, 1000, 256).expect("plan");
    let window =
        |side: u32| u64::from(side + 2 * (plan.halo + plan.reach)).pow(2) * gridlore::tile::TILE_BYTES_PER_CELL;
    assert!(share > window(275) - window(256), "the share must decide the side");
    let limit = (share + window(256)).to_string();
    let tight_out = d.path().join("tight.map");
    let tight =
        run(&["solve", &s(&png), "--threads", "2", "--tile", "auto", "--max-memory", &limit, "-o", &s(&tight_out)]);
    assert!(flat_text(&tight).contains("tilesof256×256cells"), "{}", flat_text(&tight));
    assert_eq!(std::fs::read(&tight_out).expect("tight"), std::fs::read(&whole_out).expect("whole"));
    // One thread, a small map, or rules over regions: derived whole, nothing said of tiles.
    let one = flat_text(&run(&["solve", &s(&big), "--threads", "1", "--tile", "auto"]));
    let small = flat_text(&run(&["solve", "examples/office.map", "--tile", "auto"]));
    let rules = d.path().join("regions.rules");
    std::fs::write(
        &rules,
        "rule pocket weight 2 * size(r) {\n  for each r in regions(uncertain, vonneumann, max 4)\n  then all(n in r: cell(n) is empty)\n}\n",
    )
    .expect("write");
    let regions = flat_text(&run(&["solve", &s(&big), "--rules", &s(&rules), "--threads", "2", "--tile", "auto"]));
    for text in [&one, &small, &regions] {
        assert!(text.contains("falsifiedweight") && !text.contains("tiled:"), "{text}");
    }
    // Anything else is refused with what to give.
    let bad = gridlore(&["solve", "examples/office.map", "--tile", "banana"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("give a tile side in cells (e.g. 2048) or `auto`"));
}

#[test]
fn tiles_are_refused_for_region_rules_a_zero_size_and_one_problem() {
    let d = tempfile::tempdir().expect("tempdir");
    let rules = d.path().join("regions.rules");
    std::fs::write(
        &rules,
        "rule pocket weight 2 * size(r) {\n  for each r in regions(uncertain, vonneumann, max 4)\n  then all(n in r: cell(n) is empty)\n}\n",
    )
    .expect("write");
    // `check` says so before any map is solved.
    let checked = flat_text(&run(&["check", &s(&rules)]));
    assert!(checked.contains("rule`pocket`rangesoverregions"), "{checked}");
    assert!(checked.contains("cannotbederivedtilebytile"), "{checked}");
    let out_path = d.path().join("out.npy");
    let cases: [(&[&str], &str); 4] = [
        (&["--tile", "64", "--max-memory", "2M"], "one tile of 64 × 64 cells needs about"),
        (&["--rules", &s(&rules), "--tile", "64"], "rule `pocket` ranges over regions"),
        (&["--tile", "0"], "a tile must be at least one cell wide"),
        (&["--tile", "64", "--no-decompose"], "cannot be used with"),
    ];
    for (extra, message) in cases {
        let mut args = vec!["solve", "examples/office.map", "-o", out_path.to_str().expect("utf-8")];
        args.extend_from_slice(extra);
        let out = gridlore(&args);
        let err = flat_text(&out);
        assert!(!out.status.success(), "{args:?} succeeded");
        let message: String = message.chars().filter(|c| !c.is_whitespace()).collect();
        assert!(err.contains(&message), "{args:?}: {err}");
        assert!(!out_path.exists(), "{args:?} wrote an output");
    }
}
