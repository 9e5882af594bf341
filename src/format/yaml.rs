//! The top-level mapping of a ROS map_server YAML file, read with `saphyr`
//! (a YAML 1.2 parser that keeps every node's position), flattened to the
//! `key: value` entries map_server reads: scalars as text, lists as `[a, b, c]`.
//! Block lists (what PyYAML's `yaml.dump` writes), flow mappings and
//! comments are all YAML, so all of them load; errors keep their line.

use super::error::YamlProblem;
use saphyr::{LoadableYamlNode, MarkedYaml, Scalar, YamlData};

/// One entry of the top-level mapping, with the 1-based line of its key.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    pub key: String,
    /// A scalar as text (`0.05`, `my map.pgm`, `true`), a list as `[a, b, c]`.
    pub value: String,
    pub line: usize,
}

/// The entries of the first document's top-level mapping, in file order;
/// `(line, problem)` on error. An empty file has no entries.
pub fn parse(text: &str) -> Result<Vec<Entry>, (usize, YamlProblem)> {
    let docs = MarkedYaml::load_from_str(text).map_err(|e| scan_error(text, e.marker().line(), e.info()))?;
    let Some(doc) = docs.into_iter().next() else { return Ok(Vec::new()) };
    let line = doc.span.start.line().max(1);
    let YamlData::Mapping(map) = doc.data else {
        return match doc.data {
            YamlData::Value(Scalar::Null) => Ok(Vec::new()),
            _ => Err((line, YamlProblem::NotKeyValue)),
        };
    };
    let mut entries = Vec::with_capacity(map.len());
    for (key, value) in map {
        let line = key.span.start.line().max(1);
        let Some(key) = scalar_text(&key.data).filter(|k| !k.is_empty()) else {
            return Err((line, YamlProblem::NotKeyValue));
        };
        let value = match &value.data {
            YamlData::Sequence(items) => {
                let items: Vec<String> = items.iter().map(|i| scalar_text(&i.data).unwrap_or_default()).collect();
                format!("[{}]", items.join(", "))
            }
            data => scalar_text(data).unwrap_or_default(),
        };
        entries.push(Entry { key, value, line });
    }
    Ok(entries)
}

/// The parser's error, made specific where it can be: the scanner notices a
/// line without `:` only on the next token (so it names a later line), and a
/// duplicate key without naming the key; both are found again in the text.
fn scan_error(text: &str, line: usize, info: &str) -> (usize, YamlProblem) {
    let lines: Vec<&str> = text.lines().collect();
    if info.contains("duplicated key") {
        let key = lines.get(line.wrapping_sub(1)).and_then(|l| l.split_once(':')).map(|(k, _)| k.trim());
        if let Some(key) = key.filter(|k| !k.is_empty()) {
            return (line, YamlProblem::DuplicateKey(key.trim_matches(['"', '\'']).to_string()));
        }
    }
    if info.contains("expect ':'") {
        // The last top-level line before the error that is neither a comment nor holds a `:`.
        let bad = lines[..line.min(lines.len())].iter().rposition(|l| {
            let t = l.trim();
            !t.is_empty() && !t.starts_with('#') && !t.starts_with('-') && !t.contains(':') && t != "---"
        });
        if let Some(i) = bad {
            return (i + 1, YamlProblem::NotKeyValue);
        }
    }
    (line.max(1), YamlProblem::Syntax(info.to_string()))
}

/// A scalar node's value as text; `None` for lists and mappings.
fn scalar_text<'a>(data: &YamlData<'a, MarkedYaml<'a>>) -> Option<String> {
    match data {
        YamlData::Value(Scalar::String(s)) => Some(s.to_string()),
        YamlData::Value(Scalar::Integer(i)) => Some(i.to_string()),
        YamlData::Value(Scalar::FloatingPoint(f)) => Some(f.to_string()),
        YamlData::Value(Scalar::Boolean(b)) => Some(b.to_string()),
        YamlData::Value(Scalar::Null) => Some(String::new()),
        YamlData::Representation(raw, _, _) => Some(raw.to_string()),
        YamlData::Tagged(_, inner) => scalar_text(&inner.data),
        _ => None,
    }
}

/// The numbers of a list value `[a, b, c]`.
pub fn parse_list(value: &str) -> Option<Vec<f64>> {
    let inner = value.strip_prefix('[')?.strip_suffix(']')?;
    inner.split(',').map(|v| v.trim().parse::<f64>().ok()).collect()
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
    fn flow_and_block_yaml_give_the_same_entries() {
        let text = "image: \"my map.pgm\"  # the picture\nresolution: 0.05\norigin: [-1.0, 2, 0.0]\n\nnegate: 0\n";
        let e = parse(text).expect("valid");
        assert_eq!(e[0].value, "my map.pgm");
        assert_eq!(e[2].line, 3);
        assert_eq!(parse_list(&e[2].value), Some(vec![-1.0, 2.0, 0.0]));
        assert_eq!(parse_bool(&e[3].value), Some(false));
        // What PyYAML's yaml.dump writes: keys sorted, block lists.
        let block = "image: my map.pgm\nnegate: 0\norigin:\n- -1.0\n- 2\n- 0.0\nresolution: 0.05\n";
        let b = parse(block).expect("valid");
        let origin = b.iter().find(|e| e.key == "origin").expect("origin");
        assert_eq!(parse_list(&origin.value), Some(vec![-1.0, 2.0, 0.0]));
        assert_eq!(origin.line, 3);
        let flow = parse("{image: a.pgm, resolution: 0.1, origin: [0, 0, 0]}").expect("valid");
        assert_eq!(flow.iter().map(|e| e.key.as_str()).collect::<Vec<_>>(), ["image", "resolution", "origin"]);
    }

    #[test]
    fn errors_name_their_line() {
        assert_eq!(parse("a: 1\na: 2").map(|_| ()), Err((2, YamlProblem::DuplicateKey("a".into()))));
        assert_eq!(parse("just words").map(|_| ()), Err((1, YamlProblem::NotKeyValue)));
        assert_eq!(parse("a: 1\njust words\nb: 2\n").map(|_| ()), Err((2, YamlProblem::NotKeyValue)));
        assert!(matches!(parse("a: 1\nb: [1, 2\n"), Err((_, YamlProblem::Syntax(_)))));
        assert_eq!(parse("").map(|e| e.len()), Ok(0));
    }
}
