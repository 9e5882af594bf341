//! `gridlore fmt` never changes meaning and is a fixpoint: on every `.rules`
//! file of the repository and on generated programs written in random layouts
//! (random blanks, line breaks and comments between any two tokens).
//! The syntax tree (spans aside) of fmt(x) is that of x, so is the checked IR
//! when x checks (or the diagnostics when it does not), and fmt(fmt(x)) = fmt(x).

use super::show_round_trip::{blank_spans, without_spans};
use gridlore::check::{self, Root};
use gridlore::fmt::{format_source, FmtError};
use rand_xoshiro::rand_core::{Rng as _, SeedableRng};
use rand_xoshiro::Xoshiro256StarStar;
use std::path::{Path, PathBuf};

/// The Debug text of a syntax tree with every span blanked.
fn tree_without_spans(source: &str) -> String {
    let file = gridlore::parse::parse(source).expect("parses");
    blank_spans(&format!("{file:?}"))
}

/// The codes and messages of a failed check, in order, without places.
fn diagnostics(failure: &check::Failure) -> Vec<(String, String)> {
    failure.diagnostics().iter().map(|d| (d.code().map(|c| c.to_string()).unwrap_or_default(), d.to_string())).collect()
}

/// Formats `source` (read from `path`, whose folder includes start from) and
/// requires a fixpoint with the same tree, and the same IR or diagnostics.
/// Returns whether `source` checked.
fn same_meaning(name: &str, source: &str, path: Option<&Path>) -> bool {
    let once = match format_source(source) {
        Ok(text) => text,
        Err(e) => panic!("{name}: {e:?}\n{source}"),
    };
    let twice = format_source(&once).unwrap_or_else(|e| panic!("{name}: the formatted text fails: {e:?}\n{once}"));
    assert_eq!(twice, once, "{name}: formatting is no fixpoint\n--- once:\n{once}");
    assert_eq!(tree_without_spans(&once), tree_without_spans(source), "{name}: the syntax tree changed\n{once}");
    let analyse = |text: &str| {
        let root = Root { path: path.map(Path::to_path_buf), ..Root::text(name, text) };
        check::analyse_roots(&[root], &super::fixtures::overrides(text)).1
    };
    match (analyse(source), analyse(&once)) {
        (Ok(before), Ok(after)) => {
            assert_eq!(without_spans(&after.program), without_spans(&before.program), "{name}: the IR changed\n{once}");
            assert_eq!(after.program.to_string(), before.program.to_string(), "{name}: `show` prints otherwise");
            let warnings = |c: &check::Checked| c.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>();
            assert_eq!(warnings(&after), warnings(&before), "{name}: the warnings changed");
            true
        }
        (Err(before), Err(after)) => {
            assert_eq!(diagnostics(&after), diagnostics(&before), "{name}: the diagnostics changed\n{once}");
            false
        }
        (before, after) => panic!("{name}: checked {} before and {} after\n{once}", before.is_ok(), after.is_ok()),
    }
}

/// Every `.rules` file of the repository, outside build folders.
fn rules_files(dir: &Path, found: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir).expect("folder").flatten().map(|e| e.path()).collect();
    entries.sort();
    for path in entries {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if path.is_dir() && name != "target" && !name.starts_with('.') {
            rules_files(&path, found);
        } else if path.extension().is_some_and(|e| e == "rules") {
            found.push(path);
        }
    }
}

#[test]
fn every_rules_file_formats_to_a_fixpoint_with_the_same_meaning() {
    let mut paths = Vec::new();
    rules_files(Path::new(env!("CARGO_MANIFEST_DIR")), &mut paths);
    let (mut checked, mut failing, mut refused) = (0, 0, 0);
    for path in &paths {
        let name = path.display().to_string();
        let Ok(source) = gridlore::format::read_text(path) else { continue };
        if gridlore::parse::parse(&source).is_err() {
            // Refused with the syntax errors `check` reports, never formatted.
            let errors = gridlore::parse::syntax_errors(&source, 0);
            assert_eq!(format_source(&source), Err(FmtError::Syntax(errors)), "{name}");
            refused += 1;
        } else if same_meaning(&name, &source, Some(path)) {
            checked += 1;
        } else {
            failing += 1;
        }
    }
    assert!(checked >= 25 && failing >= 20 && refused >= 8, "{checked} checked, {failing} failing, {refused} refused");
}

/// The done-criterion of `gridlore fmt --check rules/*.rules`, kept by every change to the shipped programs.
#[test]
fn the_shipped_programs_are_formatted() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("rules");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).expect("rules").flatten() {
        let path = entry.path();
        if path.extension().is_some_and(|e| e == "rules") {
            let source = std::fs::read_to_string(&path).expect("read");
            assert_eq!(format_source(&source).expect("formats"), source, "{}: run `gridlore fmt`", path.display());
            count += 1;
        }
    }
    assert!(count >= 7, "{count} shipped programs");
}

#[test]
fn generated_programs_format_to_a_fixpoint_with_the_same_meaning() {
    let mut rng = Xoshiro256StarStar::seed_from_u64(20);
    let programs = 300;
    let mut checked = 0;
    for i in 0..programs {
        let tokens = Program::new(&mut rng).generate();
        let source = layout(&tokens, &mut rng);
        if gridlore::parse::parse(&source).is_err() {
            panic!("generated program {i} does not parse:\n{source}");
        }
        checked += usize::from(same_meaning(&format!("generated program {i}"), &source, None));
    }
    // The generator writes programs that check, so the IR is compared on nearly all of them.
    assert!(checked * 10 >= programs * 9, "only {checked} of {programs} generated programs check");
}

/// A uniform pick among `n` (n > 0).
fn pick(rng: &mut Xoshiro256StarStar, n: usize) -> usize {
    (rng.next_u64() % n as u64) as usize
}

fn chance(rng: &mut Xoshiro256StarStar, percent: u64) -> bool {
    rng.next_u64() % 100 < percent
}

/// The tokens laid out at random: between two tokens blanks, line breaks,
/// blank lines or comments (a trailing one, or one on its own line), or
/// nothing where the tokens stay apart without a blank.
fn layout(tokens: &[String], rng: &mut Xoshiro256StarStar) -> String {
    let word = |c: Option<char>| c.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_');
    let mut out = String::new();
    for (i, token) in tokens.iter().enumerate() {
        if i > 0 {
            let apart = word(out.chars().last()) && word(token.chars().next());
            let gap = match pick(rng, 20) {
                0..=9 => " ".to_string(),
                10 if !apart => String::new(),
                11 => "\n".to_string(),
                12 => format!("\n{}", " ".repeat(pick(rng, 9))),
                13 => "\t  ".to_string(),
                14 => format!(" # comment {i}, with # and \"quotes\"\n"),
                15 => format!("\n# line {i}\n  "),
                16 => "\n\n\n".to_string(),
                17 => format!("  #{i}\n\n# below {i}\n"),
                _ => "  ".to_string(),
            };
            out.push_str(&gap);
        }
        out.push_str(token);
    }
    if chance(rng, 50) {
        out.push_str("\n# the end\n");
    }
    out
}

/// The family a rule's `for` binds, which decides the patterns and positions inside.
#[derive(Clone, Copy, PartialEq)]
enum Binder {
    None,
    Lines,
    Rects,
    Placements,
    Region,
}

/// A random program built from the language's constructs: parameters `k`
/// (int), `r` (ratio) and `wt` (weight), a stencil `s` with groups `L` and
/// `f`, rules whose guards read only the fused map, cell variables that
/// never hide one another.
struct Program<'r> {
    rng: &'r mut Xoshiro256StarStar,
    out: Vec<String>,
    binder: Binder,
    cells: Vec<String>,
    next_var: usize,
}

impl Program<'_> {
    fn new(rng: &mut Xoshiro256StarStar) -> Program<'_> {
        Program { rng, out: Vec::new(), binder: Binder::None, cells: Vec::new(), next_var: 0 }
    }

    fn words(&mut self, text: &str) {
        self.out.extend(text.split_whitespace().map(str::to_string));
    }

    fn one_of(&mut self, options: &[&str]) {
        let choice = options[pick(self.rng, options.len())];
        self.words(choice);
    }

    fn chance(&mut self, percent: u64) -> bool {
        chance(self.rng, percent)
    }

    fn generate(mut self) -> Vec<String> {
        let office = self.chance(30);
        if office {
            self.words("include office");
        }
        let mut declarations: Vec<u8> = vec![0, 1, 2, 3];
        if office {
            declarations.push(4);
        }
        if self.chance(30) {
            declarations.push(5);
        }
        let rules = 1 + pick(self.rng, 4);
        declarations.extend(std::iter::repeat_n(6, rules));
        // Declarations in any order: a use may come before its declaration.
        for i in (1..declarations.len()).rev() {
            declarations.swap(i, pick(self.rng, i + 1));
        }
        let mut rule = 0;
        for d in declarations {
            match d {
                0 => self.one_of(&["param k: int = 2", "param k: int = 2 in 1..5"]),
                1 => {
                    self.one_of(&["param r: ratio = 50%", "param r: ratio = 3/8 in 10%..90%", "param r: ratio = 0.25"])
                }
                2 => self.one_of(&["param wt: weight = 3", "param wt: weight = 3 in 1..100"]),
                3 => self.one_of(&["stencil s { \"LfL\" \"fff\" \"LfL\" }", "stencil s { \"L.f\" \"ffL\" }"]),
                4 => self.one_of(&["override param wall_len = 6", "override param w_wall = 12 in 1..50"]),
                5 => self.one_of(&["revise occupied weight 2", "revise empty weight 10 * mass(here, empty) @ 1"]),
                _ => {
                    self.rule(rule);
                    rule += 1;
                }
            }
        }
        self.out
    }

    fn rule(&mut self, index: usize) {
        self.binder = match pick(self.rng, 6) {
            0 => Binder::Lines,
            1 => Binder::Rects,
            2 => Binder::Placements,
            3 => Binder::Region,
            _ => Binder::None,
        };
        self.cells.clear();
        self.next_var = 0;
        self.words(&format!("rule rule{index}"));
        match (self.binder, pick(self.rng, 6)) {
            (_, 0) => self.words("hard"),
            (Binder::Region, 1) => self.words("weight wt * size(g) - 1"),
            (_, 1) => self.words("weight wt * 2 + 1 @ k"),
            (_, 2) => self.words("weight 10 * mass(here, occupied)"),
            (_, 3) => self.words("weight wt"),
            _ => {
                let weight = format!("weight {}", 1 + pick(self.rng, 9));
                self.words(&weight);
            }
        }
        self.words("{");
        if self.binder != Binder::Region && self.chance(40) {
            self.words("at");
            self.one_of(&["unknown", "uncertain", "conflict", "{unknown, conflict}", "{uncertain, occupied}", "any"]);
        }
        match self.binder {
            Binder::Lines => {
                self.one_of(&["for some b in lines(k)", "for some b in lines(2..4, horizontal, vertical)"])
            }
            Binder::Rects => self.one_of(&["for some b in rects(2, 3)", "for some b in rects(2, 1, rotations)"]),
            Binder::Placements => {
                self.one_of(&["for some b in placements(s on L)", "for some b in placements(s, symmetries)"])
            }
            Binder::Region => self.one_of(&[
                "for each g in regions(uncertain, vonneumann, max 20)",
                "for each g in regions({unknown, conflict}, moore, max k * 10)",
            ]),
            Binder::None => {}
        }
        if self.chance(70) {
            self.words("when");
            self.expr(false, 3);
        }
        self.words("then");
        self.expr(true, 3);
        self.words("}");
    }

    /// A Boolean expression; a guard (`assumed` false) reads the fused map only.
    fn expr(&mut self, assumed: bool, depth: usize) {
        match if depth == 0 { 9 } else { pick(self.rng, 14) } {
            0 | 1 => {
                self.expr(assumed, depth - 1);
                self.words("and");
                self.expr(assumed, depth - 1);
            }
            2 => {
                self.expr(assumed, depth - 1);
                self.words("or");
                self.expr(assumed, depth - 1);
            }
            3 => {
                self.words("not");
                self.expr(assumed, depth - 1);
            }
            4 => {
                self.words("(");
                self.expr(assumed, depth - 1);
                self.words(")");
            }
            5 => self.quantified(assumed, depth - 1),
            6 | 7 => self.comparison(assumed, depth - 1),
            8 => self.mass_test(),
            _ => self.test(assumed),
        }
    }

    fn test(&mut self, assumed: bool) {
        if assumed && self.chance(20) {
            self.words("cell (");
            self.position();
            self.words(") is fused (");
            self.position();
            self.words(")");
            return;
        }
        match pick(self.rng, 12) {
            0 => self.words("true"),
            1 => self.words("false"),
            _ => {
                let view = if assumed && self.chance(60) { "cell (" } else { "fused (" };
                self.words(view);
                self.position();
                self.words(")");
                self.one_of(&["is", "is not"]);
                self.one_of(&["empty", "occupied", "unknown", "conflict", "uncertain", "fixed", "{unknown, empty}"]);
            }
        }
    }

    fn mass_test(&mut self) {
        self.one_of(&["mass", "belief", "plausibility"]);
        self.words("(");
        self.position();
        self.words(",");
        self.one_of(&["empty", "occupied"]);
        self.words(")");
        self.one_of(&[">=", ">", "<", "<=", "==", "!="]);
        self.one_of(&["30%", "r", "0.05", "1/3", "mass(here, occupied)"]);
    }

    fn position(&mut self) {
        match pick(self.rng, 6) {
            0 if !self.cells.is_empty() => {
                let cell = self.cells[pick(self.rng, self.cells.len())].clone();
                self.words(&cell);
            }
            1 if self.binder == Binder::Lines => self.one_of(&["first ( b )", "last(b) + (0, 1)"]),
            2 => self.one_of(&["here + ( 1 , - 1 )", "here + (k, 0) + (0, -(k + 1))"]),
            _ => self.words("here"),
        }
    }

    /// A fresh cell variable, never hiding another one.
    fn var(&mut self) -> String {
        self.next_var += 1;
        format!("v{}", self.next_var)
    }

    /// A pattern of cells around the instance.
    fn pattern(&mut self) {
        let from_binder: &[&str] = match self.binder {
            Binder::Lines | Binder::Rects => &["b", "b except here"],
            Binder::Placements => &["b.L", "b . f", "b"],
            Binder::Region => &["g", "border(g)"],
            Binder::None => &[],
        };
        if !from_binder.is_empty() && self.chance(40) {
            self.one_of(from_binder);
            return;
        }
        if !self.cells.is_empty() && self.chance(20) {
            let cell = self.cells[pick(self.rng, self.cells.len())].clone();
            self.words("vonneumann(1) around");
            self.words(&cell);
            return;
        }
        self.one_of(&[
            "moore(1)",
            "moore(k)",
            "vonneumann(1)",
            "here",
            "rect(3, 2)",
            "rect(2 * k, 1) at (-k, 0)",
            "moore(2) except here",
            "( moore(2) except vonneumann(1) ) except moore(1)",
        ]);
    }

    fn quantified(&mut self, assumed: bool, depth: usize) {
        let var = self.var();
        if self.chance(25) {
            // A family's windows, each a pattern for the inner condition.
            self.words(&format!("some({var} in"));
            self.one_of(&["lines(3, horizontal)", "rects(2, 2)", "placements(s on f)"]);
            self.words(":");
            let inner = self.var();
            self.words(&format!("all({inner} in {var} :"));
            self.cells.push(inner);
            self.expr(assumed, depth.min(1));
            self.cells.pop();
            self.words("))");
            return;
        }
        self.one_of(&["all (", "any("]);
        self.words(&format!("{var} in"));
        self.pattern();
        self.words(":");
        self.cells.push(var);
        self.expr(assumed, depth);
        self.cells.pop();
        self.words(")");
    }

    fn count(&mut self, assumed: bool, depth: usize) {
        let var = self.var();
        self.words(&format!("count({var} in"));
        self.pattern();
        self.words(":");
        self.cells.push(var);
        self.expr(assumed, depth.min(1));
        self.cells.pop();
        self.words(")");
    }

    fn comparison(&mut self, assumed: bool, depth: usize) {
        if self.binder == Binder::Region && self.chance(20) {
            self.words("size(g) <= 10");
            return;
        }
        match pick(self.rng, 4) {
            0 => {
                self.count(assumed, depth);
                self.one_of(&[">", ">=", "=="]);
                self.count(assumed, depth);
            }
            1 => {
                self.words("2 *");
                self.count(assumed, depth);
                self.words(">=");
                self.count(assumed, depth);
                self.words("+ 1");
            }
            _ => {
                self.count(assumed, depth);
                self.one_of(&[">=", ">", "<=", "<", "==", "!="]);
                // `3 / 2` is a division (1) and `3/8` a ratio: spaces decide, so the formatter must keep them apart.
                self.one_of(&["0", "3", "k", "r", "75%", "37.5%", "3/8", "0.5", "2 * k - 1", "(k + 1) / 2", "3 / 2"]);
            }
        }
    }
}
