//! The shipped examples the page offers: maps from `examples/` and rule
//! programs from `rules/`, embedded in the binary.

/// A rule program the page can load into its editor.
pub struct Rules {
    /// Its name in the page.
    pub name: &'static str,
    /// The text.
    pub text: &'static str,
}

/// The rule programs; the first is the built-in one (`gridlore rules`).
pub const RULES: [Rules; 6] = [
    Rules { name: "office (built in)", text: crate::OFFICE_RULES },
    Rules { name: "furniture", text: include_str!("../../rules/furniture.rules") },
    Rules { name: "roads", text: include_str!("../../rules/roads.rules") },
    Rules { name: "baseline", text: include_str!("../../rules/baseline.rules") },
    Rules { name: "rooms", text: include_str!("../../rules/rooms.rules") },
    Rules { name: "office-evidence", text: include_str!("../../rules/office-evidence.rules") },
];

/// A map the page offers.
pub struct Map {
    /// The file name, whose extension tells the format.
    pub name: &'static str,
    /// The file's bytes.
    pub bytes: &'static [u8],
    /// The index in [`RULES`] of the program it is meant for.
    pub rules: usize,
}

/// The maps; the first is the default one (what `gridlore` without arguments solves).
pub const MAPS: [Map; 5] = [
    Map { name: "office.map", bytes: include_bytes!("../../examples/office.map"), rules: 0 },
    Map { name: "chairs.map", bytes: include_bytes!("../../examples/chairs.map"), rules: 1 },
    Map { name: "road.map", bytes: include_bytes!("../../examples/road.map"), rules: 2 },
    Map { name: "fig1d.map", bytes: include_bytes!("../../examples/fig1/fig1d.map"), rules: 0 },
    Map { name: "fig1-fused.npy", bytes: include_bytes!("../../examples/fig1/fused.npy"), rules: 5 },
];
