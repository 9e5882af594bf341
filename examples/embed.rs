//! gridlore as a library: derive a map in a few lines, without the command line.
//!
//! `cargo run --release --example embed [MAP] [RULES] [OUT]` reads a fused map
//! (default: the shipped office example), the rules (default: the paper's four),
//! derives the map and writes it (default: `derived.map` in the temp folder).
//! It builds without the `cli` feature too:
//! `cargo run --release --no-default-features --example embed`.

use std::path::PathBuf;

fn main() -> miette::Result<()> {
    let mut args = std::env::args().skip(1);
    let map_path = args
        .next()
        .map_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/office.map"), PathBuf::from);
    let rules = match args.next() {
        Some(path) => gridlore::format::read_text(path.as_ref())?,
        None => gridlore::OFFICE_RULES.to_string(),
    };
    let out = args.next().map_or_else(|| std::env::temp_dir().join("derived.map"), PathBuf::from);

    let fused = gridlore::format::read_categorical(&map_path)?;
    let d = gridlore::derive(&rules, &fused)?;

    let changed = fused.cells().iter().zip(d.derived.cells()).filter(|(a, b)| a != b).count();
    println!(
        "{}: {} × {}, {} cells derived, falsified weight {} ({})",
        map_path.display(),
        fused.width(),
        fused.height(),
        changed,
        d.falsified_weight,
        if d.optimal { "optimal" } else { "not proven optimal" }
    );
    for r in &d.per_rule {
        println!(
            "  {:<12} {:>7} instances, {:>6} falsified, weight lost {}",
            r.rule, r.instances, r.falsified, r.falsified_weight
        );
    }
    gridlore::format::write_categorical(&out, &d.derived, None)?;
    println!("wrote {}", out.display());
    Ok(())
}
