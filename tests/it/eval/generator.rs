//! The basic structures and the seeded uncertainty insertion (Section 6.2).

use gridlore::bench::basic::{structures, SIZE};
use gridlore::generate::uncertainty::{insert, near_wall, target_count, wall_front, Params, LEVELS};
use gridlore::map::{CategoricalMap, State};

#[test]
fn structures_are_fifteen_square_ground_truths_like_the_papers() {
    let all = structures();
    assert!(all.len() >= 6);
    let mut names: Vec<&str> = all.iter().map(|s| s.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), all.len(), "names are unique");
    for want in ["door", "corner", "t_junction", "diagonal", "projection", "two_rooms"] {
        assert!(names.contains(&want), "missing {want}");
    }
    for s in &all {
        assert_eq!((s.truth.width(), s.truth.height()), (SIZE, SIZE));
        assert!(s.truth.cells().iter().all(|c| c.is_fixed()), "{}", s.name);
        let o = s.truth.fractions().occupied;
        assert!((0.13..=0.35).contains(&o), "{}: {o}", s.name);
    }
    for (i, a) in all.iter().enumerate() {
        for b in &all[i + 1..] {
            assert_ne!(a.truth, b.truth, "{} and {} are the same map", a.name, b.name);
        }
    }
}

/// Walls are thicker than one cell: every wall cell lies in a 2 × 2 block of wall cells.
#[test]
fn walls_are_thicker_than_one_cell() {
    for s in structures() {
        let t = &s.truth;
        let is_o = |x: i64, y: i64| t.at(x, y) == Some(&State::Occupied);
        for c in t.positions() {
            let (x, y) = (c.x as i64, c.y as i64);
            if !is_o(x, y) {
                continue;
            }
            let in_block = [(0, 0), (-1, 0), (0, -1), (-1, -1)].iter().any(|(bx, by)| {
                let (x0, y0) = (x + bx, y + by);
                is_o(x0, y0) && is_o(x0 + 1, y0) && is_o(x0, y0 + 1) && is_o(x0 + 1, y0 + 1)
            });
            assert!(in_block, "{}: thin wall at {c}", s.name);
        }
    }
}

#[test]
fn same_seed_same_map_different_seed_different_map() {
    let truth = &structures()[0].truth;
    let p = Params::with_fraction(0.15);
    assert_eq!(insert(truth, &p, 7), insert(truth, &p, 7));
    let distinct: Vec<CategoricalMap> = (0..5).map(|s| insert(truth, &p, s)).collect();
    for (i, a) in distinct.iter().enumerate() {
        for b in &distinct[i + 1..] {
            assert_ne!(a, b);
        }
    }
}

/// The requested fraction is met exactly (tolerance: zero cells) after
/// rounding to whole cells: round(0.05·225) = 11, round(0.15·225) = 34,
/// round(0.25·225) = 56.
#[test]
fn reaches_the_requested_uncertainty_exactly() {
    let expected = [11, 34, 56];
    for s in structures() {
        for (&level, &want) in LEVELS.iter().zip(&expected) {
            assert_eq!(target_count(&s.truth, level), want);
            for seed in 0..10 {
                let y = insert(&s.truth, &Params::with_fraction(level), seed);
                let uncertain = y.cells().iter().filter(|c| c.is_uncertain()).count();
                assert_eq!(uncertain, want, "{} at {level}, seed {seed}", s.name);
                // Only uncertainty is inserted: every fixed cell of Y is GT's.
                for (a, b) in y.cells().iter().zip(s.truth.cells()) {
                    assert!(a.is_uncertain() || a == b);
                }
            }
        }
    }
}

#[test]
fn can_make_every_cell_uncertain() {
    let truth = &structures()[1].truth;
    let y = insert(truth, &Params::with_fraction(1.0), 3);
    assert!(y.cells().iter().all(|c| c.is_uncertain()));
}

/// Tallies over all structures and 10 seeds per level.
struct Tally {
    conflict: usize,
    unknown: usize,
    near_conflict: usize,
    near_uncertain: usize,
    far_conflict: usize,
    far_uncertain: usize,
    near_cells: usize,
    far_cells: usize,
    front_cells: usize,
    front_uncertain: usize,
    floor_cells: usize,
    floor_uncertain: usize,
    wall_cells: usize,
    wall_uncertain: usize,
    occupied: usize,
    cells: usize,
}

fn tally(level: f64) -> Tally {
    let mut t = Tally {
        conflict: 0,
        unknown: 0,
        near_conflict: 0,
        near_uncertain: 0,
        far_conflict: 0,
        far_uncertain: 0,
        near_cells: 0,
        far_cells: 0,
        front_cells: 0,
        front_uncertain: 0,
        floor_cells: 0,
        floor_uncertain: 0,
        wall_cells: 0,
        wall_uncertain: 0,
        occupied: 0,
        cells: 0,
    };
    for s in structures() {
        for seed in 0..10 {
            let y = insert(&s.truth, &Params::with_fraction(level), seed);
            for c in y.positions() {
                let near = near_wall(&s.truth, c);
                let state = *y.get(c);
                let (cells, unc, conf) = if near {
                    (&mut t.near_cells, &mut t.near_uncertain, &mut t.near_conflict)
                } else {
                    (&mut t.far_cells, &mut t.far_uncertain, &mut t.far_conflict)
                };
                *cells += 1;
                if state.is_uncertain() {
                    *unc += 1;
                }
                let (class_cells, class_uncertain) = if *s.truth.get(c) == State::Occupied {
                    (&mut t.wall_cells, &mut t.wall_uncertain)
                } else if wall_front(&s.truth, c) {
                    (&mut t.front_cells, &mut t.front_uncertain)
                } else {
                    (&mut t.floor_cells, &mut t.floor_uncertain)
                };
                *class_cells += 1;
                if state.is_uncertain() {
                    *class_uncertain += 1;
                }
                t.occupied += usize::from(state == State::Occupied);
                t.cells += 1;
                if state == State::Conflict {
                    *conf += 1;
                    t.conflict += 1;
                }
                if state == State::Unknown {
                    t.unknown += 1;
                }
            }
        }
    }
    t
}

#[test]
fn conflict_is_more_frequent_than_unknown_and_likelier_next_to_walls() {
    for level in LEVELS {
        let t = tally(level);
        // The paper's inputs hold two to five times as much ∅ as Θ.
        assert!(t.conflict >= 2 * t.unknown, "{level}: ∅ {} Θ {}", t.conflict, t.unknown);
        let p_near = t.near_conflict as f64 / t.near_uncertain as f64;
        let p_far = t.far_conflict as f64 / t.far_uncertain as f64;
        assert!(p_near > p_far + 0.15, "{level}: P(∅|near) {p_near} P(∅|far) {p_far}");
        // Areas start more often on the floor next to walls than on open floor.
        let u_front = t.front_uncertain as f64 / t.front_cells as f64;
        let u_floor = t.floor_uncertain as f64 / t.floor_cells as f64;
        assert!(u_front > 1.5 * u_floor, "{level}: next to walls {u_front}, open floor {u_floor}");
    }
}

/// The paper's input columns (Table 2, means over its structures) lose
/// occupied cells only in proportion to the walls' share: o is 21.6, 19.6 and
/// 17.4 % at the three levels. Walls hit out of proportion would make the
/// benchmark a test of reconstructing missing walls rather than of resolving
/// uncertainty around them.
#[test]
fn walls_lose_cells_in_proportion_like_the_papers_inputs() {
    for (level, paper_o) in LEVELS.into_iter().zip([0.216, 0.196, 0.174]) {
        let t = tally(level);
        let o = t.occupied as f64 / t.cells as f64;
        assert!((o - paper_o).abs() <= 0.01, "{level}: occupied {o}, the paper's {paper_o}");
        let u_wall = t.wall_uncertain as f64 / t.wall_cells as f64;
        let u_rest = (t.front_uncertain + t.floor_uncertain) as f64 / (t.front_cells + t.floor_cells) as f64;
        assert!((0.7..=1.4).contains(&(u_wall / u_rest)), "{level}: walls {u_wall}, floor {u_rest}");
    }
}

/// Both single cells and small adjacent areas occur.
#[test]
fn inserts_single_cells_and_small_areas() {
    let truth = &structures()[0].truth;
    let (mut isolated, mut grouped) = (0, 0);
    for seed in 0..10 {
        let y = insert(truth, &Params::with_fraction(0.05), seed);
        for c in y.positions() {
            if !y.get(c).is_uncertain() {
                continue;
            }
            let (x, yy) = (c.x as i64, c.y as i64);
            let has_uncertain_n4 = [(1, 0), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|(dx, dy)| y.at(x + dx, yy + dy).is_some_and(|s| s.is_uncertain()));
            if has_uncertain_n4 {
                grouped += 1;
            } else {
                isolated += 1;
            }
        }
    }
    assert!(isolated > 0 && grouped > 0, "isolated {isolated}, grouped {grouped}");
}
