//! Signals end work cleanly, also on a busy machine: `fuse` writing a large
//! `.npy` is killed with SIGINT or SIGTERM at several moments, and the file
//! at the output path is then either the previous file, byte for byte, or a
//! complete valid new one, with no temporary file left beside it; a solve
//! with several threads ends soon after the signal. Both tests run while
//! busy loops keep every core loaded (two per core), as on a shared CI machine.

use gridlore::format::{read_mass, write_categorical, write_mass};
use gridlore::map::{Grid, Mass, State};
use std::ffi::OsStr;
use std::os::unix::process::ExitStatusExt;
use std::process::{Command, ExitStatus};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Two busy loops per core until dropped.
struct Load {
    stop: Arc<AtomicBool>,
    threads: Vec<std::thread::JoinHandle<()>>,
}

impl Load {
    fn start() -> Load {
        let stop = Arc::new(AtomicBool::new(false));
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let threads = (0..2 * cores)
            .map(|_| {
                let stop = Arc::clone(&stop);
                std::thread::spawn(move || {
                    let mut x = 1u64;
                    while !stop.load(Ordering::Relaxed) {
                        x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
                    }
                })
            })
            .collect();
        Load { stop, threads }
    }
}

impl Drop for Load {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

/// True when the process ended because of `signal`: through gridlore's
/// handler (exit 128 + n), or, for a signal that came before the handler was
/// installed (nothing written yet), by the signal itself, which shells report
/// as the same 128 + n.
fn ended_by(status: ExitStatus, signal: &str) -> bool {
    let n = match signal {
        "INT" => 2,
        "HUP" => 1,
        _ => 15,
    };
    status.code() == Some(128 + n) || status.signal() == Some(n)
}

/// `gridlore ARGS` running with its output streams discarded.
fn spawn_quiet<I, S>(args: I) -> std::process::Child
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    Command::new(env!("CARGO_BIN_EXE_gridlore"))
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("spawn")
}

/// Sends `SIG<signal>` to `child` with kill(1).
fn send(signal: &str, child: &std::process::Child) {
    let sent = Command::new("kill").arg(format!("-{signal}")).arg(child.id().to_string()).status();
    assert!(sent.is_ok(), "kill -{signal} could not run");
}

/// The temporary files left in `dir`.
fn temporary_files(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

#[test]
fn killed_writes_leave_the_old_file_or_a_complete_new_one() {
    let _load = Load::start();
    let dir = tempfile::tempdir().expect("tempdir");
    // 1200 × 1200 cells: 46 MB of float64 to read and to write.
    let input = dir.path().join("input.npy");
    write_mass(&input, &Grid::filled(1200, 1200, Mass([0.0, 0.5, 0.25, 0.25])), None).expect("input");
    let out = dir.path().join("fused.npy");
    let previous = Grid::filled(3, 2, Mass::categorical(State::Empty));
    let mut outcomes = Vec::new();
    for signal in ["INT", "TERM", "HUP"] {
        for delay_ms in [20u64, 120, 300, 600, 1200] {
            write_mass(&out, &previous, None).expect("previous output");
            let old = std::fs::read(&out).expect("read");
            let fuse = OsStr::new("fuse");
            let mut child =
                spawn_quiet([fuse, input.as_os_str(), input.as_os_str(), OsStr::new("-o"), out.as_os_str()]);
            std::thread::sleep(Duration::from_millis(delay_ms));
            send(signal, &child);
            let status = child.wait().expect("wait");
            let now = std::fs::read(&out).expect("the output path still holds a file");
            let replaced = if now == old {
                false
            } else {
                let m = read_mass(&out).unwrap_or_else(|e| panic!("SIG{signal} at {delay_ms} ms: broken output: {e}"));
                assert_eq!((m.width(), m.height()), (1200, 1200), "SIG{signal} at {delay_ms} ms");
                true
            };
            // Killed: 128 + SIGINT (2) = 130, 128 + SIGTERM (15) = 143, 128 + SIGHUP (1) = 129; or it had finished.
            let code = status.code();
            assert!(status.success() || ended_by(status, signal), "SIG{signal} at {delay_ms} ms: {status:?}");
            let leftovers = temporary_files(dir.path());
            assert!(leftovers.is_empty(), "SIG{signal} at {delay_ms} ms left {leftovers:?}");
            outcomes.push((signal, delay_ms, code, replaced));
        }
    }
    // The test means something only if some runs were cut off before the rename.
    let interrupted = outcomes.iter().filter(|(_, _, code, replaced)| *code != Some(0) && !replaced).count();
    assert!(interrupted > 0, "no run was interrupted before it wrote: {outcomes:?}");
}

#[test]
fn a_signal_ends_a_solve_with_many_threads_at_once() {
    let dir = tempfile::tempdir().expect("tempdir");
    // 1000² cells with long wall windows: about ten seconds of grounding and solving.
    let map = dir.path().join("big.map");
    let fused =
        gridlore::generate::synth::office(1000, 1000, 1, gridlore::generate::synth::Uncertainty::INTEL_LIKE).fused;
    write_categorical(&map, &fused, None).expect("map");
    let out = dir.path().join("derived.map");
    let _load = Load::start();
    let mut interrupted = 0;
    for (signal, delay_ms) in [("INT", 1500u64), ("TERM", 3000)] {
        let args = ["solve", "--set", "wall_len=23", "--threads", "2", "-o"].map(OsStr::new);
        let mut child = spawn_quiet(args.iter().copied().chain([out.as_os_str(), map.as_os_str()]));
        std::thread::sleep(Duration::from_millis(delay_ms));
        let sent = Instant::now();
        send(signal, &child);
        let status = child.wait().expect("wait");
        let latency = sent.elapsed();
        if status.success() {
            continue;
        }
        assert!(ended_by(status, signal), "SIG{signal} at {delay_ms} ms: {status:?}");
        // Within a second on an idle machine (a few ms measured); the bound leaves room for a loaded one.
        assert!(latency < Duration::from_secs(10), "SIG{signal}: ended {latency:?} after the signal");
        assert!(!out.exists(), "an interrupted solve wrote {}", out.display());
        interrupted += 1;
    }
    let leftovers = temporary_files(dir.path());
    assert!(leftovers.is_empty(), "left {leftovers:?}");
    assert!(interrupted > 0, "every solve finished before its signal");
}

#[test]
fn a_signal_removes_the_scratch_folder_of_a_benchmark() {
    let _load = Load::start();
    let base = tempfile::tempdir().expect("tempdir");
    let mut interrupted = 0;
    for signal in ["INT", "TERM", "HUP"] {
        // 2000² cells: two 128 MB map files are written into the scratch folder first.
        let bench = ["bench", "io", "--size", "2000", "--runs", "3", "--dir"].map(OsStr::new);
        let mut child = spawn_quiet(bench.iter().copied().chain([base.path().as_os_str()]));
        // Wait until the scratch folder exists, then signal.
        let start = Instant::now();
        while std::fs::read_dir(base.path()).expect("dir").next().is_none() && start.elapsed() < Duration::from_secs(20)
        {
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(Duration::from_millis(300));
        send(signal, &child);
        let status = child.wait().expect("wait");
        assert!(status.success() || ended_by(status, signal), "SIG{signal}: {status:?}");
        interrupted += usize::from(!status.success());
        let left: Vec<_> =
            std::fs::read_dir(base.path()).expect("dir").filter_map(|e| e.ok()).map(|e| e.path()).collect();
        assert!(left.is_empty(), "SIG{signal} left {left:?}");
    }
    assert!(interrupted > 0, "every benchmark finished before its signal");
}
