//! The memory limit a job gets when none is given: half of what this process
//! may use.

use sysinfo::{MemoryRefreshKind, RefreshKind, System};

/// Used when the available memory cannot be read (an unsupported system).
const FALLBACK_LIMIT: u64 = 4 << 30;

/// Half of the memory this process may use: the least of the available memory
/// (Linux's `MemAvailable`), what the cgroup still allows (both from sysinfo)
/// and the address-space limit (`ulimit -v`). The other half stays for the rest
/// of the machine and for what the accounting leaves out.
pub fn default_limit() -> u64 {
    available_memory() / 2
}

/// The memory available to this process now: the least of the free RAM, the cgroup's free memory and the address
/// space limit (a fallback when none can be read).
pub fn available_memory() -> u64 {
    let memory = RefreshKind::nothing().with_memory(MemoryRefreshKind::nothing().with_ram());
    let system = System::new_with_specifics(memory).ok();
    let candidates = [
        system.as_ref().map(System::available_memory).filter(|&bytes| bytes > 0),
        system.as_ref().and_then(System::cgroup_limits).map(|cgroup| cgroup.free_memory),
        std::fs::read_to_string("/proc/self/limits").ok().and_then(|text| address_space_limit(&text)),
    ];
    candidates.into_iter().flatten().min().unwrap_or(2 * FALLBACK_LIMIT)
}

/// `Max address space   8589934592   unlimited   bytes`: the soft limit, if any.
/// Read from /proc because sysinfo has no resource limits and `getrlimit` would
/// need `unsafe` for these two lines.
fn address_space_limit(limits: &str) -> Option<u64> {
    let line = limits.lines().find(|l| l.starts_with("Max address space"))?;
    line.trim_start_matches("Max address space").split_whitespace().next()?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn address_space() {
        let limited = "Max cpu time   unlimited  unlimited  seconds\nMax address space  8589934592  unlimited  bytes\n";
        assert_eq!(address_space_limit(limited), Some(8 << 30));
        assert_eq!(address_space_limit("Max address space  unlimited  unlimited  bytes\n"), None);
    }

    #[test]
    fn the_default_is_half_of_what_this_machine_has_at_most() {
        let limit = default_limit();
        let memory = RefreshKind::nothing().with_memory(MemoryRefreshKind::nothing().with_ram());
        let total = System::new_with_specifics(memory).map_or(u64::MAX, |s| s.total_memory());
        assert!(limit > 0 && limit <= total / 2 + 1, "{limit} of {total}");
    }
}
