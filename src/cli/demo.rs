//! `gridlore` with no arguments: the main job on an embedded default — the
//! shipped example office map, solved with the built-in paper rules, and
//! scored against its ground truth next to the baseline filter.

use super::outputs::{out, outln};
use super::solve::{summary_text, with_spinner};
use gridlore::derive::{derive, DeriveOptions};
use gridlore::eval::{baseline, evaluate, Metrics};
use gridlore::format::parse_text_map;

/// `examples/office.map`: a fused laser map of a simulated office, 240 × 180 cells.
const EXAMPLE_MAP: &str = include_str!("../../examples/office.map");
/// Its ground truth (the floor plan the map was simulated from).
const EXAMPLE_TRUTH: &str = include_str!("../../examples/office_truth.map");

fn score_line(name: &str, m: &Metrics) -> String {
    let cells = |f: Option<f64>| (f.unwrap_or(0.0) * m.uncertain as f64).round() as usize;
    let (right, wrong) = (cells(m.cor_d), cells(m.wro_d));
    format!(
        "  {name:<9} derived {:>5} cells: {right:>5} right, {wrong:>4} wrong ({} walls called free, {} free cells called walls), accuracy {}",
        right + wrong,
        cells(m.fn_),
        cells(m.fp),
        m.acc.map_or_else(|| "–".to_owned(), |a| format!("{:.0} %", 100.0 * a))
    )
}

pub fn run() -> miette::Result<()> {
    let map = parse_text_map(EXAMPLE_MAP)?;
    let program = gridlore::check::load(gridlore::OFFICE_RULES_NAME, gridlore::OFFICE_RULES, &[])?.program;
    let d = with_spinner(&map, || derive(&program, &map, &DeriveOptions::default()))?;
    outln!("gridlore: the paper's office rules on the shipped example map (examples/office.map)\n")?;
    out!("{}", summary_text("examples/office.map", &map, &d, 0.0))?;
    let truth = parse_text_map(EXAMPLE_TRUTH)?;
    let (bk, bl) = (evaluate(&map, &d.derived, &truth)?, evaluate(&map, &baseline(&map), &truth)?);
    outln!(
        "\nagainst the ground truth (examples/office_truth.map), of the {} uncertain cells \
         (most unexplored, which the rules keep unknown):",
        bk.uncertain
    )?;
    outln!("{}\n{}", score_line("gridlore", &bk), score_line("baseline", &bl))?;
    outln!(
        "\nnext: gridlore solve examples/office.map -o derived.png    (write the derived map)\n      \
         gridlore explain examples/office.map --cell X,Y           (why a cell got its state)\n      \
         gridlore rules > my.rules                               (start your own rules)\n      \
         gridlore --help                                         (every command)"
    )?;
    Ok(())
}
