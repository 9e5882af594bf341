//! Every numeric flag of every command at the edges of the number line: NaN,
//! ±inf, ±0, the smallest subnormal, 2^53 + 1, the i64 and u64 bounds and
//! beyond. Each run ends with exit 0, 1 or 2 (never a panic or an abort), and
//! a run that fails writes nothing. A run still going after its budget (a
//! huge but valid count) is stopped: it had not crashed.

use crate::support;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const EDGES: &[&str] = &[
    "NaN",
    "inf",
    "-inf",
    "0",
    "-0",
    "5e-324",
    "9007199254740993",
    "-9223372036854775808",
    "9223372036854775807",
    "18446744073709551615",
    "18446744073709551616",
    "1e308",
    "-1e308",
];

/// Commands, as argument lists with `{MAP}`-style placeholders, and their numeric flags.
const FLAGS: &[(&str, &[&str])] = &[
    ("solve {MAP} -o {OUT}/d.yaml", &["--timeout", "--threads", "--resolution", "--max-memory"]),
    ("compile {MAP} -o {OUT}/d.wcnf", &["--max-memory"]),
    ("maxsat {WCNF}", &["--timeout", "--threads"]),
    ("explain {MAP} --cell 1,1", &["--timeout", "--threads", "--max-memory"]),
    ("fuse {MAP} {MAP} -o {OUT}/f.npy", &["--resolution"]),
    ("categorize {MAP} -o {OUT}/c.yaml", &["--resolution"]),
    ("convert {MAP} -o {OUT}/c.yaml", &["--resolution"]),
    ("baseline {MAP} -o {OUT}/b.yaml", &["--resolution"]),
    ("render {MAP} -o {OUT}/r.png", &["--scale"]),
    (
        "map-log {LOG} -o {OUT}/m.npy",
        &[
            "--resolution",
            "--trim",
            "--margin",
            "--sensor-occupied",
            "--sensor-free",
            "--sensor-hit-thickness",
            "--sensor-min-range",
            "--sensor-max-range",
            "--sensor-no-return",
            "--sensor-free-cutoff",
            "--scan-discount",
            "--forgetting",
            "--max-memory",
        ],
    ),
    (
        "simulate --plan {PLAN} -o {OUT}/sim --waypoint-spacing 1.0 --clearance 0.3",
        &[
            "--resolution",
            "--plan-resolution",
            "--seed",
            "--range-noise",
            "--position-noise",
            "--heading-noise",
            "--clearance",
            "--waypoint-spacing",
            "--scan-spacing",
            "--sensor-max-range",
            "--scan-discount",
            "--max-memory",
        ],
    ),
    ("generate -o {OUT}/g.npy", &["--size", "--seed", "--max-memory"]),
    ("bench io --dir {OUT}/io", &["--size", "--runs"]),
    ("bench solve --sizes 20", &["--wall-len", "--runs", "--mono-timeout"]),
];

/// Small values for the flags not under test, so that valid runs are quick.
const QUICK: &[(&str, &str, &str)] = &[
    ("generate", "--size", "40x30"),
    ("bench io", "--size", "30"),
    ("bench io", "--runs", "1"),
    ("bench solve", "--runs", "1"),
    ("bench solve", "--mono-timeout", "1"),
];

/// How long one run may take before it is stopped (a valid huge count keeps working).
const BUDGET: Duration = Duration::from_secs(20);

/// Runs one case in `out`; a description of what went wrong, if anything.
fn run_case(argv: &[String], out: &Path) -> Option<String> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gridlore"))
        .args(argv)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    // Read stderr beside the wait, so that a long message cannot block the child.
    let mut pipe = child.stderr.take().expect("stderr");
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = std::io::Read::read_to_string(&mut pipe, &mut text);
        text
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break Some(status);
        }
        if start.elapsed() > BUDGET {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let stderr = reader.join().unwrap_or_default();
    let case = format!("gridlore {}", argv.join(" "));
    let Some(status) = status else {
        eprintln!("stopped after {BUDGET:?}: {case}");
        return None;
    };
    let code = status.code();
    if !matches!(code, Some(0..=2)) || stderr.contains("panicked") {
        Some(format!("{case}: {status:?}\n{stderr}"))
    } else if code != Some(0) && std::fs::read_dir(out).expect("dir").next().is_some() {
        Some(format!("{case}: failed with exit {code:?} but wrote files"))
    } else {
        None
    }
}

#[test]
fn numeric_flags_at_the_edges_never_crash() {
    let inputs = tempfile::tempdir().expect("tempdir");
    let bad = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad");
    let map = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/fig1/fig1d.map");
    let wcnf = inputs.path().join("tiny.wcnf");
    std::fs::write(&wcnf, "p wcnf 2 3 10\n10 1 2 0\n1 -1 0\n1 -2 0\n").expect("wcnf");
    let plan = support::write_room_plan(inputs.path(), 60, 50, 5);
    let fill = |a: &str, out: &Path| {
        a.replace("{MAP}", &map.display().to_string())
            .replace("{WCNF}", &wcnf.display().to_string())
            .replace("{LOG}", &bad.join("log_two_scans.log").display().to_string())
            .replace("{PLAN}", &plan.display().to_string())
            .replace("{OUT}", &out.display().to_string())
    };
    let mut cases = Vec::new();
    for (template, flags) in FLAGS {
        for flag in *flags {
            for value in EDGES {
                cases.push((*template, *flag, *value));
            }
        }
    }
    // Two workers: the runs are independent processes.
    let next = std::sync::atomic::AtomicUsize::new(0);
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(&(template, flag, value)) = cases.get(i) else { break };
                let out = tempfile::tempdir().expect("out dir");
                let mut argv: Vec<String> = template.split_whitespace().map(|a| fill(a, out.path())).collect();
                for (command, other, quick) in QUICK {
                    if template.starts_with(command) && *other != flag {
                        argv.push(format!("{other}={quick}"));
                    }
                }
                argv.push(format!("{flag}={value}"));
                if let Some(failure) = run_case(&argv, out.path()) {
                    failures.lock().expect("lock").push(failure);
                }
            });
        }
    });
    let failures = failures.into_inner().expect("lock");
    assert!(failures.is_empty(), "{} of {} runs failed:\n{}", failures.len(), cases.len(), failures.join("\n"));
}
