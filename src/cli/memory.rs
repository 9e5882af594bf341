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
}
