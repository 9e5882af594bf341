//! Outputs as a unit: every output path of a command is checked before the
//! work (distinct, folders exist, not an input), files that belong together
//! are replaced together or not at all, and a standard output or error that
//! cannot be written ends the command with exit 1, never a panic.

use crate::support::cli::gridlore;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn manifest(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn a_full_standard_output_or_error_is_exit_one_without_a_panic() {
    let map = manifest("examples/office.map");
    let truth = manifest("examples/office_truth.map");
    let rules = manifest("rules/office.rules");
    let m = s(&map);
    let cases: Vec<Vec<&str>> = vec![
        vec!["info", m],
        vec!["info", m, "--json"],
        vec!["rules"],
        vec!["check", s(&rules)],
        vec!["show"],
        vec!["solve", m],
        vec!["solve", m, "--json"],
        vec!["explain", m, "--cell", "3,3"],
        vec!["eval", "--input", m, "--derived", m, "--truth", s(&truth)],
        vec!["bench", "basic", "--seeds", "1"],
        vec!["completions", "bash"],
        vec!["man"],
        vec!["--help"],
        vec!["--version"],
        vec![],
    ];
    let full = || std::fs::OpenOptions::new().write(true).open("/dev/full").expect("/dev/full");
    for args in &cases {
        let o = Command::new(env!("CARGO_BIN_EXE_gridlore"))
            .args(args)
            .stdout(Stdio::from(full()))
            .stderr(Stdio::piped())
            .output()
            .expect("run");
        assert_eq!(o.status.code(), Some(1), "{args:?} to a full stdout: {}", stderr(&o));
        assert!(stderr(&o).contains("cannot write to standard output"), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{args:?}: {}", stderr(&o));
    }
    // An error reported to a full standard error: still exit 1.
    let o = Command::new(env!("CARGO_BIN_EXE_gridlore"))
        .args(["info", "does_not_exist.map"])
        .stdout(Stdio::null())
        .stderr(Stdio::from(full()))
        .output()
        .expect("run");
    assert_eq!(o.status.code(), Some(1));
}

#[test]
fn outputs_of_one_command_are_distinct_and_checked_before_the_work() {
    let d = tempfile::tempdir().expect("tempdir");
    let map = manifest("examples/fig1/fig1d.map");
    let wcnf = d.path().join("o.wcnf");
    // The same file twice.
    let o = gridlore(&["compile", s(&map), "-o", s(&wcnf), "--names", s(&wcnf)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("are the same file"), "{}", stderr(&o));
    assert!(!wcnf.exists());
    // Names into a missing folder: the WCNF written before stays as it was.
    std::fs::write(&wcnf, "old").expect("write");
    let o = gridlore(&["compile", s(&map), "-o", s(&wcnf), "--names", s(&d.path().join("nodir/n.txt"))]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&wcnf).expect("read"), "old");
    // Both written: the names file has one line per variable and the WCNF no `c var` comments.
    let names = d.path().join("n.txt");
    let o = gridlore(&["compile", s(&map), "-o", s(&wcnf), "--names", s(&names)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!std::fs::read_to_string(&wcnf).expect("wcnf").contains("c var"));
    assert!(std::fs::read_to_string(&names).expect("names").lines().count() > 0);
    // A ROS output whose YAML path is a folder: its image is not replaced.
    let yaml = d.path().join("x.yaml");
    std::fs::create_dir(&yaml).expect("mkdir");
    std::fs::write(d.path().join("x.pgm"), "old image").expect("write");
    let o = gridlore(&["solve", s(&map), "-o", s(&yaml)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(d.path().join("x.pgm")).expect("read"), "old image");
    // The truth and its picture at one path.
    let png = d.path().join("a.png");
    let o = gridlore(&["align", "--plan", "plan.png", "--map", s(&map), "-o", s(&png), "--picture", s(&png)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("are the same file"), "{}", stderr(&o));
    // A folder as an output prefix, with or without the slash.
    let out = d.path().join("out");
    std::fs::create_dir(&out).expect("mkdir");
    for prefix in [format!("{}/", out.display()), out.display().to_string()] {
        let o = gridlore(&["explain", s(&map), "--all", &prefix]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(stderr(&o).contains("is a folder, not a file prefix"), "{}", stderr(&o));
    }
    assert!(!d.path().join("out.json").exists() && !d.path().join("out.png").exists());
    assert_eq!(std::fs::read_dir(&out).expect("dir").count(), 0);
}

#[test]
fn outputs_that_name_one_file_in_other_spellings_are_refused() {
    let d = tempfile::tempdir().expect("tempdir");
    let map = manifest("examples/fig1/fig1d.map");
    std::fs::create_dir(d.path().join("sub")).expect("mkdir");
    let png = d.path().join("d.png");
    let spellings = [
        s(&png).to_string(),
        format!("{}/./d.png", d.path().display()),
        format!("{}/sub/../d.png", d.path().display()),
    ];
    for other in &spellings {
        let o = gridlore(&["solve", s(&map), "-o", s(&png), "--picture", other, "--scale", "3"]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(crate::support::cli::flat_text(&o).contains("arethesamefile"), "{}", stderr(&o));
        let npy = d.path().join("x.npy");
        let truth = other.replace("d.png", "x.npy");
        let o = gridlore(&["generate", "--size", "30", "-o", s(&npy), "--truth", &truth]);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(crate::support::cli::flat_text(&o).contains("arethesamefile"), "{}", stderr(&o));
    }
    assert_eq!(std::fs::read_dir(d.path()).expect("dir").count(), 1, "nothing written but the folder made");
}

#[test]
fn a_command_that_fails_on_one_output_replaces_none() {
    let d = tempfile::tempdir().expect("tempdir");
    let map = manifest("examples/fig1/fig1d.map");
    let kept = d.path().join("a.map");
    std::fs::write(&kept, "precious\n").expect("write");
    // The picture is a link to a device that is always full: written as a stream, it fails after the map is done.
    let full = d.path().join("b.png");
    std::os::unix::fs::symlink("/dev/full", &full).expect("link");
    let o = gridlore(&["solve", s(&map), "-o", s(&kept), "--picture", s(&full)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("No space left on device"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&kept).expect("read"), "precious\n");
    let left: Vec<String> = std::fs::read_dir(d.path())
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left.len(), 2, "no temporary file left: {left:?}");
    // With both outputs writable, both are replaced.
    let picture = d.path().join("c.png");
    let o = gridlore(&["solve", s(&map), "-o", s(&kept), "--picture", s(&picture)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(std::fs::read_to_string(&kept).expect("read"), "precious\n");
    assert!(picture.exists());
}

#[test]
fn every_map_output_streams_to_standard_output_as_format_colon_dash() {
    // `-o map:-`, `npy:-`, `png:-` give the bytes of the file `-o X.map` etc. would hold, and the
    // report goes to standard error so that the stream stays what it says it is.
    let d = tempfile::tempdir().expect("tempdir");
    for (stream, file) in [("map:-", "d.map"), ("npy:-", "d.npy"), ("png:-", "d.png")] {
        let path = d.path().join(file);
        let to_file = gridlore(&["solve", "examples/office.map", "-o", path.to_str().expect("utf-8")]);
        assert!(to_file.status.success());
        let streamed = gridlore(&["solve", "examples/office.map", "-o", stream]);
        assert!(streamed.status.success(), "{}", String::from_utf8_lossy(&streamed.stderr));
        assert_eq!(streamed.stdout, std::fs::read(&path).expect("written"), "{stream}");
        assert!(String::from_utf8_lossy(&streamed.stderr).contains("falsified weight"), "the report, on stderr");
    }
    let render = gridlore(&["render", "examples/office.map", "-o", "png:-", "--scale", "2", "--no-legend"]);
    let img = image::load_from_memory(&render.stdout).expect("a PNG on stdout");
    assert_eq!((img.width(), img.height()), (480, 360));
    for (args, code) in [
        (&["solve", "examples/office.map", "-o", "yaml:-"][..], "ros_to_stream"),
        (&["solve", "examples/office.map", "-o", "-"][..], "unknown_extension"),
    ] {
        let o = gridlore(args);
        assert_eq!(o.status.code(), Some(1));
        assert!(o.stdout.is_empty());
        assert!(String::from_utf8_lossy(&o.stderr).contains(code), "{args:?}");
    }
}

#[test]
fn compile_to_standard_output_is_nothing_but_wcnf() {
    // A MaxSAT solver reading the pipe must see WCNF only: the summary goes to stderr.
    let o = gridlore(&["compile", "examples/fig1/fig1d.map", "-o", "-"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).expect("utf-8");
    for line in text.lines() {
        let first = line.split_whitespace().next().unwrap_or("");
        assert!(first == "c" || first == "h" || first.parse::<u64>().is_ok(), "not WCNF: {line}");
    }
    assert!(String::from_utf8_lossy(&o.stderr).contains("wrote -"));
}
