//! `.npy` maps a window at a time: uint8 state codes, windows read that equal the
//! crop of a whole read bit for bit, and windowed writers whose files equal the
//! whole-map writers' byte for byte and never appear half-written.

use gridlore::format::npy::{self, NpyCodesWriter, NpyMassesWriter, NpyWindows};
use gridlore::format::{read_fused, read_map, AnyMap, FormatError, NpyProblem};
use gridlore::generate::rng::Rng;
use gridlore::map::{CategoricalMap, Cell, Grid, MapFrame, MapSource, Mass, MassMap, Rect, State};
use std::path::{Path, PathBuf};

/// A `.npy` file as numpy lays it out: the header dict padded to 64 bytes, then the data.
fn npy_bytes(descr: &str, shape: &str, data: &[u8]) -> Vec<u8> {
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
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

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).expect("write fixture");
    p
}

/// The codes of `cells` (bottom row first) in file order, top row first.
fn file_order<T: Copy>(w: u32, cells: &[T]) -> Vec<T> {
    cells.chunks(w as usize).rev().flatten().copied().collect()
}

/// Valid masses of every kind: random, one-hot, vacuous, and float32 numbers that miss 1.
fn random_mass(rng: &mut Rng) -> Mass {
    match rng.range(0, 5) {
        0 => Mass::categorical(State::from_mask(rng.range(0, 3) as u8)),
        1 => Mass::VACUOUS,
        2 => Mass([0.1f32, 0.2, 0.3, 0.4].map(f64::from)),
        _ => {
            let v = [rng.unit(), rng.unit(), rng.unit(), rng.unit() + 1e-3];
            let s: f64 = v.iter().sum();
            Mass(v.map(|x| x / s))
        }
    }
}

fn random_rect(rng: &mut Rng, w: u32, h: u32) -> Rect {
    let x0 = rng.range(0, u64::from(w) - 1) as u32;
    let y0 = rng.range(0, u64::from(h) - 1) as u32;
    let rw = rng.range(1, u64::from(w - x0)) as u32;
    let rh = rng.range(1, u64::from(h - y0)) as u32;
    Rect { x0, y0, w: rw, h: rh }
}

fn bits(m: &MassMap) -> Vec<[u64; 4]> {
    m.cells().iter().map(|c| c.0.map(f64::to_bits)).collect()
}

/// A random mass file in one of the four float encodings.
fn mass_file(dir: &Path, rng: &mut Rng, descr: &str, w: u32, h: u32) -> PathBuf {
    let cells: Vec<Mass> = (0..w * h).map(|_| random_mass(rng)).collect();
    let data: Vec<u8> = file_order(w, &cells)
        .iter()
        .flat_map(|m| m.0)
        .flat_map(|v| match descr {
            "<f8" => v.to_le_bytes().to_vec(),
            ">f8" => v.to_be_bytes().to_vec(),
            "<f4" => (v as f32).to_le_bytes().to_vec(),
            ">f4" => (v as f32).to_be_bytes().to_vec(),
            _ => unreachable!("a float dtype"),
        })
        .collect();
    write(dir, &format!("m{}.npy", &descr[1..]), &npy_bytes(descr, &format!("({h}, {w}, 4)"), &data))
}

fn random_states(rng: &mut Rng, w: u32, h: u32) -> CategoricalMap {
    Grid::from_cells(w, h, (0..w * h).map(|_| State::from_mask(rng.range(0, 3) as u8)).collect()).expect("shape")
}

#[test]
fn uint8_arrays_read_as_categorical_maps_in_every_spelling_of_the_dtype() {
    let d = tempfile::tempdir().expect("tempdir");
    // 3 wide, 2 high, top row first: `#.?` over `!.#`.
    let data = [2u8, 1, 3, 0, 1, 2];
    for descr in ["|u1", "<u1", ">u1", "=u1", "u1"] {
        let p = write(d.path(), "c.npy", &npy_bytes(descr, "(2, 3)", &data));
        let AnyMap::Categorical(m) = read_map(&p).expect(descr) else { panic!("{descr}: a categorical map") };
        assert_eq!(gridlore::format::to_text_map(&m), "#.?\n!.#\n", "{descr}");
        // As masses: one-hot.
        assert_eq!(*npy::read(&p).expect("masses").get(Cell::new(2, 1)), Mass::VACUOUS);
    }
    for (descr, shape, problem) in [
        ("|i1", "(2, 3)", NpyProblem::BadDtype("|i1".into())),
        ("|u1", "(1, 3, 2)", NpyProblem::BadCodesShape(vec![1, 3, 2])),
        ("<f8", "(2, 3)", NpyProblem::BadShape(vec![2, 3])),
    ] {
        let p = write(d.path(), "bad.npy", &npy_bytes(descr, shape, &data));
        match read_map(&p) {
            Err(FormatError::Npy { problem: found, .. }) => assert_eq!(found, problem, "{descr} {shape}"),
            other => panic!("{descr} {shape}: {other:?}"),
        }
    }
}

#[test]
fn codes_round_trip_and_are_one_byte_a_cell() {
    let d = tempfile::tempdir().expect("tempdir");
    let mut rng = Rng::new(7);
    let map = random_states(&mut rng, 37, 23);
    let p = d.path().join("c.npy");
    npy::write_codes(&p, &map, None).expect("write");
    let bytes = std::fs::read(&p).expect("read");
    let expected: Vec<u8> = file_order(37, map.cells()).iter().map(|s| s.mask()).collect();
    assert_eq!(bytes, npy_bytes("|u1", "(23, 37)", &expected), "numpy's layout, as numpy writes uint8");
    assert_eq!(read_map(&p).expect("read back"), AnyMap::Categorical(map.clone()));
    // The default for a categorical map written to `.npy` stays one-hot masses.
    let q = d.path().join("m.npy");
    gridlore::format::write_categorical(&q, &map, None).expect("write");
    assert_eq!(std::fs::metadata(&q).expect("meta").len(), 128 + 37 * 23 * 32);
    assert!(matches!(read_map(&q).expect("read"), AnyMap::Mass(_)));
}

#[test]
fn a_bad_code_names_the_file_the_cell_and_the_value() {
    let d = tempfile::tempdir().expect("tempdir");
    // 3 wide, 2 high; 9 at file row 1 (y = 0), column 1 and 200 at file row 0 (y = 1), column 2.
    let p = write(d.path(), "bad.npy", &npy_bytes("|u1", "(2, 3)", &[1, 1, 200, 3, 9, 0]));
    match read_map(&p) {
        Err(e @ FormatError::BadStateCode { .. }) => {
            let text = e.to_string();
            assert!(text.contains("bad.npy") && text.contains("cell (2,1)") && text.contains("200"), "{text}");
        }
        other => panic!("expected BadStateCode, got {other:?}"),
    }
    let windows = NpyWindows::open(&p).expect("the header is good");
    match windows.window(Rect { x0: 0, y0: 0, w: 2, h: 1 }) {
        Err(FormatError::BadStateCode { cell, value, .. }) => assert_eq!((cell, value), (Cell::new(1, 0), 9)),
        other => panic!("expected BadStateCode, got {other:?}"),
    }
    let good = windows.window(Rect { x0: 0, y0: 1, w: 2, h: 1 }).expect("no bad cell in this window");
    assert_eq!(good.map.cells(), &[State::Empty, State::Empty]);
}

/// Windows of random files, every float encoding and state codes, equal the crop of
/// the whole read: states, quantised evidence and masses, bit for bit.
#[test]
fn windows_equal_the_crop_of_the_whole_read() {
    let d = tempfile::tempdir().expect("tempdir");
    let mut rng = Rng::new(21);
    for round in 0..6 {
        for descr in ["<f8", ">f8", "<f4", ">f4", "|u1"] {
            let (w, h) = (rng.range(1, 45) as u32, rng.range(1, 45) as u32);
            let p = if descr == "|u1" {
                let map = random_states(&mut rng, w, h);
                let data: Vec<u8> = file_order(w, map.cells()).iter().map(|s| s.mask()).collect();
                write(d.path(), "c.npy", &npy_bytes(descr, &format!("({h}, {w})"), &data))
            } else {
                mass_file(d.path(), &mut rng, descr, w, h)
            };
            let (states, evidence) = read_fused(&p).expect("whole read");
            let masses = npy::read(&p).expect("whole read as masses");
            let windows = NpyWindows::open(&p).expect("open");
            assert_eq!((windows.width(), windows.height()), (w, h));
            assert_eq!(evidence.is_none(), descr == "|u1", "{descr}");
            for _ in 0..40 {
                let r = random_rect(&mut rng, w, h);
                let window = windows.window(r).expect("window");
                let context = format!("round {round}, {descr}, {w}×{h}, {r}");
                assert_eq!(window.map, states.crop(r), "{context}");
                assert_eq!(window.evidence, evidence.as_ref().map(|e| e.crop(r)), "{context}");
                assert_eq!(bits(&windows.masses(r).expect("masses")), bits(&masses.crop(r)), "{context}");
            }
            let all = windows.window(Rect::all(w, h)).expect("the whole map");
            assert_eq!(all.map, states);
        }
    }
}

#[test]
fn a_bad_mass_is_reported_by_the_windows_that_hold_it() {
    let d = tempfile::tempdir().expect("tempdir");
    let (w, h) = (6u32, 5u32);
    let mut cells = vec![Mass::VACUOUS; (w * h) as usize];
    // Cell (4, 1) of the map: index 1·6 + 4.
    cells[10] = Mass([0.5, 0.5, 0.5, 0.0]);
    let data: Vec<u8> = file_order(w, &cells).iter().flat_map(|m| m.0).flat_map(f64::to_le_bytes).collect();
    let p = write(d.path(), "m.npy", &npy_bytes("<f8", "(5, 6, 4)", &data));
    let windows = NpyWindows::open(&p).expect("open");
    for r in [Rect::all(w, h), Rect { x0: 4, y0: 1, w: 1, h: 1 }, Rect { x0: 2, y0: 0, w: 4, h: 3 }] {
        match windows.window(r) {
            Err(e @ FormatError::BadMass { cell: Cell { x: 4, y: 1 }, .. }) => {
                assert!(e.to_string().contains("m.npy"), "{e}");
            }
            other => panic!("{r}: expected BadMass at (4,1), got {other:?}"),
        }
    }
    assert!(windows.window(Rect { x0: 0, y0: 0, w: 4, h: 5 }).is_ok());
    assert!(windows.window(Rect { x0: 0, y0: 2, w: 6, h: 3 }).is_ok());
}

#[test]
fn windows_off_the_map_and_files_that_shrink_are_errors() {
    let d = tempfile::tempdir().expect("tempdir");
    let mut rng = Rng::new(3);
    let p = mass_file(d.path(), &mut rng, "<f8", 10, 8);
    let windows = NpyWindows::open(&p).expect("open");
    for r in
        [Rect { x0: 8, y0: 0, w: 3, h: 1 }, Rect { x0: 0, y0: 7, w: 1, h: 2 }, Rect { x0: u32::MAX, y0: 0, w: 2, h: 1 }]
    {
        assert!(matches!(windows.window(r), Err(FormatError::WindowOutside { .. })), "{r}");
    }
    assert!(windows.window(Rect { x0: 3, y0: 3, w: 0, h: 0 }).expect("an empty window").map.is_empty());
    // Cut after opening: the bottom rows are gone.
    let len = std::fs::metadata(&p).expect("meta").len();
    std::fs::OpenOptions::new().write(true).open(&p).expect("open").set_len(len - 10 * 32).expect("truncate");
    assert!(windows.window(Rect { x0: 0, y0: 1, w: 10, h: 7 }).is_ok(), "the rows still there");
    match windows.window(Rect { x0: 0, y0: 0, w: 10, h: 1 }) {
        Err(FormatError::Npy { problem: NpyProblem::Truncated { expected, found }, .. }) => {
            assert_eq!((expected, found), (10 * 8 * 32, 10 * 7 * 32));
        }
        other => panic!("expected Truncated, got {other:?}"),
    }
    // A file cut before opening is refused at once, as a whole read refuses it.
    assert!(matches!(NpyWindows::open(&p), Err(FormatError::Npy { problem: NpyProblem::Truncated { .. }, .. })));
}

/// Tiles of a random partition of the map, from the right column down, the last row first.
fn tiles(rng: &mut Rng, w: u32, h: u32) -> Vec<Rect> {
    let cuts = |rng: &mut Rng, n: u32| {
        let mut at = vec![0, n];
        for _ in 0..rng.range(0, 3) {
            at.push(rng.range(1, u64::from(n)) as u32);
        }
        at.sort_unstable();
        at.dedup();
        at
    };
    let (xs, ys) = (cuts(rng, w), cuts(rng, h));
    let mut out = Vec::new();
    for x in xs.windows(2).rev() {
        for y in ys.windows(2).rev() {
            out.push(Rect { x0: x[0], y0: y[0], w: x[1] - x[0], h: y[1] - y[0] });
        }
    }
    out
}

/// Tiles put from two threads and single cells patched over them give exactly the
/// bytes of the whole-map writers.
#[test]
fn windowed_writers_write_the_whole_writers_bytes() {
    let d = tempfile::tempdir().expect("tempdir");
    let mut rng = Rng::new(11);
    for round in 0..8 {
        let (w, h) = (rng.range(1, 40) as u32, rng.range(1, 40) as u32);
        let first = random_states(&mut rng, w, h);
        let patches: Vec<(Cell, State)> = (0..rng.range(0, 30))
            .map(|_| {
                let c = Cell::new(rng.range(0, u64::from(w) - 1) as u32, rng.range(0, u64::from(h) - 1) as u32);
                (c, State::from_mask(rng.range(0, 3) as u8))
            })
            .collect();
        let mut expected = first.clone();
        for (c, s) in &patches {
            *expected.get_mut(*c) = *s;
        }
        let parts = tiles(&mut rng, w, h);

        let codes = d.path().join("c.npy");
        let writer = NpyCodesWriter::create(&codes, w, h).expect("create");
        std::thread::scope(|s| {
            for half in parts.chunks(parts.len().div_ceil(2)) {
                let (writer, first) = (&writer, &first);
                s.spawn(move || half.iter().for_each(|r| writer.put(*r, &first.crop(*r)).expect("put")));
            }
        });
        writer.put_cells(&patches).expect("patches");
        writer.finish(None).expect("finish");
        let whole = d.path().join("whole_c.npy");
        npy::write_codes(&whole, &expected, None).expect("whole");
        assert_eq!(std::fs::read(&codes).expect("c"), std::fs::read(&whole).expect("w"), "round {round}");

        let fused: MassMap =
            Grid::from_cells(w, h, (0..w * h).map(|_| random_mass(&mut rng)).collect()).expect("shape");
        let mass_patches: Vec<(Cell, Mass)> = patches.iter().map(|(c, s)| (*c, Mass::categorical(*s))).collect();
        let mut expected = fused.clone();
        for (c, m) in &mass_patches {
            *expected.get_mut(*c) = *m;
        }
        let masses = d.path().join("m.npy");
        let writer = NpyMassesWriter::create(&masses, w, h).expect("create");
        for r in &parts {
            writer.put(*r, &fused.crop(*r)).expect("put");
        }
        writer.put_cells(&mass_patches).expect("patches");
        writer.finish(None).expect("finish");
        let whole = d.path().join("whole_m.npy");
        npy::write(&whole, &expected, None).expect("whole");
        assert_eq!(std::fs::read(&masses).expect("m"), std::fs::read(&whole).expect("w"), "round {round}");
    }
}

/// The names in a folder.
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).expect("dir").map(|e| e.expect("entry").file_name().to_string_lossy().into()).collect();
    names.sort();
    names
}

#[test]
fn nothing_half_written_appears_under_the_outputs_name() {
    let d = tempfile::tempdir().expect("tempdir");
    let out = d.path().join("out.npy");
    std::fs::write(&out, b"previous").expect("previous");
    let map = Grid::filled(8, 6, State::Occupied);
    // Dropped before `finish`: the temporary file goes, the previous file stays.
    let writer = NpyCodesWriter::create(&out, 8, 6).expect("create");
    writer.put(Rect::all(8, 6), &map).expect("put");
    assert_eq!(names(d.path()).len(), 2, "the temporary file lies beside the output");
    drop(writer);
    assert_eq!(names(d.path()), ["out.npy"]);
    assert_eq!(std::fs::read(&out).expect("read"), b"previous");
    // Windows that leave a cell unwritten: `finish` names it and removes the temporary file.
    let writer = NpyMassesWriter::create(&out, 8, 6).expect("create");
    writer.put(Rect { x0: 0, y0: 0, w: 8, h: 3 }, &Grid::filled(8, 3, Mass::VACUOUS)).expect("put");
    writer.put(Rect { x0: 0, y0: 3, w: 5, h: 3 }, &Grid::filled(5, 3, Mass::VACUOUS)).expect("put");
    writer.put_cells(&[(Cell::new(5, 3), Mass::VACUOUS)]).expect("a patch covers nothing");
    match writer.finish(None) {
        Err(e @ FormatError::NotCovered { cell: Cell { x: 5, y: 3 }, .. }) => {
            assert!(e.to_string().contains("out.npy"), "{e}")
        }
        other => panic!("expected NotCovered at (5,3), got {other:?}"),
    }
    assert_eq!(names(d.path()), ["out.npy"]);
    assert_eq!(std::fs::read(&out).expect("read"), b"previous");
    // Windows that do not fit.
    let writer = NpyCodesWriter::create(&out, 8, 6).expect("create");
    assert!(matches!(
        writer.put(Rect { x0: 4, y0: 0, w: 5, h: 1 }, &Grid::filled(5, 1, State::Empty)),
        Err(FormatError::WindowOutside { .. })
    ));
    assert!(matches!(
        writer.put(Rect { x0: 0, y0: 0, w: 2, h: 2 }, &Grid::filled(3, 2, State::Empty)),
        Err(FormatError::WindowSize { .. })
    ));
    assert!(matches!(writer.put_cells(&[(Cell::new(0, 6), State::Empty)]), Err(FormatError::WindowOutside { .. })));
}

#[test]
fn windowed_outputs_need_a_regular_file_and_follow_links() {
    let d = tempfile::tempdir().expect("tempdir");
    for stream in ["-", "/dev/null"] {
        assert!(
            matches!(NpyCodesWriter::create(Path::new(stream), 2, 2), Err(FormatError::NeedsRegularFile { .. })),
            "{stream}"
        );
    }
    assert!(matches!(
        NpyCodesWriter::create(&d.path().join("no/such/folder/c.npy"), 2, 2),
        Err(FormatError::Write { .. })
    ));
    assert!(matches!(NpyCodesWriter::create(&d.path().join("c.npy"), 0, 2), Err(FormatError::EmptyMap { .. })));
    // A link: its target is replaced and the link stays; the frame's sidecar comes with the map.
    let target = d.path().join("target.npy");
    std::fs::write(&target, b"old").expect("old");
    let link = d.path().join("link.npy");
    std::os::unix::fs::symlink("target.npy", &link).expect("symlink");
    let map = Grid::filled(3, 2, State::Unknown);
    let writer = NpyCodesWriter::create(&link, 3, 2).expect("create");
    writer.put(Rect::all(3, 2), &map).expect("put");
    let frame = MapFrame { resolution: 0.05, origin: [1.0, 2.0, 0.0] };
    writer.finish(Some(&frame)).expect("finish");
    assert!(std::fs::symlink_metadata(&link).expect("link").file_type().is_symlink());
    assert_eq!(read_map(&target).expect("read"), AnyMap::Categorical(map));
    assert_eq!(gridlore::format::read_frame(&link, 3, 2).expect("frame"), Some(frame));
    assert_eq!(names(d.path()), ["link.frame.json", "link.npy", "target.npy"]);
}

/// Offsets past 4 GiB, in sparse files that take no disk: a 70,000² map of state
/// codes (4.9 GB) and a 20,000² map of masses (12.8 GB), read at their far corners.
#[test]
fn windows_of_files_larger_than_four_gibibytes_are_read_where_they_lie() {
    use std::os::unix::fs::FileExt;
    let d = tempfile::tempdir().expect("tempdir");
    let sparse = |name: &str, header: Vec<u8>, data_len: u64| {
        let p = d.path().join(name);
        let file = std::fs::File::create(&p).expect("create");
        file.write_all_at(&header, 0).expect("header");
        file.set_len(header.len() as u64 + data_len).expect("size");
        (p, file, header.len() as u64)
    };
    let (w, h) = (70_000u32, 70_000u32);
    let (p, file, start) = sparse("codes.npy", npy_bytes("|u1", "(70000, 70000)", &[]), u64::from(w) * u64::from(h));
    // The file's last byte is cell (w − 1, 0), its first cell (0, h − 1).
    file.write_all_at(&[2], start + u64::from(w) * u64::from(h) - 1).expect("corner");
    file.write_all_at(&[1], start).expect("corner");
    let windows = NpyWindows::open(&p).expect("open");
    let corner = windows.window(Rect { x0: w - 3, y0: 0, w: 3, h: 2 }).expect("window");
    assert_eq!(corner.map.row(0), &[State::Conflict, State::Conflict, State::Occupied]);
    assert_eq!(corner.map.row(1), &[State::Conflict; 3]);
    let top = windows.window(Rect { x0: 0, y0: h - 1, w: 2, h: 1 }).expect("window");
    assert_eq!(top.map.cells(), &[State::Empty, State::Conflict]);

    let (w, h) = (20_000u32, 20_000u32);
    let len = u64::from(w) * u64::from(h) * 32;
    let (p, file, start) = sparse("masses.npy", npy_bytes("<f8", "(20000, 20000, 4)", &[]), len);
    let occupied: Vec<u8> = Mass::categorical(State::Occupied).0.iter().flat_map(|v| v.to_le_bytes()).collect();
    file.write_all_at(&occupied, start + len - 32).expect("corner");
    let windows = NpyWindows::open(&p).expect("open");
    let cell = windows.window(Rect { x0: w - 1, y0: 0, w: 1, h: 1 }).expect("the corner holds masses");
    assert_eq!(cell.map.cells(), &[State::Occupied]);
    // Its neighbour holds zeros, which sum to 0: the error names that cell.
    match windows.window(Rect { x0: w - 2, y0: 0, w: 2, h: 1 }) {
        Err(FormatError::BadMass { cell, .. }) => assert_eq!(cell, Cell::new(w - 2, 0)),
        other => panic!("expected BadMass, got {other:?}"),
    }
}
