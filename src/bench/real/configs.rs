//! The rule configurations of Tables 3 and 4: the wall window as a share of the
//! grid width (C1 longest, C5 shortest) and the order of the wall and empty weights.

/// A share of the grid width, in basis points (1 % = 100), so that the shares of
/// the paper (e.g. 3.25 %) are exact.
pub type BasisPoints = u32;

/// The office map: C1 = 12 % down to C5 = 2 % of the width, evenly spaced
/// ("between 2 % and 12 % of the grid width", Section 6.3).
pub const OFFICE_SHARES: [BasisPoints; 5] = [1200, 950, 700, 450, 200];

/// The Intel map: C1 = 4 % down to C5 = 1 % of the width, evenly spaced.
pub const INTEL_SHARES: [BasisPoints; 5] = [400, 325, 250, 175, 100];

/// The order of the two weights the paper varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Weights {
    /// `_a`: the wall rule above the empty rule (w_wall 10, w_empty 5).
    WallAboveEmpty,
    /// `_b`: the empty rule above the wall rule (w_empty 10, w_wall 5).
    EmptyAboveWall,
}

impl Weights {
    /// (w_wall, w_empty).
    pub fn values(self) -> (u64, u64) {
        match self {
            Weights::WallAboveEmpty => (10, 5),
            Weights::EmptyAboveWall => (5, 10),
        }
    }
}

/// One row of a real-map table: a name and the parameters it sets.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Config {
    /// The row label: `C1_a` … `C5_b` for the office map, `C1` … `C5` for the Intel map.
    pub name: String,
    /// The share of the grid width the wall window covers.
    pub share: BasisPoints,
    /// The wall window in cells: `share` of the grid width by [`wall_len_for`].
    pub wall_len: u32,
    /// Which of the wall and empty rules weighs more.
    pub weights: Weights,
}

impl Config {
    /// The `--set` overrides of the office rules for this configuration.
    pub fn overrides(&self) -> Vec<(String, String)> {
        let (wall, empty) = self.weights.values();
        vec![
            ("wall_len".to_owned(), self.wall_len.to_string()),
            ("w_wall".to_owned(), wall.to_string()),
            ("w_empty".to_owned(), empty.to_string()),
        ]
    }

    /// "wall_len 23 (12 % of 188), w_wall 10, w_empty 5".
    pub fn describe(&self, width: u32) -> String {
        let (wall, empty) = self.weights.values();
        format!(
            "wall_len {} ({} % of {width}), w_wall {wall}, w_empty {empty}",
            self.wall_len,
            f64::from(self.share) / 100.0
        )
    }
}

/// The wall window for a share of `width`: rounded to the nearest cell (halves
/// up, in integers), at least 2 (a window of one cell is the cell itself).
pub fn wall_len_for(width: u32, share: BasisPoints) -> u32 {
    let len = (u64::from(width) * u64::from(share) + 5_000) / 10_000;
    u32::try_from(len).unwrap_or(u32::MAX).max(2)
}

fn series(width: u32, shares: &[BasisPoints], weights: Weights, suffix: &str) -> Vec<Config> {
    shares
        .iter()
        .enumerate()
        .map(|(i, &share)| Config {
            name: format!("C{}{suffix}", i + 1),
            share,
            wall_len: wall_len_for(width, share),
            weights,
        })
        .collect()
}

/// Table 3: C1_a..C5_a (wall above empty), then C1_b..C5_b (empty above wall).
pub fn office_configs(width: u32) -> Vec<Config> {
    let mut all = series(width, &OFFICE_SHARES, Weights::WallAboveEmpty, "_a");
    all.extend(series(width, &OFFICE_SHARES, Weights::EmptyAboveWall, "_b"));
    all
}

/// Table 4: C1..C5 with the empty rule above the wall rule. The paper does not
/// print Table 4's weights; its rows have 6–9 % false negatives, which in Table 3
/// only the `_b` weights produce (every `_a` row there has FN ≤ 1 %), and TNR of
/// 87–97 %, again like `_b` rather than `_a` (3–27 %).
pub fn intel_configs(width: u32) -> Vec<Config> {
    series(width, &INTEL_SHARES, Weights::EmptyAboveWall, "")
}
