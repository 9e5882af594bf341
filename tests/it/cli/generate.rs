//! `gridlore generate` end to end: a synthetic office as uint8 state codes (or
//! masses, or any map format), its truth, the same bytes for the same seed, and
//! a map that the other commands read.

use crate::support::cli::{arg as s, flat_text, gridlore, succeed as run};
use gridlore::format::{read_map, AnyMap};
use gridlore::map::State;

#[test]
fn generate_writes_state_codes_and_the_truth_deterministically() {
    let d = tempfile::tempdir().expect("tempdir");
    let (fused, truth) = (d.path().join("g.npy"), d.path().join("t.npy"));
    let report = run(&["generate", "--size", "120x90", "--seed", "5", "-o", &s(&fused), "--truth", &s(&truth)]);
    assert!(String::from_utf8_lossy(&report.stdout).contains("120 × 90 office, seed 5"));
    // One byte a cell after the 128-byte header.
    assert_eq!(std::fs::metadata(&fused).expect("meta").len(), 128 + 120 * 90);
    let AnyMap::Categorical(map) = read_map(&fused).expect("read") else { panic!("state codes are categorical") };
    let AnyMap::Categorical(t) = read_map(&truth).expect("read") else { panic!("state codes are categorical") };
    assert_eq!((map.width(), map.height()), (120, 90));
    let f = map.fractions();
    assert!(f.unknown > 0.1 && f.conflict > 0.03 && f.occupied > 0.02, "{f:?}");
    assert!(t.cells().iter().all(|s| s.is_fixed()), "the truth has only e and o");
    assert!(map.cells().iter().zip(t.cells()).all(|(m, t)| m.is_uncertain() || m == t), "fixed cells are true");

    // The same seed, the same bytes; another seed, another office.
    let again = d.path().join("again.npy");
    run(&["generate", "--size", "120x90", "--seed", "5", "-o", &s(&again)]);
    assert_eq!(std::fs::read(&again).expect("again"), std::fs::read(&fused).expect("fused"));
    run(&["generate", "--size", "120x90", "--seed", "6", "-o", &s(&again)]);
    assert_ne!(std::fs::read(&again).expect("again"), std::fs::read(&fused).expect("fused"));

    // Other formats hold the same map; --masses writes one-hot float64 masses.
    let text = d.path().join("g.map");
    run(&["generate", "--size", "120x90", "--seed", "5", "-o", &s(&text)]);
    assert_eq!(read_map(&text).expect("text"), AnyMap::Categorical(map.clone()));
    let masses = d.path().join("m.npy");
    run(&["generate", "--size", "120x90", "--seed", "5", "--masses", "-o", &s(&masses)]);
    assert_eq!(std::fs::metadata(&masses).expect("meta").len(), 128 + 120 * 90 * 32);
    assert_eq!(read_map(&masses).expect("masses").into_categorical(), map);
    // Standard output gets the same bytes, a band of rows at a time or not.
    for (flag, file) in [(None, &fused), (Some("--masses"), &masses)] {
        let mut argv = vec!["generate", "--size", "120x90", "--seed", "5", "-o", "npy:-"];
        argv.extend(flag);
        assert_eq!(run(&argv).stdout, std::fs::read(file).expect("file"), "{argv:?}");
    }
    // `none` leaves the truth as it is.
    run(&["generate", "--size", "120x90", "--seed", "5", "--uncertainty", "none", "-o", &s(&again)]);
    assert_eq!(read_map(&again).expect("none"), AnyMap::Categorical(t));
}

#[test]
fn a_generated_code_map_is_read_by_the_other_commands() {
    let d = tempfile::tempdir().expect("tempdir");
    let (codes, text) = (d.path().join("g.npy"), d.path().join("g.map"));
    run(&["generate", "--size", "60x50", "-o", &s(&codes)]);
    run(&["convert", &s(&codes), "-o", &s(&text)]);
    let info = run(&["info", &s(&codes)]);
    assert!(String::from_utf8_lossy(&info.stdout).contains("categorical map"));
    // Solving the codes and the text map derives the same map.
    let (a, b) = (d.path().join("a.map"), d.path().join("b.map"));
    run(&["solve", &s(&codes), "-o", &s(&a)]);
    run(&["solve", &s(&text), "-o", &s(&b)]);
    assert_eq!(std::fs::read(&a).expect("a"), std::fs::read(&b).expect("b"));
    // The rules settle cells, and the fixed cells stay as they are.
    let derived = gridlore::format::read_categorical(&a).expect("derived");
    let fused = gridlore::format::read_categorical(&codes).expect("fused");
    assert_ne!(derived, fused);
    assert!(fused.cells().iter().zip(derived.cells()).all(|(f, d)| !f.is_fixed() || f == d));
    let conflicts = |m: &gridlore::map::CategoricalMap| m.cells().iter().filter(|s| **s == State::Conflict).count();
    assert!(conflicts(&derived) < conflicts(&fused), "the rules resolve conflicts");
}

#[test]
fn generate_refuses_bad_sizes_and_memory_before_writing() {
    let d = tempfile::tempdir().expect("tempdir");
    let out = s(&d.path().join("g.npy"));
    for (args, code, needle) in [
        (vec!["--size", "0x10"], 2, "at least one cell"),
        (vec!["--size", "10by10"], 2, "WIDTHxHEIGHT"),
        (vec!["--size", "10", "--uncertainty", "0.5,0.5"], 2, "three fractions"),
        (vec!["--size", "4000x4000", "--max-memory", "1M"], 1, "--max-memory"),
    ] {
        let mut argv = vec!["generate", "-o", &out];
        argv.extend(args.iter().copied());
        let o = gridlore(&argv);
        assert_eq!(o.status.code(), Some(code), "{argv:?}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(flat_text(&o).contains(&needle.replace(' ', "")), "{argv:?}: {}", flat_text(&o));
        assert_eq!(std::fs::read_dir(d.path()).expect("dir").count(), 0, "{argv:?} wrote a file");
    }
    let o = gridlore(&["generate", "--size", "10", "-o", &out, "--truth", &out]);
    assert_eq!(o.status.code(), Some(1));
    let o = gridlore(&["generate", "--size", "10", "-o", &s(&d.path().join("g.txt"))]);
    assert_eq!(o.status.code(), Some(1));
    assert!(flat_text(&o).contains("g.txt"));
}
