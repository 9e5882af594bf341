//! The hand-crafted 15 × 15 ground-truth maps of basic office structures
//! (the paper's Section 6.2 and Table 2): only e and o, walls two or three
//! cells thick, 16–34 % occupied cells (the paper's inputs hold 13–33 % o
//! after uncertainty has replaced some wall cells).

use crate::map::{CategoricalMap, Cell, State};

/// Side length of every basic structure.
pub const SIZE: u32 = 15;

/// One basic structure: a name for tables and file names, and its map.
#[derive(Clone, Debug)]
pub struct Structure {
    /// Short label for tables and the stem of its output files (`door`, `corner`, …).
    pub name: &'static str,
    /// One sentence on what the structure shows.
    pub description: &'static str,
    /// The [`SIZE`] × [`SIZE`] ground truth: e and o cells only.
    pub truth: CategoricalMap,
}

/// An axis-aligned block of wall cells, inclusive bounds, (0,0) bottom-left.
#[derive(Clone, Copy)]
struct Block {
    x0: u32,
    x1: u32,
    y0: u32,
    y1: u32,
}

const fn block(x0: u32, x1: u32, y0: u32, y1: u32) -> Block {
    Block { x0, x1, y0, y1 }
}

/// Paints walls, then cuts openings (doors) back to empty.
fn draw(walls: &[Block], openings: &[Block]) -> CategoricalMap {
    let mut map = CategoricalMap::filled(SIZE, SIZE, State::Empty);
    for (blocks, state) in [(walls, State::Occupied), (openings, State::Empty)] {
        for b in blocks {
            for y in b.y0..=b.y1 {
                for x in b.x0..=b.x1 {
                    *map.get_mut(Cell::new(x, y)) = state;
                }
            }
        }
    }
    map
}

/// A wall three cells thick whose band |x − y| ≤ 1 runs corner to corner.
fn diagonal() -> CategoricalMap {
    let mut map = CategoricalMap::filled(SIZE, SIZE, State::Empty);
    for c in map.clone().positions() {
        if c.x.abs_diff(c.y) <= 1 {
            *map.get_mut(c) = State::Occupied;
        }
    }
    map
}

/// BK's wall window on the basic structures: half the widest map, rounded up.
///
/// The paper measures the wall length as a share of the grid width (Section 6.3);
/// its real-map shares (1–12 %) would be windows of one or two cells here, and its
/// original rule (Eq. 15, a whole row or column) never sees a wall that stops short
/// of the border, such as both halves of a wall with a door. A wall must cross more
/// than half of the map: longer than the wall thickness and the door widths of these
/// structures, so that a window is not satisfied by bridging a door or running
/// across a thick wall, and short enough that every wall but the pillar has one.
pub fn default_wall_len(truths: &[(String, CategoricalMap)]) -> u32 {
    truths.iter().map(|(_, t)| t.width()).max().unwrap_or(SIZE).div_ceil(2).max(2)
}

/// Every basic structure, in table order.
pub fn structures() -> Vec<Structure> {
    let s = |name, description, truth| Structure { name, description, truth };
    let last = SIZE - 1;
    vec![
        s(
            "door",
            "a straight wall, three cells thick, with a door three cells wide",
            draw(&[block(0, last, 6, 8)], &[block(6, 8, 6, 8)]),
        ),
        s(
            "corner",
            "two walls, two cells thick, meeting in a corner",
            draw(&[block(0, 10, 9, 10), block(9, 10, 0, 8)], &[]),
        ),
        s(
            "t_junction",
            "a wall across the map with a second wall meeting it from below",
            draw(&[block(0, last, 9, 10), block(7, 8, 0, 8)], &[]),
        ),
        s("diagonal", "a diagonal wall three cells thick from corner to corner", diagonal()),
        s(
            "projection",
            "a straight wall with a pillar projecting into the room",
            draw(&[block(0, last, 3, 4), block(5, 9, 5, 7)], &[]),
        ),
        s(
            "two_rooms",
            "two rooms between two outer walls, joined by a doorway",
            draw(&[block(0, last, 0, 1), block(0, last, 13, 14), block(7, 8, 2, 12)], &[block(7, 8, 6, 8)]),
        ),
        s("cross", "two walls crossing in the middle", draw(&[block(0, last, 7, 8), block(7, 8, 0, last)], &[])),
        s(
            "room_door",
            "a room corner of walls three cells thick with a door in the top wall",
            draw(&[block(0, 2, 0, last), block(3, last, 12, 14)], &[block(7, 9, 12, 14)]),
        ),
    ]
}
