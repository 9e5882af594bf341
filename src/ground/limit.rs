//! The memory limit a job gets when none is given: half of what this process
//! may use, read from Linux's `/proc` and cgroup files.

/// Used when the available memory cannot be read (not Linux, or no /proc).
const FALLBACK_LIMIT: u64 = 4 << 30;

/// Half of the memory this process may use: the least of `MemAvailable`
/// (/proc/meminfo), what the cgroup still allows (v2 `memory.max` less
/// `memory.current`, or v1 `memory.limit_in_bytes` less `memory.usage_in_bytes`)
/// and the address-space limit (`ulimit -v`, /proc/self/limits). The other
/// half stays for the rest of the machine and for what the accounting leaves out.
pub fn default_limit() -> u64 {
    let read = |path: &str| std::fs::read_to_string(path).ok();
    let number = |path: &str| read(path).and_then(|t| t.trim().parse::<u64>().ok());
    let cgroup_v2 = number("/sys/fs/cgroup/memory.max")
        .map(|max| max.saturating_sub(number("/sys/fs/cgroup/memory.current").unwrap_or(0)));
    let cgroup_v1 = number("/sys/fs/cgroup/memory/memory.limit_in_bytes")
        .map(|max| max.saturating_sub(number("/sys/fs/cgroup/memory/memory.usage_in_bytes").unwrap_or(0)));
    let candidates = [
        read("/proc/meminfo").and_then(|text| mem_available(&text)),
        cgroup_v2,
        cgroup_v1,
        read("/proc/self/limits").and_then(|text| address_space_limit(&text)),
    ];
    candidates.into_iter().flatten().min().map_or(FALLBACK_LIMIT, |b| b / 2)
}

/// `Max address space   8589934592   unlimited   bytes`: the soft limit, if any.
fn address_space_limit(limits: &str) -> Option<u64> {
    let line = limits.lines().find(|l| l.starts_with("Max address space"))?;
    line.trim_start_matches("Max address space").split_whitespace().next()?.parse().ok()
}

/// `MemAvailable:   24134456 kB` in bytes.
fn mem_available(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meminfo() {
        let text = "MemTotal:       32000000 kB\nMemFree:  100 kB\nMemAvailable:   24134456 kB\n";
        assert_eq!(mem_available(text), Some(24134456 * 1024));
        assert_eq!(mem_available("MemTotal: 1 kB\n"), None);
    }

    #[test]
    fn address_space() {
        let limited = "Max cpu time   unlimited  unlimited  seconds\nMax address space  8589934592  unlimited  bytes\n";
        assert_eq!(address_space_limit(limited), Some(8 << 30));
        assert_eq!(address_space_limit("Max address space  unlimited  unlimited  bytes\n"), None);
    }
}
