//! Shared helpers of the integration tests: an independent statement of the
//! paper's rules (SEMANTICS §4) evaluated directly, without IR or CNF, and
//! small map builders.
#![allow(dead_code)]

pub mod cli;
pub mod office;
pub mod wpm1;

use gridlore::map::{CategoricalMap, Grid, State};

/// A map from text rows, top row first (`.` e, `#` o, `?` Θ, `!` ∅).
pub fn map_from_rows(rows: &[&str]) -> CategoricalMap {
    let h = rows.len() as u32;
    let w = rows[0].len() as u32;
    let mut cells = Vec::new();
    for row in rows.iter().rev() {
        assert_eq!(row.len() as u32, w, "ragged test map");
        cells.extend(row.chars().map(|c| State::from_char(c).expect("map character")));
    }
    Grid::from_cells(w, h, cells).expect("shape")
}

/// The least falsified weight of `program` over `map`, by enumerating every
/// assignment of the uncertain cells that adds no conflict and judging each
/// rule instance directly on the IR (`explain::reasons`), without formulas or CNF.
/// Rules on priority levels (`@`) are weighed as if there were none.
pub fn brute_force_ir(program: &gridlore::ir::Program, map: &CategoricalMap) -> u64 {
    let flat = gridlore::ir::Program {
        rules: program.rules.iter().map(|r| gridlore::ir::Rule { priority: 0, ..r.clone() }).collect(),
        ..program.clone()
    };
    brute_force_levels(&flat, map)[0]
}

/// The lexicographically least falsified weight per priority level (highest
/// level first), by enumeration as [`brute_force_ir`], comparing the
/// per-level vectors directly (no scaled weights).
pub fn brute_force_levels(program: &gridlore::ir::Program, map: &CategoricalMap) -> Vec<u64> {
    brute_force_with(program, map, None)
}

/// [`brute_force_levels`] with the fused masses that `mass(...)` tests read.
pub fn brute_force_with(
    program: &gridlore::ir::Program,
    map: &CategoricalMap,
    evidence: Option<&gridlore::map::evidence::Evidence>,
) -> Vec<u64> {
    use gridlore::explain::reasons::Reasoner;
    use gridlore::ir::RuleWeight;
    let mut priorities: Vec<i64> =
        program.rules.iter().filter(|r| r.weight != RuleWeight::Hard).map(|r| r.priority).collect();
    priorities.sort_unstable_by(|a, b| b.cmp(a));
    priorities.dedup();
    if priorities.is_empty() {
        priorities.push(0);
    }
    // The cells that may change: uncertain ones and those of a revised state (`revise occupied`).
    let revised: Vec<State> = program.revisions.iter().map(|r| r.state).collect();
    let uncertain: Vec<gridlore::map::Cell> =
        map.positions().filter(|c| map.get(*c).is_uncertain() || revised.contains(map.get(*c))).collect();
    let choices = |c: &gridlore::map::Cell| -> Vec<State> {
        if *map.get(*c) == State::Conflict {
            State::ALL.to_vec()
        } else {
            vec![State::Empty, State::Occupied, State::Unknown]
        }
    };
    let options: Vec<Vec<State>> = uncertain.iter().map(choices).collect();
    let mut idx = vec![0usize; uncertain.len()];
    let mut assumed = map.clone();
    let mut best: Option<Vec<u64>> = None;
    loop {
        for (i, c) in uncertain.iter().enumerate() {
            *assumed.get_mut(*c) = options[i][idx[i]];
        }
        let reasoner = Reasoner { program, fused: map, assumed: &assumed, evidence };
        let mut cost = vec![0u64; priorities.len()];
        let mut feasible = true;
        for c in map.positions() {
            for rule in &program.rules {
                if let Some((false, w)) = reasoner.holds_weighted(rule, c) {
                    match rule.weight {
                        RuleWeight::Hard => feasible = false,
                        _ => {
                            let level = priorities.iter().position(|p| *p == rule.priority).expect("level");
                            cost[level] += w;
                        }
                    }
                }
            }
        }
        // Vec's order is lexicographic: the highest level decides first.
        if feasible && best.as_ref().is_none_or(|b| cost < *b) {
            best = Some(cost);
        }
        let mut i = 0;
        loop {
            if i == idx.len() {
                return best.unwrap_or_else(|| vec![u64::MAX; priorities.len()]);
            }
            idx[i] += 1;
            if idx[i] < options[i].len() {
                break;
            }
            idx[i] = 0;
            i += 1;
        }
    }
}

/// A floor plan picture of one room, `w × h` pixels (5 cm each in the tests):
/// walls two pixels thick at `margin` pixels from the edge, white inside, the
/// grey outside margin around it. Rows top-down, as in a PNG.
pub fn write_room_plan(dir: &std::path::Path, w: u32, h: u32, margin: u32) -> std::path::PathBuf {
    let mut g = vec![190u8; (w * h) as usize];
    for y in margin..h - margin {
        for x in margin..w - margin {
            let border = x < margin + 2 || x >= w - margin - 2 || y < margin + 2 || y >= h - margin - 2;
            g[(y * w + x) as usize] = if border { 0 } else { 255 };
        }
    }
    let path = dir.join("plan.png");
    image::GrayImage::from_raw(w, h, g).expect("plan buffer").save(&path).expect("write plan");
    path
}
