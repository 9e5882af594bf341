//! One child process measured from the outside: wall-clock seconds, user +
//! system CPU seconds and peak resident memory, stopped at a deadline.
//!
//! The CPU time is read from Linux's `/proc/PID/stat` once the child has
//! exited but before it is reaped (`waitid` with `WNOWAIT`), so it is the
//! child's whole time, its threads and the children it waited for included.
//! The peak resident set (`VmHWM` of `/proc/PID/status`) is sampled while the
//! child runs, every [`POLL`]; a zombie has no memory left to show. Where
//! `/proc` is missing (not Linux) both are `None`.

use std::io::{self, Read};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// How often a running child is looked at.
pub const POLL: Duration = Duration::from_millis(10);

/// What one run of a child did.
#[derive(Clone, Debug)]
pub struct Finished {
    /// How it exited; `None` when it was killed at the deadline.
    pub status: Option<ExitStatus>,
    /// Its standard output.
    pub stdout: Vec<u8>,
    /// Its standard error, when captured (empty otherwise).
    pub stderr: Vec<u8>,
    /// Wall-clock seconds from start to exit (or to the kill).
    pub seconds: f64,
    /// User + system CPU seconds of the child and the children it waited for; `None` without `/proc`.
    pub cpu: Option<f64>,
    /// The largest `VmHWM` seen while it ran, in MiB; `None` when none was read.
    pub peak_mb: Option<f64>,
}

impl Finished {
    /// True when it was killed at the deadline.
    pub fn timed_out(&self) -> bool {
        self.status.is_none()
    }
}

/// Runs `cmd` with standard input closed and standard output captured
/// (standard error too when `capture_stderr`, else inherited), killing it
/// once `deadline` has passed.
///
/// # Errors
/// The command cannot be started or waited for.
pub fn run(cmd: &mut Command, deadline: Option<Duration>, capture_stderr: bool) -> io::Result<Finished> {
    cmd.stdin(Stdio::null()).stdout(Stdio::piped());
    if capture_stderr {
        cmd.stderr(Stdio::piped());
    }
    let t = Instant::now();
    let mut child = cmd.spawn()?;
    // Read while it runs: a child that prints more than a pipe holds (a
    // solver's `v` line of many variables) would otherwise block until the deadline.
    let stdout = child.stdout.take().map(drain);
    let stderr = child.stderr.take().map(drain);
    let pid = child.id();
    let mut peak: Option<u64> = None;
    let (status, cpu) = loop {
        if let Some(kb) = vm_hwm_kb(pid) {
            peak = Some(peak.map_or(kb, |p| p.max(kb)));
        }
        if let Some(done) = exited(&mut child)? {
            break done;
        }
        if deadline.is_some_and(|d| t.elapsed() > d) {
            // Its children too (an interpreter's solver process, a script's command), so that
            // none goes on taking a core from the next measurement.
            let family = descendants(pid);
            // An error here means it has just exited by itself: its end is read below all the same.
            let _ = child.kill();
            kill_all(&family);
            let (_, cpu) = wait_exited(&mut child)?;
            break (None, cpu);
        }
        std::thread::sleep(POLL);
    };
    let seconds = t.elapsed().as_secs_f64();
    // After a kill a surviving grandchild may still hold the pipes: what was printed is not waited for.
    let killed = status.is_none();
    let collect = |r: Option<std::thread::JoinHandle<Vec<u8>>>| {
        r.filter(|_| !killed).and_then(|r| r.join().ok()).unwrap_or_default()
    };
    Ok(Finished {
        status,
        stdout: collect(stdout),
        stderr: collect(stderr),
        seconds,
        cpu,
        peak_mb: peak.map(|kb| kb as f64 / 1024.0),
    })
}

fn drain(mut pipe: impl Read + Send + 'static) -> std::thread::JoinHandle<Vec<u8>> {
    std::thread::spawn(move || {
        let mut text = Vec::new();
        let _ = pipe.read_to_end(&mut text);
        text
    })
}

/// The processes below `pid` (children, their children...), from the parent
/// ids in `/proc/*/stat`; empty without `/proc`.
fn descendants(pid: u32) -> Vec<u32> {
    let Ok(entries) = std::fs::read_dir("/proc") else { return Vec::new() };
    let parents: Vec<(u32, u32)> = entries
        .filter_map(|e| {
            let p: u32 = e.ok()?.file_name().to_str()?.parse().ok()?;
            let stat = std::fs::read_to_string(format!("/proc/{p}/stat")).ok()?;
            let ppid = stat.get(stat.rfind(')')? + 1..)?.split_whitespace().nth(1)?.parse().ok()?;
            Some((p, ppid))
        })
        .collect();
    let mut found = vec![pid];
    let mut i = 0;
    while i < found.len() {
        let parent = found[i];
        found.extend(parents.iter().filter(|&&(_, pp)| pp == parent).map(|&(p, _)| p));
        i += 1;
    }
    found.remove(0);
    found
}

#[cfg(unix)]
fn kill_all(pids: &[u32]) {
    use rustix::process::{kill_process, Pid, Signal};
    for pid in pids.iter().filter_map(|&p| i32::try_from(p).ok().and_then(Pid::from_raw)) {
        // Gone already, or not ours any more: nothing to stop.
        let _ = kill_process(pid, Signal::KILL);
    }
}

#[cfg(not(unix))]
fn kill_all(_: &[u32]) {}

/// `VmHWM` of a running process, in KiB.
fn vm_hwm_kb(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    status.lines().find_map(|l| l.strip_prefix("VmHWM:"))?.trim().strip_suffix("kB")?.trim().parse().ok()
}

/// User + system CPU seconds of an exited, not yet reaped process and of its
/// reaped children, from `/proc/PID/stat` (fields 14–17, in clock ticks).
#[cfg(unix)]
fn cpu_of_zombie(pid: u32) -> Option<f64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name (field 2) is in parentheses and may hold spaces: count from after it.
    let fields: Vec<&str> = stat.get(stat.rfind(')')? + 1..)?.split_whitespace().collect();
    let ticks: u64 = fields.get(11..15)?.iter().map(|f| f.parse::<u64>().ok()).sum::<Option<u64>>()?;
    Some(ticks as f64 / rustix::param::clock_ticks_per_second() as f64)
}

/// The child's exit status and CPU seconds once it has exited (reaped then), `None` while it runs.
#[cfg(unix)]
fn exited(child: &mut Child) -> io::Result<Option<(Option<ExitStatus>, Option<f64>)>> {
    use rustix::process::{waitid, Pid, WaitId, WaitIdOptions};
    let pid = i32::try_from(child.id()).ok().and_then(Pid::from_raw);
    let Some(pid) = pid else { return Ok(child.try_wait()?.map(|s| (Some(s), None))) };
    let options = WaitIdOptions::EXITED | WaitIdOptions::NOHANG | WaitIdOptions::NOWAIT;
    match waitid(WaitId::Pid(pid), options) {
        Ok(Some(_)) => {
            let cpu = cpu_of_zombie(child.id());
            Ok(Some((Some(child.wait()?), cpu)))
        }
        Ok(None) => Ok(None),
        Err(e) => Err(e.into()),
    }
}

#[cfg(not(unix))]
fn exited(child: &mut Child) -> io::Result<Option<(Option<ExitStatus>, Option<f64>)>> {
    Ok(child.try_wait()?.map(|s| (Some(s), None)))
}

/// Waits for a killed child's end: its CPU seconds, then reaps it.
fn wait_exited(child: &mut Child) -> io::Result<(Option<ExitStatus>, Option<f64>)> {
    loop {
        if let Some(done) = exited(child)? {
            return Ok(done);
        }
        std::thread::sleep(Duration::from_millis(1));
    }
}

/// User + system CPU seconds of this process so far, all its threads included.
pub fn own_cpu_seconds() -> f64 {
    #[cfg(unix)]
    {
        let t = rustix::time::clock_gettime(rustix::time::ClockId::ProcessCPUTime);
        t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
    }
    #[cfg(not(unix))]
    {
        0.0
    }
}
