//! Determinism: the same inputs and flags give byte-identical outputs, run
//! after run and whatever `--threads` says.

use std::path::Path;
use std::process::Command;

const OFFICE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/office.map");

/// Runs gridlore with `{DIR}` in the arguments replaced by `dir`; its stdout.
fn run(dir: &Path, args: &[&str]) -> Vec<u8> {
    let args: Vec<String> = args.iter().map(|a| a.replace("{DIR}", &dir.display().to_string())).collect();
    let o = Command::new(env!("CARGO_BIN_EXE_gridlore")).args(&args).output().expect("run");
    assert!(o.status.success(), "gridlore {args:?}: {}", String::from_utf8_lossy(&o.stderr));
    o.stdout
}

/// The JSON summary without its timings.
fn without_seconds(stdout: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(stdout).expect("json");
    v.as_object_mut().expect("object").remove("seconds");
    v
}

/// The bytes of each named output file, in a fresh folder per run.
fn outputs(args: &[&str], files: &[&str]) -> (String, Vec<Vec<u8>>) {
    let dir = tempfile::tempdir().expect("tempdir");
    // Messages name the output folder, which differs from run to run.
    let stdout = String::from_utf8_lossy(&run(dir.path(), args)).replace(&dir.path().display().to_string(), "{DIR}");
    let bytes = files.iter().map(|f| std::fs::read(dir.path().join(f)).expect("output file")).collect();
    (stdout, bytes)
}

#[test]
fn solve_is_identical_across_runs_and_threads() {
    let mut results = Vec::new();
    for threads in ["1", "2", "4", "2"] {
        let args = ["solve", OFFICE, "--threads", threads, "--json", "-o", "{DIR}/d.map"];
        let (stdout, files) = outputs(&args, &["d.map"]);
        let (_, npy) = outputs(&["solve", OFFICE, "--threads", threads, "-o", "{DIR}/d.npy"], &["d.npy"]);
        results.push((without_seconds(&stdout), files, npy));
    }
    for r in &results[1..] {
        assert!(r == &results[0], "solve output differs between --threads values or runs");
    }
    // Not a vacuous comparison: the rules changed cells.
    assert!(results[0].0["changed_cells"].as_u64().expect("changed") > 0);
}

#[test]
fn explain_all_is_identical_across_runs_and_threads() {
    let first = outputs(&["explain", OFFICE, "--all", "{DIR}/why", "--threads", "1"], &["why.json", "why.png"]);
    for threads in ["2", "4"] {
        let again = outputs(&["explain", OFFICE, "--all", "{DIR}/why", "--threads", threads], &["why.json", "why.png"]);
        assert!(again.1 == first.1, "explain --all differs with --threads {threads}");
    }
    assert!(first.1[0].len() > 100, "explanations were written");
}

#[test]
fn compile_baseline_fuse_and_render_are_identical_across_runs() {
    let setup = tempfile::tempdir().expect("tempdir");
    let npy = setup.path().join("office.npy");
    run(setup.path(), &["convert", OFFICE, "-o", npy.to_str().expect("path")]);
    let other = setup.path().join("other.npy");
    run(setup.path(), &["baseline", OFFICE, "-o", other.to_str().expect("path")]);
    let (npy, other) = (npy.display().to_string(), other.display().to_string());
    let jobs: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec!["compile", OFFICE, "-o", "{DIR}/x.wcnf"], vec!["x.wcnf"]),
        (vec!["compile", OFFICE, "-o", "{DIR}/x.wcnf", "--names", "{DIR}/x.names"], vec!["x.wcnf", "x.names"]),
        (vec!["baseline", OFFICE, "-o", "{DIR}/b.map"], vec!["b.map"]),
        (vec!["fuse", &npy, &other, "-o", "{DIR}/f.npy"], vec!["f.npy"]),
        (vec!["render", OFFICE, "-o", "{DIR}/r.png"], vec!["r.png"]),
        (vec!["render", &npy, "-o", "{DIR}/m.png"], vec!["m.png"]),
    ];
    for (args, files) in jobs {
        let a = outputs(&args, &files);
        let b = outputs(&args, &files);
        assert!(a == b, "`gridlore {}` differs between runs", args.join(" "));
        assert!(a.1.iter().all(|f| !f.is_empty()));
    }
}
