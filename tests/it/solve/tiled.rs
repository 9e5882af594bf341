//! Tiled derivation: the map cut into small tiles and derived tile by tile,
//! then the components across tile borders, equals the whole-map derivation
//! bit for bit (derived map, weights, lower bound, per-rule figures and sizes),
//! or fails as it does, for programs with windows, lines, rectangles, offsets,
//! a hard rule, priority levels, revised cells and mass-scaled weights.

use super::session::{figures, mass_of, office, program, state_of, HARD, LEVELLED, MASSES, REGIONS, REVISED, SHAPES};
use gridlore::derive::{derive, DeriveOptions};
use gridlore::map::evidence::Evidence;
use gridlore::map::{CategoricalMap, Cell, Grid, Mass, MassMap, State};
use gridlore::tile::{derive_tiled, Plan, TileError, Tiled};
use proptest::prelude::*;
use std::sync::Arc;

fn map_strategy(max_w: u32, max_h: u32) -> impl Strategy<Value = CategoricalMap> {
    (3u32..max_w, 3u32..max_h).prop_flat_map(|(w, h)| {
        prop::collection::vec(any::<u8>(), (w * h) as usize)
            .prop_map(move |ks| Grid::from_cells(w, h, ks.into_iter().map(state_of).collect()).expect("shape"))
    })
}

/// Derives `map` whole and in tiles of `tile` cells and compares everything; returns the tiled run.
fn compare(
    program: &gridlore::ir::Program,
    map: &CategoricalMap,
    options: &DeriveOptions,
    tile: u32,
) -> Result<Option<Tiled>, TestCaseError> {
    let whole = derive(program, map, options);
    // No margin: every component reaching past twice the reach from a core goes to the second pass.
    let plan = Plan::with_margin(program, map.width(), map.height(), tile, 0).expect("a plan");
    let tiled = derive_tiled(program, map, options, &plan, &|_| {});
    match (whole, tiled) {
        (Ok(w), Ok((t, run))) => {
            let differ: Vec<Cell> = map.positions().filter(|c| w.derived.get(*c) != t.derived.get(*c)).collect();
            prop_assert!(differ.is_empty(), "tile {}: the derived maps differ at {:?}", tile, differ);
            prop_assert_eq!(figures(&t), figures(&w), "tile {}", tile);
            // Counted tile by tile and over the patched cells, as for a map that is not in memory.
            prop_assert_eq!(run.counts, gridlore::report::MapCounts::of(map, &w.derived), "tile {}", tile);
            Ok(Some(run))
        }
        (Err(w), Err(TileError::Derive(t))) => {
            prop_assert_eq!(t.to_string(), w.to_string(), "tile {}: another error", tile);
            Ok(None)
        }
        (w, t) => Err(TestCaseError::fail(format!(
            "tile {tile}: whole {:?}, tiled {:?}",
            w.map(|d| d.falsified_weight),
            t.map(|(d, _)| d.falsified_weight)
        ))),
    }
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() }
}

proptest! {
    #![proptest_config(config(40))]

    #[test]
    fn tiled_office_short_walls(map in map_strategy(40, 30), tile in 1u32..12) {
        compare(&office(3), &map, &DeriveOptions::default(), tile)?;
    }

    #[test]
    fn tiled_office_default(map in map_strategy(48, 36), tile in 2u32..16) {
        compare(&office(5), &map, &DeriveOptions::default(), tile)?;
    }

    #[test]
    fn tiled_office_totalizer_one_thread(map in map_strategy(40, 30), tile in 1u32..10) {
        let mut options = DeriveOptions {
            encoding: gridlore::lower::encode::card::CardEncoding::Totalizer,
            ..DeriveOptions::default()
        };
        options.solve.threads = 1;
        compare(&office(4), &map, &options, tile)?;
    }

    #[test]
    fn tiled_priorities(map in map_strategy(36, 30), tile in 1u32..10) {
        compare(&program(LEVELLED), &map, &DeriveOptions::default(), tile)?;
    }

    #[test]
    fn tiled_shapes_and_offsets(map in map_strategy(36, 30), tile in 1u32..10) {
        compare(&program(SHAPES), &map, &DeriveOptions::default(), tile)?;
    }

    #[test]
    fn tiled_hard_rule(map in map_strategy(36, 30), tile in 1u32..10) {
        compare(&program(HARD), &map, &DeriveOptions::default(), tile)?;
    }

    #[test]
    fn tiled_revised_cells(map in map_strategy(36, 30), tile in 1u32..10) {
        let options = DeriveOptions { certify: gridlore::derive::Certify::Rules, ..DeriveOptions::default() };
        compare(&program(REVISED), &map, &options, tile)?;
    }

    #[test]
    fn tiled_mass_scaled_weights(
        map in map_strategy(26, 20),
        graded in prop::collection::vec((any::<u16>(), any::<[u8; 4]>()), 0..40),
        tile in 1u32..10,
    ) {
        // One-hot masses with some cells graded (random masses everywhere make OLL's job far harder than any map's).
        let mut masses: MassMap = map.map(|s| Mass::categorical(*s));
        for (at, parts) in graded {
            let c = map.cell_at(usize::from(at) % map.len());
            *masses.get_mut(c) = mass_of(parts);
        }
        let map = masses.map(Mass::categorize);
        let options = DeriveOptions { evidence: Some(Arc::new(Evidence::of_masses(&masses))), ..DeriveOptions::default() };
        compare(&program(MASSES), &map, &options, tile)?;
    }
}

/// Long walls across many small tiles: components of many variables, solved by
/// OLL in the second pass, some spanning several tiles in both directions.
#[test]
fn components_across_several_tiles_are_solved_once_by_the_second_pass() {
    let (w, h) = (90u32, 40u32);
    let mut map: CategoricalMap = Grid::filled(w, h, State::Empty);
    for y in [7, 22, 35] {
        for x in 0..w {
            *map.get_mut(Cell::new(x, y)) = State::Occupied;
        }
    }
    for x in [13, 51, 77] {
        for y in 0..h {
            *map.get_mut(Cell::new(x, y)) = State::Occupied;
        }
    }
    // Gaps and doubts along every wall, and an unexplored block.
    for (i, c) in map.positions().collect::<Vec<_>>().into_iter().enumerate() {
        if map.get(c) == &State::Occupied && i % 4 == 1 {
            *map.get_mut(c) = if i % 3 == 0 { State::Conflict } else { State::Unknown };
        }
        if (30..50).contains(&c.x) && (10..20).contains(&c.y) {
            *map.get_mut(c) = State::Unknown;
        }
    }
    let mut border = 0;
    for tile in [3, 8, 17, 32, 64] {
        let run = compare(&office(5), &map, &DeriveOptions::default(), tile).expect("equal").expect("derived");
        if tile <= 17 {
            assert!(run.border_components > 0, "tile {tile}: nothing crossed a border");
        }
        border += run.border_components;
    }
    assert!(border > 3, "{border} components solved by the second pass");
}

#[test]
fn a_program_over_regions_is_refused_with_the_rule_named() {
    let e = Plan::new(&program(REGIONS), 8, 8, 4).expect_err("refused");
    assert!(e.to_string().contains("rule `pocket` ranges over regions"), "{e}");
}
