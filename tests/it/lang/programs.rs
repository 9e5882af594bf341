//! The shipped programs: every file under `rules/` checks without errors or
//! warnings, and `office.rules` is exactly the paper's rules (SEMANTICS §4).

use gridlore::check::{self, Checked};
use gridlore::diag::Span;
use gridlore::ir::*;
use gridlore::map::{State, StateSet};

fn checked(source: &str, overrides: &[(&str, &str)]) -> Checked {
    let overrides: Vec<(String, String)> = overrides.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    match check::load("test.rules", source, &overrides) {
        Ok(c) => c,
        Err(report) => panic!("{report:?}"),
    }
}

#[test]
fn every_shipped_program_checks_clean() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/rules");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .expect("rules folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "rules"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 3, "expected office, furniture and roads: {paths:?}");
    for path in paths {
        let source = std::fs::read_to_string(&path).expect("rules file");
        let c = checked(&source, &[]);
        assert!(c.warnings.is_empty(), "{}: {:?}", path.display(), c.warnings);
        assert!(!c.program.rules.is_empty(), "{}", path.display());
    }
}

#[test]
fn built_in_program_is_office_rules() {
    let on_disk =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/rules/office.rules")).expect("office.rules");
    assert_eq!(gridlore::OFFICE_RULES, on_disk);
}

/// Zeroes every span, so that programs compare by meaning.
fn unspan(e: &Expr) -> Expr {
    let z = Span::default();
    match e {
        Expr::Bool(b) => Expr::Bool(*b),
        Expr::Not(x) => Expr::Not(Box::new(unspan(x))),
        Expr::And(xs) => Expr::And(xs.iter().map(unspan).collect()),
        Expr::Or(xs) => Expr::Or(xs.iter().map(unspan).collect()),
        Expr::Is { view, at, states, .. } => Expr::Is { view: *view, at: *at, states: *states, span: z },
        Expr::IsFused { at, of, .. } => Expr::IsFused { at: *at, of: *of, span: z },
        Expr::Mass { at, of, cmp, bound, .. } => Expr::Mass { at: *at, of: *of, cmp: *cmp, bound: *bound, span: z },
        Expr::Count { var, over, cond, cmp, bound, .. } => Expr::Count {
            var: *var,
            over: over.clone(),
            cond: Box::new(unspan(cond)),
            cmp: *cmp,
            bound: *bound,
            span: z,
        },
        Expr::All { var, over, cond, .. } => {
            Expr::All { var: *var, over: over.clone(), cond: Box::new(unspan(cond)), span: z }
        }
        Expr::Any { var, over, cond, .. } => {
            Expr::Any { var: *var, over: over.clone(), cond: Box::new(unspan(cond)), span: z }
        }
        Expr::Some { var, over, cond, .. } => {
            Expr::Some { var: *var, over: over.clone(), cond: Box::new(unspan(cond)), span: z }
        }
        Expr::Compare { lhs, cmp, rhs, .. } => {
            Expr::Compare { lhs: unspan_int(lhs), cmp: *cmp, rhs: unspan_int(rhs), span: z }
        }
    }
}

fn unspan_int(e: &IntExpr) -> IntExpr {
    match e {
        IntExpr::Count { var, over, cond } => {
            IntExpr::Count { var: *var, over: over.clone(), cond: Box::new(unspan(cond)) }
        }
        IntExpr::Neg(inner) => IntExpr::Neg(Box::new(unspan_int(inner))),
        IntExpr::Binary { op, lhs, rhs } => {
            IntExpr::Binary { op: *op, lhs: Box::new(unspan_int(lhs)), rhs: Box::new(unspan_int(rhs)) }
        }
        other => other.clone(),
    }
}

fn is(view: View, at: Pos, s: State) -> Expr {
    Expr::Is { view, at, states: StateSet::single(s), span: Span::default() }
}

fn ratio(num: u64, den: u64) -> Bound {
    Bound::Fraction(Ratio::new(num, den).expect("ratio"))
}

/// The IR of SEMANTICS §4, written out by hand from the table there.
#[test]
fn office_rules_are_the_papers_rules() {
    let p = checked(gridlore::OFFICE_RULES, &[]).program;
    let values: Vec<(&str, Value)> = p.params.iter().map(|q| (q.name.as_str(), q.value)).collect();
    assert_eq!(
        values,
        [
            ("w_default", Value::Weight(1)),
            ("w_empty", Value::Weight(5)),
            ("w_wall", Value::Weight(10)),
            ("w_unexplored", Value::Weight(100)),
            ("wall_len", Value::Int(5)),
            ("wall_ratio", Value::Ratio(Ratio { num: 7, den: 10 })),
        ]
    );
    assert!(p.stencils.is_empty());
    let names: Vec<&str> = p.rules.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["default", "empty", "wall", "unexplored"]);
    for r in &p.rules {
        assert_eq!(r.scope, StateSet::UNCERTAIN, "{}", r.name);
    }
    let (v0, v1, v2) = (VarId(0), VarId(1), VarId(2));

    // default: no guard; c = Y(c).
    let r = &p.rules[0];
    assert_eq!(r.weight, RuleWeight::Soft(1));
    assert!(r.binder.is_none());
    assert_eq!(r.guard, Expr::Bool(true));
    assert_eq!(unspan(&r.body), Expr::IsFused { at: Pos::Here, of: Pos::Here, span: Span::default() });

    // empty: #{n ∈ N8 : Y(n) = e} ≥ ⌈3k/8⌉; #{n ∈ N8 : c_n = e} ≥ ⌈6k/8⌉ ∧ c = e.
    let r = &p.rules[1];
    assert_eq!(r.weight, RuleWeight::Soft(5));
    assert_eq!(
        unspan(&r.guard),
        Expr::Count {
            var: v0,
            over: Pattern::Moore(1),
            cond: Box::new(is(View::Fused, Pos::Var(v0), State::Empty)),
            cmp: Cmp::Ge,
            bound: ratio(3, 8),
            span: Span::default(),
        }
    );
    assert_eq!(
        unspan(&r.body),
        Expr::And(vec![
            Expr::Count {
                var: v1,
                over: Pattern::Moore(1),
                cond: Box::new(is(View::Assumed, Pos::Var(v1), State::Empty)),
                cmp: Cmp::Ge,
                bound: ratio(6, 8),
                span: Span::default(),
            },
            is(View::Assumed, Pos::Here, State::Empty),
        ])
    );

    // wall: some window W of wall_len cells, four directions, with
    // #{n ∈ W, n ≠ c : Y(n) = o} ≥ ⌈ρ(L−1)⌉; every n ∈ W has c_n = o.
    let r = &p.rules[2];
    assert_eq!(r.weight, RuleWeight::Soft(10));
    let binder = r.binder.as_ref().expect("wall binder");
    assert_eq!(binder.var, v0);
    assert_eq!(binder.family, Family::Lines { len: 5, longest: 5, dirs: Direction::ALL.to_vec() });
    assert_eq!(
        unspan(&r.guard),
        Expr::Count {
            var: v1,
            over: Pattern::Except(Box::new(Pattern::Window(v0)), Box::new(Pattern::Here)),
            cond: Box::new(is(View::Fused, Pos::Var(v1), State::Occupied)),
            cmp: Cmp::Ge,
            bound: ratio(70, 100),
            span: Span::default(),
        }
    );
    assert_eq!(
        unspan(&r.body),
        Expr::All {
            var: v2,
            over: Pattern::Window(v0),
            cond: Box::new(is(View::Assumed, Pos::Var(v2), State::Occupied)),
            span: Span::default(),
        }
    );

    // unexplored: Y(c) = Θ and every n ∈ N8 has Y(n) = Θ; c = Θ.
    let r = &p.rules[3];
    assert_eq!(r.weight, RuleWeight::Soft(100));
    assert_eq!(
        unspan(&r.guard),
        Expr::And(vec![
            is(View::Fused, Pos::Here, State::Unknown),
            Expr::All {
                var: v0,
                over: Pattern::Moore(1),
                cond: Box::new(is(View::Fused, Pos::Var(v0), State::Unknown)),
                span: Span::default(),
            },
        ])
    );
    assert_eq!(unspan(&r.body), is(View::Assumed, Pos::Here, State::Unknown));
}

#[test]
fn overrides_reach_the_ir() {
    let p = checked(gridlore::OFFICE_RULES, &[("wall_len", "12"), ("w_wall", "3"), ("wall_ratio", "2/3")]).program;
    let wall = p.rule("wall").expect("wall rule");
    assert_eq!(wall.weight, RuleWeight::Soft(3));
    let binder = wall.binder.as_ref().expect("binder");
    assert!(matches!(binder.family, Family::Lines { len: 12, .. }));
    assert!(matches!(wall.guard, Expr::Count { bound: Bound::Fraction(Ratio { num: 2, den: 3 }), .. }));
    let param = p.param("wall_len").expect("param");
    assert!(param.overridden);
    assert!(!p.param("w_empty").expect("param").overridden);
}

#[test]
fn bad_overrides_name_the_parameter() {
    let cases = [
        ("wall_lenn", "7", "wall_lenn", "did you mean `wall_len`?"),
        ("wall_len", "70%", "wall_len", "`wall_len` is an integer"),
        ("w_wall", "0", "w_wall", "`w_wall` is a weight"),
        ("wall_ratio", "150%", "wall_ratio", "`wall_ratio` is a ratio"),
    ];
    for (name, value, mentioned, help) in cases {
        let overrides = vec![(name.to_string(), value.to_string())];
        let Err(errors) = check::check(&gridlore::parse::parse(gridlore::OFFICE_RULES).expect("parse"), &overrides)
        else {
            panic!("--set {name}={value} should fail");
        };
        assert_eq!(errors.len(), 1, "{errors:?}");
        let text = errors[0].to_string();
        assert!(text.contains(mentioned), "{text}");
        let h = miette::Diagnostic::help(&errors[0]).map(|h| h.to_string()).unwrap_or_default();
        assert!(h.contains(help), "{h}");
    }
}

/// Percentages are exact: 37.5 % of 8 neighbours is 3, 75 % of 5 is 4, 70 % of 10 is 7.
#[test]
fn ratio_literals_are_exact() {
    let src = "param a: ratio = 37.5%\nparam b: ratio = 0.75\nparam c: ratio = 7/10\nparam d: ratio = 33.3333%\n\
               rule r weight 1 { then count(n in moore(1): cell(n) is empty) >= a and count(n in moore(1): cell(n) is empty) >= b \
               and count(n in moore(1): cell(n) is empty) >= c and count(n in moore(1): cell(n) is empty) >= d }";
    let p = checked(src, &[]).program;
    let r = |name: &str| match p.param(name).map(|q| q.value) {
        Some(Value::Ratio(r)) => r,
        other => panic!("{name}: {other:?}"),
    };
    assert_eq!(r("a").ceil_of(8), 3);
    assert_eq!(r("b").ceil_of(5), 4);
    assert_eq!(r("c").ceil_of(10), 7);
    assert_eq!(r("d"), Ratio { num: 333_333, den: 1_000_000 });
}

/// Arithmetic is folded by the checker: a program written with it has the
/// IR of the same program written with the values.
#[test]
fn arithmetic_gives_the_ir_of_its_values() {
    let with = "param half: int = 2\nparam len: int = 5\nrule r weight 1 {\n  for some w in lines(2 * half + 1, horizontal)\n  \
                then all(n in rect((len + 1) / 2, len - 4) at (-(half + 1), 1 - len): cell(n) is empty) and all(n in w: true)\n}\n";
    let without =
        "param half: int = 2\nparam len: int = 5\nrule r weight 1 {\n  for some w in lines(5, horizontal)\n  \
                   then all(n in rect(3, 1) at (-3, -4): cell(n) is empty) and all(n in w: true)\n}\n";
    let a = checked(with, &[]).program;
    let b = checked(without, &[]).program;
    assert_eq!(a.rules.len(), 1);
    assert_eq!(unspan(&a.rules[0].body), unspan(&b.rules[0].body));
    assert_eq!(a.rules[0].binder.as_ref().map(|b| &b.family), b.rules[0].binder.as_ref().map(|b| &b.family));
    // `--set` reaches the arithmetic too: half = 4 gives windows of 9 and an offset of -5.
    let set = checked(with, &[("half", "4")]).program;
    let text = set.to_string();
    assert!(text.contains("lines(9, horizontal)") && text.contains("at (-5, -4)"), "{text}");
}

/// A count bound written as arithmetic is the count of its value; a ratio
/// literal (`3/8`, no spaces) stays a ratio, `6 / 2` is a division.
#[test]
fn arithmetic_count_bounds_are_counts_and_ratios_stay_ratios() {
    let program = |bound: &str| {
        let source = format!(
            "param k: int = 4\nrule r weight 1 {{\n  when count(n in moore(1): fused(n) is empty) >= {bound}\n  then cell(here) is empty\n}}\n"
        );
        unspan(&checked(&source, &[]).program.rules[0].guard)
    };
    assert_eq!(program("2 * k - 5"), program("3"));
    assert_eq!(program("6 / 2"), program("3"));
    assert_eq!(program("(k + 2) / 2"), program("3"));
    assert_ne!(program("3/8"), program("3"), "a ratio");
    assert_eq!(program("3/8"), program("37.5%"));
}
