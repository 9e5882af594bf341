//! `--max-memory SIZE`: the largest job a command runs, by what its map needs
//! and, while grounding, by the job projected from what is built.

/// The limit on the memory of a job.
#[derive(clap::Args, Clone, Debug)]
pub struct MemoryArgs {
    /// Stop jobs that would need more than SIZE (e.g. `2G`, `500M`), before grounding or as soon as grounding shows it; default: half the available memory.
    #[arg(long, value_name = "SIZE", value_parser = parse_size)]
    pub max_memory: Option<u64>,
}

impl MemoryArgs {
    /// The limit in bytes: the flag, or half of the memory available now.
    pub fn limit(&self) -> u64 {
        self.max_memory.unwrap_or_else(default_limit)
    }
}

/// Used when the available memory cannot be read (not Linux, or no /proc).
const FALLBACK_LIMIT: u64 = 4 << 30;

/// Half of the memory this process may use: the least of `MemAvailable`
/// (/proc/meminfo), what the cgroup still allows (v2 `memory.max` less
/// `memory.current`, or v1 `memory.limit_in_bytes` less `memory.usage_in_bytes`)
/// and the address-space limit (`ulimit -v`, /proc/self/limits). The other
/// half stays for the rest of the machine and for what the accounting leaves out.
fn default_limit() -> u64 {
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

/// `500M`, `2G`, `1.5GiB`, `4096` (bytes); binary units, case-insensitive.
pub fn parse_size(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let split = t.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let value: f64 = number.parse().map_err(|_| format!("`{text}` is not a size such as `2G` or `500M`"))?;
    let shift = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 0,
        "k" | "kb" | "kib" => 10,
        "m" | "mb" | "mib" => 20,
        "g" | "gb" | "gib" => 30,
        "t" | "tb" | "tib" => 40,
        other => return Err(format!("unknown size unit `{other}` (use K, M, G or T)")),
    };
    let bytes = value * (1u64 << shift) as f64;
    if !(bytes.is_finite() && bytes >= 1.0 && bytes < u64::MAX as f64) {
        return Err(format!("`{text}` is not a size of at least one byte"));
    }
    Ok(bytes as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes() {
        assert_eq!(parse_size("500M"), Ok(500 << 20));
        assert_eq!(parse_size("2G"), Ok(2 << 30));
        assert_eq!(parse_size("1.5gib"), Ok(3 << 29));
        assert_eq!(parse_size("4096"), Ok(4096));
        assert!(parse_size("2X").is_err());
        assert!(parse_size("0").is_err());
        assert!(parse_size("G").is_err());
    }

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
