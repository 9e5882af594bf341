//! The map commands through the real binary: outputs, exit codes, and that
//! bad input gives a clear error (exit 1), never a panic or a half-written file.

use crate::support::cli::gridlore;
use std::path::{Path, PathBuf};
use std::process::Output;

fn fig1(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/fig1").join(name).display().to_string()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn path_str(p: &Path) -> &str {
    p.to_str().expect("utf-8 temp path")
}

/// Runs a command that must fail with exit 1, mention `needle`, and leave no `output`.
fn fails_cleanly(args: &[&str], needle: &str, output: &Path) {
    let o = gridlore(args);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
    assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    assert!(!output.exists(), "{args:?} left {}", output.display());
    if let Some(dir) = output.parent() {
        let leftovers: Vec<PathBuf> = std::fs::read_dir(dir)
            .expect("dir")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.to_string_lossy().ends_with(".gridlore.tmp"))
            .collect();
        assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    }
}

#[test]
fn fuse_then_categorize_gives_figure_one_d() {
    let d = tempfile::tempdir().expect("tempdir");
    let f = d.path().join("f.npy");
    let o = gridlore(&["fuse", &fig1("m1.npy"), &fig1("m2.npy"), "-o", path_str(&f)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(&f).expect("fused"), std::fs::read(fig1("fused.npy")).expect("committed"));
    let map = d.path().join("f.map");
    let o = gridlore(&["categorize", path_str(&f), "-o", path_str(&map)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&map).expect("map"), "....#\n.?..#\n....#\n##?##\n....!\n");
}

#[test]
fn info_json_is_exact() {
    let o = gridlore(&["info", &fig1("fig1d.map"), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Fig. 1d: 15 e, 7 o, 2 Θ, 1 ∅ of 25 cells.
    assert_eq!(
        String::from_utf8_lossy(&o.stdout),
        "{\"width\":5,\"height\":5,\"fractions\":{\"empty\":0.6,\"occupied\":0.28,\"unknown\":0.08,\"conflict\":0.04},\"frame\":null}\n"
    );
    let o = gridlore(&["info", &fig1("fused.npy")]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("5 × 5 = 25 cells") && text.contains("conflict    4.00 %"), "{text}");
}

#[test]
fn render_categorical_and_mass_maps() {
    let d = tempfile::tempdir().expect("tempdir");
    let pic = d.path().join("fig1d.png");
    let o = gridlore(&["render", &fig1("fig1d.map"), "-o", path_str(&pic), "--scale", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&pic).expect("png").to_rgb8();
    // The map, then a legend strip under it (and widened for it).
    assert!(img.width() >= 15 && img.height() > 15 + 12, "{:?}", img.dimensions());
    // Top-right cell (4,4) is occupied (black), bottom-right (4,0) a conflict (red).
    assert_eq!(img.get_pixel(14, 0).0, [0, 0, 0]);
    assert_eq!(img.get_pixel(14, 14).0, [255, 0, 0]);
    // Without the legend: the picture alone, one 3 × 3 square per cell.
    let o = gridlore(&["render", &fig1("fig1d.map"), "-o", path_str(&pic), "--scale", "3", "--no-legend"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let bare = image::open(&pic).expect("png").to_rgb8();
    assert_eq!(bare.dimensions(), (15, 15));
    assert!((0..15).all(|x| (0..15).all(|y| bare.get_pixel(x, y) == img.get_pixel(x, y))));
    let pic = d.path().join("fused.png");
    let o = gridlore(&["render", &fig1("fused.npy"), "-o", path_str(&pic), "--scale", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&pic).expect("png").to_rgb8();
    // Cell (4,0): ∅ .81, e .09, o .09, Θ .01: 255·(.81 + .09) + 128·.01 = 230.8 red, 255·.09 + 1.28 = 24.2 green and blue.
    assert_eq!(img.get_pixel(4, 4).0, [231, 24, 24]);
}

#[test]
fn solve_draws_a_picture_beside_the_map_it_writes() {
    let d = tempfile::tempdir().expect("tempdir");
    let (map, pic) = (d.path().join("derived.png"), d.path().join("look.png"));
    let input = fig1("fig1d.map");
    let o = gridlore(&["solve", &input, "-o", path_str(&map), "--picture", path_str(&pic), "--scale", "5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("wrote") && out.contains("look.png"), "{out}");
    // The map stays one pixel per cell, to be read back; the picture is the same map at 5 × 5
    // pixels a cell, with the legend under it.
    let cells = image::open(&map).expect("png").to_rgb8();
    assert_eq!(cells.dimensions(), (5, 5));
    let img = image::open(&pic).expect("png").to_rgb8();
    assert!(img.width() >= 25 && img.height() > 25 + 12, "{:?}", img.dimensions());
    let derived = gridlore::format::read_categorical(&map).expect("derived map");
    let colour = gridlore::render::palette::colour;
    for (x, y) in (0..5).flat_map(|x| (0..5).map(move |y| (x, y))) {
        let state = *derived.get(gridlore::map::Cell::new(x, 4 - y));
        assert_eq!(img.get_pixel(5 * x + 2, 5 * y + 2).0, colour(state), "cell ({x},{})", 4 - y);
    }
    // Not a PNG, or the input itself: refused before solving.
    let o = gridlore(&["solve", &input, "--picture", path_str(&d.path().join("look.map"))]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("PNG"), "{}", stderr(&o));
}

#[test]
fn convert_between_formats_and_warn_about_conflicts() {
    let d = tempfile::tempdir().expect("tempdir");
    let yaml = d.path().join("fig1d.yaml");
    let o = gridlore(&["convert", &fig1("fig1d.map"), "-o", path_str(&yaml)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("warning: 1 conflict cell(s) written as unknown"));
    let png = d.path().join("back.png");
    let o = gridlore(&["convert", path_str(&yaml), "-o", path_str(&png)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let map = d.path().join("back.map");
    let o = gridlore(&["convert", path_str(&png), "-o", path_str(&map)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&map).expect("map"), "....#\n.?..#\n....#\n##?##\n....?\n");
}

#[test]
fn never_overwrites_an_input() {
    let d = tempfile::tempdir().expect("tempdir");
    let a = d.path().join("a.npy");
    std::fs::copy(fig1("m1.npy"), &a).expect("copy");
    let before = std::fs::read(&a).expect("read");
    for args in [
        vec!["fuse", path_str(&a), &fig1("m2.npy"), "-o", path_str(&a)],
        vec!["categorize", path_str(&a), "-o", path_str(&a)],
        vec!["render", path_str(&a), "-o", path_str(&a)],
    ] {
        let o = gridlore(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        assert!(stderr(&o).contains("refusing to overwrite") || stderr(&o).contains("PNG"), "{}", stderr(&o));
        assert_eq!(std::fs::read(&a).expect("read"), before);
    }
    // A ROS output whose image would replace the input picture.
    let pgm = d.path().join("m.pgm");
    std::fs::write(&pgm, b"P2 1 1 255 0\n").expect("pgm");
    std::fs::write(
        d.path().join("in.yaml"),
        "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .expect("yaml");
    let o = gridlore(&["convert", path_str(&d.path().join("in.yaml")), "-o", path_str(&d.path().join("m.yaml"))]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("m.pgm"), "{}", stderr(&o));
}

#[test]
fn bad_inputs_exit_one_with_file_and_position() {
    let d = tempfile::tempdir().expect("tempdir");
    let out = d.path().join("out.map");
    let bad = |name: &str, bytes: &[u8]| {
        let p = d.path().join(name);
        std::fs::write(&p, bytes).expect("fixture");
        p.display().to_string()
    };
    let ragged = bad("ragged.map", b"...\n..\n");
    fails_cleanly(&["convert", &ragged, "-o", path_str(&out)], "ragged.map`: line 2", &out);
    let unknown = bad("unknown.map", b"..\n.x\n");
    fails_cleanly(&["convert", &unknown, "-o", path_str(&out)], "line 2, column 2", &out);
    let truncated = {
        let mut b = std::fs::read(fig1("m1.npy")).expect("m1");
        b.truncate(b.len() - 7);
        bad("truncated.npy", &b)
    };
    fails_cleanly(&["categorize", &truncated, "-o", path_str(&out)], "truncated", &out);
    let nan = {
        let mut b = std::fs::read(fig1("m1.npy")).expect("m1");
        // The first cell in the file is (0,4); its m(∅) becomes NaN.
        b[128..136].copy_from_slice(&f64::NAN.to_le_bytes());
        bad("nan.npy", &b)
    };
    fails_cleanly(&["categorize", &nan, "-o", path_str(&out)], "cell (0,4): mass on conflict is NaN", &out);
    let broken_png = bad("broken.png", b"\x89PNG\r\n\x1a\n....");
    fails_cleanly(&["convert", &broken_png, "-o", path_str(&out)], "broken.png", &out);
    let broken_yaml = bad("broken.yaml", b"image: x.pgm\nresolution [1]\n");
    fails_cleanly(&["convert", &broken_yaml, "-o", path_str(&out)], "broken.yaml`: line 2", &out);
    bad("short.pgm", b"P5 3 3 255\n\x00");
    let short = bad(
        "short.yaml",
        b"image: short.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    );
    fails_cleanly(&["convert", &short, "-o", path_str(&out)], "short.pgm`: truncated", &out);
    let folder = d.path().join("folder.map");
    std::fs::create_dir(&folder).expect("mkdir");
    fails_cleanly(&["info", path_str(&folder)], "is a directory", &out);
    fails_cleanly(&["info", path_str(&d.path().join("nope.map"))], "does not exist", &out);
    let fused = d.path().join("f.npy");
    let small = bad("small.map", b"..\n..\n");
    fails_cleanly(&["fuse", &fig1("m1.npy"), &small, "-o", path_str(&fused)], "the sizes differ", &fused);
    fails_cleanly(
        &["convert", &fig1("fig1d.map"), "-o", path_str(&d.path().join("x.txt"))],
        "no known map format",
        &d.path().join("x.txt"),
    );
}

#[test]
fn bench_io_runs_and_cleans_up() {
    let d = tempfile::tempdir().expect("tempdir");
    let o = gridlore(&["bench", "io", "--size", "64", "--runs", "1", "--dir", path_str(d.path())]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for step in ["plain read", "load", "fuse", "categorize", "write", "load takes"] {
        assert!(text.contains(step), "{text}");
    }
    assert_eq!(std::fs::read_dir(d.path()).expect("dir").count(), 0, "temp files removed");
}
