//! Outputs are atomic: `fuse` writing a large `.npy` is killed with SIGINT or
//! SIGTERM at several moments; the file at the output path is then either the
//! previous file, byte for byte, or a complete valid new one, and no
//! temporary file is left beside it.

use gridlore::format::{read_mass, write_mass};
use gridlore::map::{Grid, Mass, State};
use std::process::Command;
use std::time::Duration;

#[test]
fn killed_writes_leave_the_old_file_or_a_complete_new_one() {
    let dir = tempfile::tempdir().expect("tempdir");
    // 1200 × 1200 cells: 46 MB of float64 to read and to write.
    let input = dir.path().join("input.npy");
    write_mass(&input, &Grid::filled(1200, 1200, Mass([0.0, 0.5, 0.25, 0.25]))).expect("input");
    let out = dir.path().join("fused.npy");
    let previous = Grid::filled(3, 2, Mass::categorical(State::Empty));
    let mut outcomes = Vec::new();
    for signal in ["INT", "TERM"] {
        for delay_ms in [20u64, 120, 300, 600, 1200] {
            write_mass(&out, &previous).expect("previous output");
            let old = std::fs::read(&out).expect("read");
            let mut child = Command::new(env!("CARGO_BIN_EXE_gridlore"))
                .args(["fuse", input.to_str().expect("path"), input.to_str().expect("path"), "-o"])
                .arg(&out)
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .spawn()
                .expect("spawn");
            std::thread::sleep(Duration::from_millis(delay_ms));
            let killed = Command::new("kill").arg(format!("-{signal}")).arg(child.id().to_string()).status();
            let status = child.wait().expect("wait");
            assert!(killed.is_ok());
            let now = std::fs::read(&out).expect("the output path still holds a file");
            let replaced = if now == old {
                false
            } else {
                let m = read_mass(&out).unwrap_or_else(|e| panic!("SIG{signal} at {delay_ms} ms: broken output: {e}"));
                assert_eq!((m.width(), m.height()), (1200, 1200), "SIG{signal} at {delay_ms} ms");
                true
            };
            // Killed: 128 + SIGINT (2) = 130, 128 + SIGTERM (15) = 143; or it had finished.
            let code = status.code();
            assert!(matches!(code, Some(0 | 130 | 143)), "SIG{signal} at {delay_ms} ms: exit {code:?}");
            let leftovers: Vec<String> = std::fs::read_dir(dir.path())
                .expect("dir")
                .filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".tmp"))
                .collect();
            assert!(leftovers.is_empty(), "SIG{signal} at {delay_ms} ms left {leftovers:?}");
            outcomes.push((signal, delay_ms, code, replaced));
        }
    }
    // The test means something only if some runs were cut off before the rename.
    let interrupted = outcomes.iter().filter(|(_, _, code, replaced)| *code != Some(0) && !replaced).count();
    assert!(interrupted > 0, "no run was interrupted before it wrote: {outcomes:?}");
}
