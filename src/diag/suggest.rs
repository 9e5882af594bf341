//! "Did you mean" suggestions by edit distance.

/// The candidate closest to `word`, if it is close enough to be a likely typo:
/// at most one edit for short words, two for words of five letters or more.
/// Ties go to the first candidate, so callers pass candidates in a stable order.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = if word.chars().count() >= 5 { 2 } else { 1 };
    let mut best: Option<(usize, &str)> = None;
    for candidate in candidates {
        if candidate == word {
            continue;
        }
        let d = distance(word, candidate);
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, candidate));
        }
    }
    best.map(|(_, c)| c)
}

/// Levenshtein distance over characters with a transposition of neighbours counted as one edit
/// (optimal string alignment, `strsim`'s `osa_distance`).
fn distance(a: &str, b: &str) -> usize {
    strsim::osa_distance(a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(distance("occupied", "occupied"), 0);
        assert_eq!(distance("ocupied", "occupied"), 1);
        assert_eq!(distance("occuppied", "occupied"), 1);
        assert_eq!(distance("ocucpied", "occupied"), 1);
        assert_eq!(distance("", "abc"), 3);
        assert_eq!(distance("kitten", "sitting"), 3);
    }

    #[test]
    fn suggestions() {
        let states = ["empty", "occupied", "unknown", "conflict"];
        assert_eq!(closest("ocupied", states), Some("occupied"));
        assert_eq!(closest("emtpy", states), Some("empty"));
        assert_eq!(closest("wall", states), None);
        assert_eq!(closest("x", ["y", "xy"]), Some("y"));
    }
}
