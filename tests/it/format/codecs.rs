//! Reading and writing every map format: round trips and bad input.

use gridlore::format::{
    self, read_categorical, read_map, read_mass, write_categorical, write_mass, AnyMap, FormatError, NpyProblem,
    PgmProblem, TextProblem, YamlProblem,
};
use gridlore::map::{CategoricalMap, Cell, Grid, Mass, MassError, MassMap, State};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn dir() -> tempfile::TempDir {
    tempfile::tempdir().expect("tempdir")
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).expect("write fixture");
    p
}

fn categorical(w: u32, h: u32, cells: Vec<u8>) -> CategoricalMap {
    Grid::from_cells(w, h, cells.into_iter().map(State::from_mask).collect()).expect("shape")
}

fn arb_categorical(allow_conflict: bool) -> impl Strategy<Value = CategoricalMap> {
    (1u32..12, 1u32..12).prop_flat_map(move |(w, h)| {
        let lo = if allow_conflict { 0u8 } else { 1 };
        proptest::collection::vec(lo..4u8, (w * h) as usize).prop_map(move |cells| categorical(w, h, cells))
    })
}

fn arb_mass_map() -> impl Strategy<Value = MassMap> {
    (1u32..8, 1u32..8).prop_flat_map(|(w, h)| {
        proptest::collection::vec(proptest::array::uniform4(0.0f64..1.0), (w * h) as usize).prop_map(move |cells| {
            let masses = cells
                .into_iter()
                .map(|v| {
                    let s: f64 = v.iter().sum::<f64>() + 1e-3;
                    let mut m = v.map(|x| x / s);
                    m[3] += 1e-3 / s;
                    Mass(m)
                })
                .collect();
            Grid::from_cells(w, h, masses).expect("shape")
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn text_png_and_npy_round_trip(map in arb_categorical(true)) {
        let d = dir();
        for name in ["m.map", "m.png", "m.npy"] {
            let p = d.path().join(name);
            let warnings = write_categorical(&p, &map, None).expect("write");
            prop_assert!(warnings.is_empty());
            prop_assert_eq!(&read_categorical(&p).expect("read"), &map, "{}", name);
        }
        prop_assert_eq!(format::parse_text_map(&format::to_text_map(&map)).expect("parse"), map);
    }

    #[test]
    fn ros_round_trips_maps_without_conflicts(map in arb_categorical(false)) {
        let d = dir();
        let p = d.path().join("m.yaml");
        prop_assert!(write_categorical(&p, &map, None).expect("write").is_empty());
        prop_assert_eq!(read_categorical(&p).expect("read"), map);
    }

    #[test]
    fn npy_round_trips_masses_bit_for_bit(map in arb_mass_map()) {
        let d = dir();
        let p = d.path().join("m.npy");
        write_mass(&p, &map, None).expect("write");
        prop_assert_eq!(read_mass(&p).expect("read"), map);
    }
}

#[test]
fn ros_writes_conflicts_as_unknown_with_a_warning() {
    let d = dir();
    let map = categorical(3, 1, vec![0, 1, 0]);
    let p = d.path().join("m.yaml");
    let warnings = write_categorical(&p, &map, None).expect("write");
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].starts_with("2 conflict cell(s)"), "{warnings:?}");
    assert_eq!(read_categorical(&p).expect("read"), categorical(3, 1, vec![3, 1, 3]));
    let pgm = std::fs::read(d.path().join("m.pgm")).expect("pgm beside the yaml");
    assert_eq!(&pgm[..], b"P5\n3 1\n255\n\xcd\xfe\xcd");
}

// ---------- text ----------

#[test]
fn text_accepts_bom_crlf_comments_and_trailing_blank_lines() {
    let d = dir();
    let p = write(d.path(), "a.map", "\u{feff}; a comment\r\n#.\r\n; between rows\r\n?!\r\n\r\n; end\r\n".as_bytes());
    assert_eq!(read_categorical(&p).expect("valid"), categorical(2, 2, vec![3, 0, 2, 1]));
}

fn text_error(text: &str) -> (usize, usize, TextProblem, String) {
    let d = dir();
    let p = write(d.path(), "bad.map", text.as_bytes());
    match read_map(&p) {
        Err(FormatError::Text(e)) => (e.line, e.column, e.problem.clone(), e.to_string()),
        other => panic!("expected a text error, got {other:?}"),
    }
}

#[test]
fn text_errors_name_file_line_and_column() {
    let (line, column, problem, message) = text_error("; c\n..#\n.x.\n");
    assert_eq!((line, column), (3, 2));
    assert_eq!(problem, TextProblem::UnknownChar('x'));
    assert!(message.contains("bad.map") && message.contains("line 3, column 2"));

    let (line, _, problem, _) = text_error("...\n..\n...\n");
    assert_eq!(line, 2);
    assert_eq!(problem, TextProblem::RaggedRow { expected: 3, found: 2 });
    // A blank line inside the map is a ragged row too, not the end of the map.
    let (line, _, _, _) = text_error("...\n\n...\n");
    assert_eq!(line, 2);
    // A blank at the end of a row is an unknown character, counted in characters.
    let (line, column, problem, _) = text_error("é\n");
    assert_eq!((line, column, problem), (1, 1, TextProblem::UnknownChar('é')));
    let (_, column, _, _) = text_error("..# \n");
    assert_eq!(column, 4);
}

#[test]
fn empty_text_and_non_utf8_and_paths_that_are_no_files() {
    let d = dir();
    let empty = write(d.path(), "empty.map", b"; only a comment\n");
    assert!(matches!(read_map(&empty), Err(FormatError::EmptyMap { .. })));
    let latin1 = write(d.path(), "latin1.map", b"...\n.\xe9.\n");
    match read_map(&latin1) {
        Err(FormatError::NotUtf8 { line, column, .. }) => assert_eq!((line, column), (2, 2)),
        other => panic!("expected NotUtf8, got {other:?}"),
    }
    let folder = d.path().join("folder.map");
    std::fs::create_dir(&folder).expect("mkdir");
    assert!(matches!(read_map(&folder), Err(FormatError::IsDirectory { .. })));
    let missing = d.path().join("missing.npy");
    let err = read_map(&missing).expect_err("missing");
    assert!(matches!(err, FormatError::NotFound { .. }));
    assert!(err.to_string().contains("missing.npy"));
    assert!(matches!(read_map(Path::new("map.txt")), Err(FormatError::UnknownExtension { .. })));
}

// ---------- PNG ----------

#[test]
fn png_unknown_colour_names_pixel_and_cell() {
    let d = dir();
    let mut img = image::RgbImage::from_pixel(3, 2, image::Rgb([255, 255, 255]));
    img.put_pixel(2, 0, image::Rgb([10, 200, 10]));
    let p = d.path().join("odd.png");
    img.save(&p).expect("save");
    match read_map(&p) {
        Err(FormatError::UnknownColour { px, py, cell, rgb, .. }) => {
            // Pixel row 0 is the top row of the map, y = h − 1 = 1.
            assert_eq!((px, py, cell, rgb), (2, 0, Cell::new(2, 1), [10, 200, 10]));
        }
        other => panic!("expected UnknownColour, got {other:?}"),
    }
}

#[test]
fn png_colours_and_orientation() {
    let d = dir();
    let mut img = image::RgbImage::new(2, 2);
    img.put_pixel(0, 0, image::Rgb([0, 0, 0]));
    img.put_pixel(1, 0, image::Rgb([255, 0, 0]));
    img.put_pixel(0, 1, image::Rgb([128, 128, 128]));
    img.put_pixel(1, 1, image::Rgb([255, 255, 255]));
    let p = d.path().join("four.png");
    img.save(&p).expect("save");
    let m = read_categorical(&p).expect("valid");
    assert_eq!(*m.get(Cell::new(0, 1)), State::Occupied);
    assert_eq!(*m.get(Cell::new(1, 1)), State::Conflict);
    assert_eq!(*m.get(Cell::new(0, 0)), State::Unknown);
    assert_eq!(*m.get(Cell::new(1, 0)), State::Empty);
}

#[test]
fn broken_png_is_an_error() {
    let d = dir();
    let p = write(d.path(), "broken.png", b"\x89PNG\r\n\x1a\nnot really");
    let err = read_map(&p).expect_err("broken");
    assert!(matches!(err, FormatError::Png { .. }));
    assert!(err.to_string().contains("broken.png"));
}

// ---------- ROS YAML + PGM ----------

fn ros_yaml(image: &str, extra: &str) -> String {
    format!("image: {image}\nresolution: 0.05\norigin: [-1.0, -2.5, 0.0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n{extra}")
}

#[test]
fn ros_trinary_thresholds_as_map_server() {
    let d = dir();
    // p = (255 − v)/255: 0 → 1 (o), 254 → 0.004 (e), 205 → 0.196 (Θ: map_saver's unknown grey),
    // 89 → 0.651 (o), 90 → 0.647 (between the thresholds, observed: ∅), 206 → 0.192 (e).
    write(d.path(), "a.pgm", b"P2\n# by hand\n3 2\n255\n0 254 205\n89 90 206\n");
    let y = write(d.path(), "a.yaml", ros_yaml("a.pgm", "negate: 0\nmode: trinary\n").as_bytes());
    assert_eq!(
        read_categorical(&y).expect("valid"),
        // Bottom row first: the file's second row is y = 0.
        categorical(3, 2, vec![2, 0, 1, 2, 1, 3])
    );
    // negate: p = v/255, so white is occupied: 89 → 0.349 and 90 → 0.353 are ∅,
    // 206 → 0.808 and 254 → 0.996 and 205 → 0.804 are o, 0 → 0 is e.
    let n = write(d.path(), "n.yaml", ros_yaml("a.pgm", "negate: 1\n").as_bytes());
    assert_eq!(read_categorical(&n).expect("valid"), categorical(3, 2, vec![0, 0, 2, 1, 2, 2]));
}

#[test]
fn ros_sixteen_bit_binary_pgm() {
    let d = dir();
    let mut pgm = b"P5\n2 1\n65535\n".to_vec();
    pgm.extend_from_slice(&[0x00, 0x00, 0xff, 0xff]);
    write(d.path(), "w.pgm", &pgm);
    let y = write(d.path(), "w.yaml", ros_yaml("w.pgm", "negate: false\n").as_bytes());
    assert_eq!(read_categorical(&y).expect("valid"), categorical(2, 1, vec![2, 1]));
}

#[test]
fn ros_yaml_in_every_yaml_style_gives_the_same_map() {
    // Flow style (map_server's own files), PyYAML's `yaml.dump` (sorted keys, block lists)
    // and one flow mapping: the same map, frame included.
    let d = dir();
    write(d.path(), "a.pgm", b"P2\n3 2\n255\n0 254 205\n89 90 206\n");
    let flow = write(d.path(), "flow.yaml", ros_yaml("a.pgm", "negate: 0\n").as_bytes());
    let block = "free_thresh: 0.196\nimage: a.pgm\nnegate: 0\noccupied_thresh: 0.65\norigin:\n- -1.0\n- -2.5\n- 0.0\nresolution: 0.05\n";
    let block = write(d.path(), "block.yaml", block.as_bytes());
    let mapping = "{image: a.pgm, resolution: 0.05, origin: [-1.0, -2.5, 0.0], negate: 0, occupied_thresh: 0.65, free_thresh: 0.196}\n";
    let mapping = write(d.path(), "mapping.yaml", mapping.as_bytes());
    let want = read_categorical(&flow).expect("flow style");
    let frame = gridlore::format::read_frame(&flow, want.width(), want.height()).expect("frame");
    for y in [&block, &mapping] {
        assert_eq!(read_categorical(y).expect("valid"), want, "{}", y.display());
        assert_eq!(gridlore::format::read_frame(y, want.width(), want.height()).expect("frame"), frame);
    }
    assert!(frame.is_some());
}

#[test]
fn ros_yaml_problems_name_the_line() {
    let d = dir();
    write(d.path(), "a.pgm", b"P2 1 1 255 0\n");
    let cases: [(&str, usize, YamlProblem); 3] = [
        (
            "image: a.pgm\nresolution: fine\n",
            2,
            YamlProblem::BadValue { key: "resolution", value: "fine".into(), expected: "a number" },
        ),
        ("image: a.pgm\njust text\n", 2, YamlProblem::NotKeyValue),
        (&ros_yaml("a.pgm", "negate: 0\nmode: graded\n"), 7, YamlProblem::UnsupportedMode("graded".into())),
    ];
    for (text, want_line, want) in cases {
        let y = write(d.path(), "bad.yaml", text.as_bytes());
        match read_map(&y) {
            Err(FormatError::Yaml { line, problem, .. }) => {
                assert_eq!((line, problem), (want_line, want))
            }
            other => panic!("expected a YAML error, got {other:?}"),
        }
    }
    let y = write(d.path(), "nonegate.yaml", ros_yaml("a.pgm", "").as_bytes());
    match read_map(&y) {
        Err(FormatError::Ros { problem, .. }) => {
            assert_eq!(problem, YamlProblem::MissingKey("negate"))
        }
        other => panic!("expected a missing key, got {other:?}"),
    }
    let y = write(d.path(), "noimage.yaml", ros_yaml("gone.pgm", "negate: 0\n").as_bytes());
    let err = read_map(&y).expect_err("image missing");
    assert!(err.to_string().contains("gone.pgm"), "{err}");
}

#[test]
fn broken_pgm_is_an_error_naming_the_file() {
    let d = dir();
    write(d.path(), "t.pgm", b"P5\n4 4\n255\n\0\0\0");
    let y = write(d.path(), "t.yaml", ros_yaml("t.pgm", "negate: 0\n").as_bytes());
    match read_map(&y) {
        Err(FormatError::Pgm { path, problem }) => {
            assert!(path.ends_with("t.pgm"));
            assert_eq!(problem, PgmProblem::Truncated { expected: 16, found: 3 });
        }
        other => panic!("expected a PGM error, got {other:?}"),
    }
}

// ---------- npy ----------

/// A `.npy` file with any header dict and data, as numpy lays it out.
fn npy_bytes(dict: &str, data: &[u8]) -> Vec<u8> {
    let mut header = dict.to_string();
    while !(10 + header.len() + 1).is_multiple_of(64) {
        header.push(' ');
    }
    header.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(data);
    out
}

fn dict(descr: &str, shape: &str) -> String {
    format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}")
}

/// A 2 × 1 map, file order top row first: top (0,1) = occupied-ish, bottom (0,0) = empty-ish.
const VALUES: [f64; 8] = [0.0, 0.25, 0.5, 0.25, 0.125, 0.625, 0.0, 0.25];

#[test]
fn npy_reads_float32_float64_and_both_byte_orders() {
    let d = dir();
    let encodings: [(&str, Vec<u8>); 4] = [
        ("<f8", VALUES.iter().flat_map(|v| v.to_le_bytes()).collect()),
        (">f8", VALUES.iter().flat_map(|v| v.to_be_bytes()).collect()),
        ("<f4", VALUES.iter().flat_map(|v| (*v as f32).to_le_bytes()).collect()),
        (">f4", VALUES.iter().flat_map(|v| (*v as f32).to_be_bytes()).collect()),
    ];
    for (descr, data) in encodings {
        let p = write(d.path(), "m.npy", &npy_bytes(&dict(descr, "(2, 1, 4)"), &data));
        let AnyMap::Mass(m) = read_map(&p).expect(descr) else { panic!("npy is a mass map") };
        assert_eq!((m.width(), m.height()), (1, 2));
        assert_eq!(m.get(Cell::new(0, 1)).0, [0.0, 0.25, 0.5, 0.25], "{descr}");
        assert_eq!(m.get(Cell::new(0, 0)).0, [0.125, 0.625, 0.0, 0.25], "{descr}");
    }
}

#[test]
fn float32_masses_summing_to_one_in_float32_are_accepted() {
    let d = dir();
    // 0.1 + 0.2 + 0.3 + 0.4 in float32 misses 1 by about 1e-8.
    let v: Vec<u8> = [0.1f32, 0.2, 0.3, 0.4].iter().flat_map(|v| v.to_le_bytes()).collect();
    let p = write(d.path(), "f.npy", &npy_bytes(&dict("<f4", "(1, 1, 4)"), &v));
    let m = read_mass(&p).expect("float32 precision is enough");
    assert!(m.cells()[0].validate().is_ok());
    assert!((m.cells()[0].0[3] - 0.4).abs() < 1e-7);
}

/// The same float32-rounded masses in a float64 file (what `a.astype(np.float64)` writes)
/// are accepted and rescaled; float64 values that are no float32 numbers are validated as they are.
#[test]
fn float64_masses_holding_float32_values_are_accepted() {
    let d = dir();
    let rounded: Vec<f64> = [0.1f32, 0.2, 0.3, 0.4].iter().map(|v| f64::from(*v)).collect();
    assert!((rounded.iter().sum::<f64>() - 1.0).abs() > 1e-9, "the float32 roundings miss 1");
    let v: Vec<u8> = rounded.iter().flat_map(|v| v.to_le_bytes()).collect();
    let p = write(d.path(), "f.npy", &npy_bytes(&dict("<f8", "(1, 1, 4)"), &v));
    let m = read_mass(&p).expect("float32 values in float64");
    assert!((m.cells()[0].0.iter().sum::<f64>() - 1.0).abs() <= 1e-12);
    let off: Vec<u8> = [0.1f64, 0.2, 0.3, 0.4000005].iter().flat_map(|v| v.to_le_bytes()).collect();
    let p = write(d.path(), "g.npy", &npy_bytes(&dict("<f8", "(1, 1, 4)"), &off));
    assert!(read_mass(&p).is_err(), "float64 values that are no float32 numbers are not rescaled");
}

fn npy_problem(bytes: &[u8]) -> NpyProblem {
    let d = dir();
    let p = write(d.path(), "bad.npy", bytes);
    match read_map(&p) {
        Err(FormatError::Npy { problem, path }) => {
            assert!(path.ends_with("bad.npy"));
            problem
        }
        other => panic!("expected an npy error, got {other:?}"),
    }
}

#[test]
fn npy_shape_dtype_and_length_problems() {
    let data: Vec<u8> = VALUES.iter().flat_map(|v| v.to_le_bytes()).collect();
    assert_eq!(
        npy_problem(&npy_bytes(&dict("<f8", "(2, 1, 4)"), &data[..40])),
        NpyProblem::Truncated { expected: 64, found: 40 }
    );
    assert_eq!(npy_problem(&npy_bytes(&dict("<f8", "(1, 1, 4)"), &data)), NpyProblem::TrailingBytes { extra: 32 });
    assert_eq!(npy_problem(&npy_bytes(&dict("<f8", "(2, 4)"), &data)), NpyProblem::BadShape(vec![2, 4]));
    assert_eq!(npy_problem(&npy_bytes(&dict("<f8", "(1, 2, 3)"), &data[..48])), NpyProblem::BadShape(vec![1, 2, 3]));
    assert_eq!(npy_problem(&npy_bytes(&dict("<i8", "(2, 1, 4)"), &data)), NpyProblem::BadDtype("<i8".into()));
    assert_eq!(
        npy_problem(&npy_bytes("{'descr': '<f8', 'fortran_order': True, 'shape': (2, 1, 4), }", &data)),
        NpyProblem::FortranOrder
    );
    assert_eq!(npy_problem(b"PK\x03\x04 a zip file"), NpyProblem::BadMagic);
    assert_eq!(npy_problem(b"\x93NUMPY\x01\x00\x40\x00{'descr'"), NpyProblem::TruncatedHeader);
    assert!(matches!(npy_problem(&npy_bytes("{'descr': '<f8', 'shape': (2, 1, 4)", &data)), NpyProblem::BadHeader(_)));
}

#[test]
fn invalid_masses_name_the_cell() {
    let d = dir();
    // 3 wide, 2 high; file row 0 is y = 1. Break cell (2, 0): the last cell of the file.
    let mut cells = [[0.0, 0.5, 0.5, 0.0]; 6];
    type Check = fn(&MassError) -> bool;
    let cases: [([f64; 4], Check); 3] = [
        ([f64::NAN, 0.5, 0.5, 0.0], |e| matches!(e, MassError::NotANumber(State::Conflict))),
        ([0.0, 1.5, -0.5, 0.0], |e| matches!(e, MassError::Negative(State::Occupied, _))),
        ([0.0, 0.5, 0.5, 1e-6], |e| matches!(e, MassError::BadSum(_))),
    ];
    for (bad, is_expected) in cases {
        cells[5] = bad;
        let data: Vec<u8> = cells.iter().flatten().flat_map(|v| v.to_le_bytes()).collect();
        let p = write(d.path(), "m.npy", &npy_bytes(&dict("<f8", "(2, 3, 4)"), &data));
        match read_map(&p) {
            Err(FormatError::BadMass { cell, problem, path }) => {
                assert_eq!(cell, Cell::new(2, 0));
                assert!(is_expected(&problem), "{problem:?}");
                assert!(path.ends_with("m.npy"));
            }
            other => panic!("expected BadMass, got {other:?}"),
        }
    }
}

#[test]
fn npy_written_with_numpy_layout() {
    let d = dir();
    let map = Grid::from_cells(1, 2, vec![Mass::new(0.125, 0.625, 0.0, 0.25), Mass::new(0.0, 0.25, 0.5, 0.25)])
        .expect("shape");
    let p = d.path().join("m.npy");
    write_mass(&p, &map, None).expect("write");
    let data: Vec<u8> = VALUES.iter().flat_map(|v| v.to_le_bytes()).collect();
    let expected = npy_bytes(&dict("<f8", "(2, 1, 4)"), &data);
    assert_eq!(std::fs::read(&p).expect("read"), expected);
}

/// A picture whose RGB pixels need more than the image crate's default 512 MB
/// allocation limit (13500² × 3 B = 547 MB, above 512 MiB) is read like any other.
#[test]
fn pictures_above_the_image_crates_default_limit_are_read() {
    use image::codecs::png::{CompressionType, FilterType, PngEncoder};
    use image::ImageEncoder;
    let side = 13_500u32;
    let grey: Vec<u8> = vec![128; side as usize * side as usize * 3];
    let mut png = Vec::new();
    PngEncoder::new_with_quality(&mut png, CompressionType::Fast, FilterType::NoFilter)
        .write_image(&grey, side, side, image::ExtendedColorType::Rgb8)
        .expect("encode");
    drop(grey);
    let d = dir();
    let path = write(d.path(), "big.png", &png);
    let map = read_categorical(&path).expect("a big picture reads");
    assert_eq!((map.width(), map.height()), (side, side));
    assert!(map.cells().iter().all(|s| *s == State::Unknown));
}
