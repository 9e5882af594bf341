//! `gridlore` with no arguments: the main job on an embedded default — the
//! shipped example office map, solved with the built-in paper rules.

use super::solve::{summary_text, with_spinner};
use gridlore::format::parse_text_map;
use gridlore::pipeline::{derive, DeriveOptions};

/// `examples/office.map`: a fused laser map of a simulated office, 240 × 180 cells.
const EXAMPLE_MAP: &str = include_str!("../../examples/office.map");

pub fn run() -> miette::Result<()> {
    let map = parse_text_map(EXAMPLE_MAP)?;
    let program = gridlore::check::load("office.rules (built in)", gridlore::OFFICE_RULES, &[])?.program;
    let d = with_spinner(&map, || derive(&program, &map, &DeriveOptions::default()))?;
    println!("gridlore: the paper's office rules on the shipped example map (examples/office.map)\n");
    print!("{}", summary_text("examples/office.map", &map, &d, 0.0));
    println!(
        "\nnext: gridlore solve examples/office.map -o derived.png    (write the derived map)\n      \
         gridlore explain examples/office.map --cell X,Y           (why a cell got its state)\n      \
         gridlore rules > my.rules                               (start your own rules)\n      \
         gridlore --help                                         (every command)"
    );
    Ok(())
}
