//! Peak memory of one method run, from Linux's `/proc/self/status`.
//!
//! `VmHWM` is the peak resident set size (RSS) of the whole process. Before a
//! run we reset it to the current RSS (writing `5` to `/proc/self/clear_refs`,
//! Linux ≥ 4.0), so that afterwards `VmHWM` is the peak RSS *during* the run
//! and `VmHWM − VmRSS(before)` is how much the run raised it: the memory the
//! method itself needed at its peak. Where the reset is refused, the figure
//! is the increase of the process's lifetime peak, which is zero whenever an
//! earlier run peaked higher ([`MemoryUse::reset`] says which applies).

use std::fs;

/// Memory figures of one run, in bytes; `None` where `/proc` is unavailable.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct MemoryUse {
    /// Peak RSS of the process while the run was going on.
    pub peak_rss: Option<u64>,
    /// How far the run raised the peak above the RSS at its start.
    pub increase: Option<u64>,
    /// True when the peak was reset before the run (so `peak_rss` is the
    /// run's own peak, not the process's lifetime peak).
    pub reset: bool,
}

/// Taken just before a run; [`Probe::finish`] turns it into a [`MemoryUse`].
#[derive(Clone, Copy, Debug)]
pub struct Probe {
    start: Option<u64>,
    reset: bool,
}

/// Resets the peak (where allowed) and records the current RSS.
pub fn start() -> Probe {
    let reset = fs::write("/proc/self/clear_refs", "5").is_ok();
    let start = if reset { status_kb("VmHWM:") } else { status_kb("VmHWM:").max(status_kb("VmRSS:")) };
    Probe { start, reset }
}

impl Probe {
    /// Reads the peak now: `VmHWM` and how far it rose above the RSS at [`start`], in bytes.
    pub fn finish(self) -> MemoryUse {
        let peak = status_kb("VmHWM:");
        MemoryUse {
            peak_rss: peak,
            increase: peak.zip(self.start).map(|(p, s)| p.saturating_sub(s)),
            reset: self.reset,
        }
    }
}

/// A `kB` line of `/proc/self/status`, in bytes.
fn status_kb(key: &str) -> Option<u64> {
    let status = fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(key))?;
    let kb: u64 = line[key.len()..].trim().trim_end_matches("kB").trim().parse().ok()?;
    Some(kb * 1024)
}

/// The peak resident set size of this process so far (`VmHWM`), in bytes.
pub fn peak_rss() -> Option<u64> {
    status_kb("VmHWM:")
}
