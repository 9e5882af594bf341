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
        self.max_memory.unwrap_or_else(gridlore::ground::limit::default_limit)
    }
}

/// `500M`, `2G`, `1.5GiB`, `4096` (bytes); binary units, case-insensitive.
/// bytesize reads the number; `M` and `MB` are made binary first (bytesize takes
/// them as powers of 1000), as `ulimit`, `free` and container limits read them.
pub fn parse_size(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let split = t.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    if number.parse::<f64>().is_err() {
        return Err(format!("`{text}` is not a size such as `2G` or `500M`"));
    }
    let unit = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => "B",
        "k" | "kb" | "kib" => "KiB",
        "m" | "mb" | "mib" => "MiB",
        "g" | "gb" | "gib" => "GiB",
        "t" | "tb" | "tib" => "TiB",
        other => return Err(format!("unknown size unit `{other}` (use K, M, G or T)")),
    };
    let bytes = format!("{number} {unit}").parse::<bytesize::ByteSize>().map(|b| b.as_u64()).unwrap_or(0);
    if bytes == 0 || bytes == u64::MAX {
        return Err(format!("`{text}` is not a size of at least one byte"));
    }
    Ok(bytes)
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
        assert!(parse_size("0.5").is_err(), "less than a byte");
        assert_eq!(parse_size("1.5 k"), Ok(1536));
    }
}
