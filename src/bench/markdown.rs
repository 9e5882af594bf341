//! Cells and rows of the benchmarks' Markdown tables.
//!
//! Written by hand, not with a table crate (tabled, comfy-table): `bench solve`
//! prints each row the moment it is measured, which a crate that lays out the
//! whole table first cannot do, and the rows here are one `|`-joined line each.

/// A fraction as a percentage with `decimals` decimals, `–` when undefined.
pub fn percent(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(|| "–".to_owned(), |v| format!("{:.*}%", decimals, v * 100.0))
}

/// Appends one Markdown table row.
pub fn push_row(s: &mut String, cells: impl IntoIterator<Item = String>) {
    s.push('|');
    for cell in cells {
        s.push(' ');
        s.push_str(&cell);
        s.push_str(" |");
    }
    s.push('\n');
}

/// The middle of a list of measurements (the upper one of an even count); 0 for none.
pub fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values.get(values.len() / 2).copied().unwrap_or(0.0)
}
