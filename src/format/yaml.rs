//! A reader for the flat `key: value` YAML of ROS map_server files.
//!
//! Hand-written on purpose: a map YAML is seven scalar keys and one flow list
//! (`origin: [x, y, yaw]`). A full YAML crate would add a dependency (and
//! serde_yaml is no longer maintained) for a format this small, and it would
//! not give us the line numbers for errors that this reader does.

use super::error::YamlProblem;

/// One `key: value` line, with its 1-based line number.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    pub key: String,
    pub value: String,
    pub line: usize,
}

/// The entries of a flat YAML mapping, in file order; `(line, problem)` on error.
pub fn parse(text: &str) -> Result<Vec<Entry>, (usize, YamlProblem)> {
    let mut entries: Vec<Entry> = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let content = strip_comment(raw).trim();
        if content.is_empty() || content == "---" || content == "..." {
            continue;
        }
        let Some((key, value)) = content.split_once(':') else {
            return Err((line, YamlProblem::NotKeyValue));
        };
        let key = unquote(key.trim()).to_string();
        if key.is_empty() {
            return Err((line, YamlProblem::NotKeyValue));
        }
        if entries.iter().any(|e| e.key == key) {
            return Err((line, YamlProblem::DuplicateKey(key)));
        }
        entries.push(Entry {
            key,
            value: unquote(value.trim()).to_string(),
            line,
        });
    }
    Ok(entries)
}

/// The line without a `#` comment (a `#` inside quotes is kept).
fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    for (i, c) in line.char_indices() {
        match (c, quote) {
            ('"' | '\'', None) => quote = Some(c),
            (c, Some(q)) if c == q => quote = None,
            ('#', None) if i == 0 || line[..i].ends_with([' ', '\t']) => return &line[..i],
            _ => {}
        }
    }
    line
}

fn unquote(s: &str) -> &str {
    for q in ['"', '\''] {
        if s.len() >= 2 && s.starts_with(q) && s.ends_with(q) {
            return &s[1..s.len() - 1];
        }
    }
    s
}

/// The numbers of a flow list `[a, b, c]`.
pub fn parse_list(value: &str) -> Option<Vec<f64>> {
    let inner = value.strip_prefix('[')?.strip_suffix(']')?;
    inner
        .split(',')
        .map(|v| v.trim().parse::<f64>().ok())
        .collect()
}

/// A YAML boolean, also as ROS writes it (`0`/`1`).
pub fn parse_bool(value: &str) -> Option<bool> {
    match value.to_ascii_lowercase().as_str() {
        "0" | "false" | "no" | "off" => Some(false),
        "1" | "true" | "yes" | "on" => Some(true),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_map_yaml() {
        let text = "image: \"my map.pgm\"  # the picture\nresolution: 0.05\norigin: [-1.0, 2, 0.0]\n\nnegate: 0\n";
        let e = parse(text).expect("valid");
        assert_eq!(e[0].value, "my map.pgm");
        assert_eq!(e[2].line, 3);
        assert_eq!(parse_list(&e[2].value), Some(vec![-1.0, 2.0, 0.0]));
        assert_eq!(parse_bool(&e[3].value), Some(false));
        assert_eq!(
            parse("a: 1\na: 2").map(|_| ()),
            Err((2, YamlProblem::DuplicateKey("a".into())))
        );
        assert_eq!(
            parse("just words").map(|_| ()),
            Err((1, YamlProblem::NotKeyValue))
        );
    }
}
