//! `gridlore test RULES [MAPS...]`: derive each map with the rules and check
//! the expectations written in its `; expect` comment lines (see
//! `gridlore::expect`). Without maps, the `.map` files of `tests/<name>/`
//! beside the rules file (`rules/tests/rooms/*.map` for `rules/rooms.rules`).

use super::outputs::outln;
use super::program::RulesArgs;
use gridlore::derive::{derive, DeriveOptions};
use miette::{miette, NamedSource, SourceSpan};
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The rules file under test.
    rules: PathBuf,
    /// `.map` files with `; expect` lines; default: `tests/<rules name>/*.map` beside the rules file. Or more rules
    /// files (`gridlore test rules/*.rules`): each is tested with the maps of its own tests folder.
    maps: Vec<PathBuf>,
    /// Override a parameter of the program, e.g. `--set wall_len=7` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = super::program::parse_override)]
    overrides: Vec<(String, String)>,
}

/// A `; expect` line that cannot be read, shown in its map file.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("{message}")]
#[diagnostic(
    code(gridlore::test::bad_expectation),
    help("write `; expect (x,y) STATE` or `; expect region (x1,y1)-(x2,y2) STATE`")
)]
struct BadExpectation {
    message: String,
    #[source_code]
    code: NamedSource<String>,
    #[label("here")]
    span: SourceSpan,
}

pub fn run(args: Args) -> miette::Result<()> {
    let is_rules = |p: &PathBuf| p.extension().is_some_and(|x| x == "rules");
    // `gridlore test rules/*.rules`: each rules file with the maps of its own tests folder.
    let several = !args.maps.is_empty() && args.maps.iter().all(is_rules);
    if !several {
        if let Some(rules) = args.maps.iter().find(|p| is_rules(p)) {
            return Err(miette!(
                help = "give one rules file and its maps (`gridlore test r.rules a.map b.map`), or only rules files, \
                        each tested with the maps of its `tests/<name>/` folder (`gridlore test rules/*.rules`)",
                "`{}` is a rules file among the maps",
                rules.display()
            ));
        }
        let (passed, failed, _) = test_one(&args.rules, args.maps, &args.overrides)?;
        return verdict(passed, failed);
    }
    let (mut passed, mut failed, mut maps) = (0, 0, 0);
    for rules in std::iter::once(&args.rules).chain(&args.maps) {
        outln!("{}", rules.display())?;
        let (p, f, m) = test_one(rules, Vec::new(), &args.overrides)?;
        (passed, failed, maps) = (passed + p, failed + f, maps + m);
    }
    outln!("all: {passed} passed, {failed} failed ({} rules files, {maps} maps)", args.maps.len() + 1)?;
    verdict(passed, failed)
}

fn verdict(passed: usize, failed: usize) -> miette::Result<()> {
    if failed > 0 {
        return Err(miette!("{failed} of {} expectations failed", passed + failed));
    }
    Ok(())
}

/// Tests `rules` on `maps` (its tests folder's when empty); the expectations passed and failed, and the maps.
fn test_one(rules: &Path, maps: Vec<PathBuf>, overrides: &[(String, String)]) -> miette::Result<(usize, usize, usize)> {
    let program = RulesArgs { rules: vec![rules.to_path_buf()], overrides: overrides.to_vec() }.load()?;
    let maps = if maps.is_empty() { default_maps(rules)? } else { maps };
    let (mut passed, mut failed) = (0usize, 0usize);
    for path in &maps {
        let text = gridlore::format::read_text(path)?;
        let expectations = gridlore::expect::parse(&text).map_err(|e| {
            let offset = offset_of(&text, e.line, e.column);
            miette::Report::new(BadExpectation {
                message: format!("{}:{}:{}: {}", path.display(), e.line, e.column, e.message),
                code: NamedSource::new(path.display().to_string(), text.clone()),
                span: (offset, 1).into(),
            })
        })?;
        if expectations.is_empty() {
            return Err(miette!(
                help = "add lines such as `; expect (5,4) empty` to the map",
                "{} has no `; expect` line",
                path.display()
            ));
        }
        let (map, evidence) = super::mapfile::read_fused(path)?;
        let options = DeriveOptions { evidence: evidence.map(std::sync::Arc::new), ..DeriveOptions::default() };
        let d = derive(&program, &map, &options)?;
        if !d.optimal {
            return Err(miette!("{}: the solver stopped before the optimum", path.display()));
        }
        for e in &expectations {
            let at = format!("{}:{}", path.display(), e.line);
            match gridlore::expect::failure(e, &d.derived) {
                None => {
                    passed += 1;
                    outln!("pass  {at}  {}", e.text)?;
                }
                Some(why) => {
                    failed += 1;
                    outln!("FAIL  {at}  {}: {why}", e.text)?;
                }
            }
        }
    }
    outln!("{passed} passed, {failed} failed ({} maps)", maps.len())?;
    Ok((passed, failed, maps.len()))
}

/// `tests/<stem>/*.map` beside the rules file, sorted.
fn default_maps(rules: &Path) -> miette::Result<Vec<PathBuf>> {
    let stem = rules.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let dir = rules.parent().unwrap_or(Path::new(".")).join("tests").join(&stem);
    let entries = std::fs::read_dir(&dir).map_err(|e| {
        miette!(
            help = "name the maps after the rules file, or put them in that folder",
            "cannot read {}: {e}",
            dir.display()
        )
    })?;
    let mut maps: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "map"))
        .collect();
    maps.sort();
    if maps.is_empty() {
        return Err(miette!("no `.map` file in {}", dir.display()));
    }
    Ok(maps)
}

/// The byte offset of a 1-based line and column (in characters).
fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let start: usize = text.split_inclusive('\n').take(line.saturating_sub(1)).map(str::len).sum();
    let line_text = text[start..].lines().next().unwrap_or("");
    start + line_text.char_indices().nth(column.saturating_sub(1)).map_or(line_text.len(), |(i, _)| i)
}
