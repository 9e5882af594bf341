//! The checked IR printed as source, for `gridlore show`: the program as the
//! grounder sees it, with parameters substituted and defaults spelt out, in
//! the rule language itself, so that it checks back to the same IR.

use crate::ir::*;
use std::fmt::{self, Display, Formatter};

impl Display for Ratio {
    /// `70%` when the percentage is short and exact, `1/3` otherwise.
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        // u128: ratios from long decimals have numerators near 10^18.
        let (num, den) = (u128::from(self.num), u128::from(self.den));
        for places in 0..=4u32 {
            let scale = 100 * 10u128.pow(places);
            if (num * scale).is_multiple_of(den) {
                let value = num * scale / den;
                let div = 10u128.pow(places);
                return if places == 0 {
                    write!(f, "{value}%")
                } else {
                    let frac = format!("{:0>width$}", value % div, width = places as usize);
                    write!(f, "{}.{}%", value / div, frac.trim_end_matches('0'))
                };
            }
        }
        write!(f, "{}/{}", self.num, self.den)
    }
}

impl Display for Value {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self {
            Value::Int(n) => write!(f, "{n}"),
            Value::Ratio(r) => write!(f, "{r}"),
            Value::Weight(w) => write!(f, "{w}"),
        }
    }
}

impl Value {
    /// The parameter type keyword.
    pub const fn type_name(self) -> &'static str {
        match self {
            Value::Int(_) => "int",
            Value::Ratio(_) => "ratio",
            Value::Weight(_) => "weight",
        }
    }
}

impl Display for RuleWeight {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self {
            RuleWeight::Soft(w) => write!(f, "weight {w}"),
            RuleWeight::Hard => f.write_str("hard"),
            RuleWeight::Scaled(_) => f.write_str("weight per instance"),
        }
    }
}

impl Display for Cmp {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Cmp::Ge => ">=",
            Cmp::Gt => ">",
            Cmp::Le => "<=",
            Cmp::Lt => "<",
            Cmp::Eq => "==",
            Cmp::Ne => "!=",
        })
    }
}

impl Display for Bound {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self {
            Bound::Count(k) => write!(f, "{k}"),
            Bound::Fraction(r) => write!(f, "{r}"),
        }
    }
}

impl Display for Direction {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Display for Program {
    /// The program as source that checks back to the same IR: parameters with
    /// their final values, stencils redrawn, every rule with its defaults
    /// spelt out and parameters substituted.
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        for p in &self.params {
            write!(f, "param {}: {} = {}", p.name, p.value.type_name(), p.value)?;
            if let Some((lo, hi)) = p.range {
                write!(f, " in {lo}..{hi}")?;
            }
            if p.overridden {
                f.write_str("  # set on the command line")?;
            }
            writeln!(f)?;
        }
        for s in &self.stencils {
            writeln!(f, "\nstencil {} {{", s.name)?;
            for row in drawing(s) {
                writeln!(f, "  \"{row}\"")?;
            }
            writeln!(f, "}}")?;
        }
        for (i, rule) in self.rules.iter().enumerate() {
            writeln!(f)?;
            match self.revision_of(i) {
                Some(r) => {
                    write!(f, "revise {} ", r.state)?;
                    weight(f, &Printer::new(self, rule), rule)?;
                    writeln!(f)?;
                }
                None => write!(f, "{}", self.show_rule(rule))?,
            }
        }
        Ok(())
    }
}

/// `weight W [@ LEVEL]` or `hard`.
fn weight(f: &mut Formatter<'_>, p: &Printer<'_>, r: &Rule) -> fmt::Result {
    match &r.weight {
        RuleWeight::Scaled(e) => {
            f.write_str("weight ")?;
            p.int(f, e, 0)?;
        }
        w => write!(f, "{w}")?,
    }
    if r.priority != 0 {
        write!(f, " @ {}", r.priority)?;
    }
    Ok(())
}

/// A stencil's rows, top row first: each cell its group's character, `.` outside every group.
fn drawing(s: &Stencil) -> Vec<String> {
    let mut rows = vec![vec!['.'; s.width as usize]; s.height as usize];
    for g in &s.groups {
        let c = g.name;
        for (dx, dy) in &g.cells {
            let row = s.height as i64 - 1 - i64::from(*dy);
            if let (Ok(row), Ok(col)) = (usize::try_from(row), usize::try_from(*dx)) {
                if let Some(cell) = rows.get_mut(row).and_then(|r| r.get_mut(col)) {
                    *cell = c;
                }
            }
        }
    }
    rows.into_iter().map(|r| r.into_iter().collect()).collect()
}

impl Program {
    /// One rule, with its variables and groups named.
    pub fn show_rule<'a>(&'a self, rule: &'a Rule) -> impl Display + 'a {
        RuleDisplay { program: self, rule }
    }
}

struct RuleDisplay<'a> {
    program: &'a Program,
    rule: &'a Rule,
}

impl Display for RuleDisplay<'_> {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        let r = self.rule;
        let p = Printer::new(self.program, r);
        write!(f, "rule {} ", r.name)?;
        weight(f, &p, r)?;
        writeln!(f, " {{")?;
        // A region rule takes its states from `regions(...)` and has no `at`.
        if r.each.is_none() {
            writeln!(f, "  at {}", scope_name(r.scope))?;
        }
        if let Some(b) = &r.binder {
            write!(f, "  for some {} in ", p.var(b.var))?;
            p.family(f, &b.family)?;
            writeln!(f)?;
        }
        if let Some(each) = &r.each {
            let Regions { states, connectivity, max } = each.regions;
            writeln!(
                f,
                "  for each {} in regions({}, {}, max {max})",
                p.var(each.var),
                states_text(states),
                connectivity.name()
            )?;
        }
        if r.guard != Expr::Bool(true) {
            f.write_str("  when ")?;
            p.clause(f, &r.guard)?;
            writeln!(f)?;
        }
        f.write_str("  then ")?;
        p.clause(f, &r.body)?;
        writeln!(f, "\n}}")
    }
}

/// Prints the expressions of one rule.
struct Printer<'a> {
    program: &'a Program,
    rule: &'a Rule,
    /// The family each window variable ranges over, to name groups.
    families: Vec<Option<&'a Family>>,
}

impl<'a> Printer<'a> {
    fn new(program: &'a Program, rule: &'a Rule) -> Printer<'a> {
        let mut families = vec![None; rule.vars.len()];
        if let Some(b) = &rule.binder {
            if let Some(slot) = families.get_mut(b.var.0 as usize) {
                *slot = Some(&b.family);
            }
        }
        collect_families(&rule.guard, &mut families);
        collect_families(&rule.body, &mut families);
        Printer { program, rule, families }
    }

    fn var(&self, v: VarId) -> &str {
        self.rule.vars.get(v.0 as usize).map_or("?", |i| i.name.as_str())
    }

    /// `mass(P, S)`, `belief(P, S)` or `plausibility(P, S)`.
    fn mass(&self, at: Pos, of: crate::map::evidence::MassOf) -> String {
        format!("{}({}, {})", of.name(), self.pos(at), of.state())
    }

    fn pos(&self, p: Pos) -> String {
        match p {
            Pos::Here => "here".to_owned(),
            Pos::Var(v) => self.var(v).to_owned(),
            Pos::First(v) => format!("first({})", self.var(v)),
            Pos::Last(v) => format!("last({})", self.var(v)),
            Pos::Shifted { base, dx, dy } => format!("{} + ({dx}, {dy})", self.pos(Pos::shifted(base, 0, 0))),
        }
    }

    /// Prints integer arithmetic, in parentheses when its precedence is below
    /// `min` (0: a sum, 1: a product's operand, 2: an operand of unary minus).
    fn int(&self, f: &mut Formatter<'_>, e: &IntExpr, min: u8) -> fmt::Result {
        let prec = match e {
            IntExpr::Binary { op: IntOp::Add | IntOp::Sub, .. } => 0,
            IntExpr::Binary { op: IntOp::Mul | IntOp::Div, .. } => 1,
            IntExpr::Const(c) if *c < 0 => 1,
            _ => 2,
        };
        if prec < min {
            f.write_str("(")?;
        }
        match e {
            IntExpr::Const(c) => write!(f, "{c}")?,
            IntExpr::Size(v) => write!(f, "size({})", self.var(*v))?,
            IntExpr::Mass { at, of } => f.write_str(&self.mass(*at, *of))?,
            IntExpr::Count { var, over, cond } => {
                write!(f, "count({} in ", self.var(*var))?;
                self.pattern(f, over)?;
                f.write_str(": ")?;
                self.expr(f, cond, 0)?;
                f.write_str(")")?;
            }
            IntExpr::Neg(inner) => {
                f.write_str("-")?;
                self.int(f, inner, 2)?;
            }
            IntExpr::Binary { op, lhs, rhs } => {
                self.int(f, lhs, prec)?;
                write!(f, " {} ", op.symbol())?;
                self.int(f, rhs, prec + 1)?;
            }
        }
        if prec < min {
            f.write_str(")")?;
        }
        Ok(())
    }

    fn stencil(&self, id: StencilId) -> Option<&Stencil> {
        self.program.stencils.get(id.0 as usize)
    }

    fn group_name(&self, stencil: StencilId, g: GroupId) -> char {
        self.stencil(stencil).and_then(|s| s.groups.get(g.0 as usize)).map_or('?', |g| g.name)
    }

    fn family(&self, f: &mut Formatter<'_>, family: &Family) -> fmt::Result {
        match family {
            Family::Lines { len, longest, dirs } => {
                if longest > len {
                    write!(f, "lines({len}..{longest}")?;
                } else {
                    write!(f, "lines({len}")?;
                }
                for d in dirs {
                    write!(f, ", {d}")?;
                }
                f.write_str(")")
            }
            Family::Rects { w, h, rotations: false } => write!(f, "rects({w}, {h})"),
            Family::Rects { w, h, rotations: true } => write!(f, "rects({w}, {h}, rotations)"),
            Family::Placements { stencil, on, orientations, .. } => {
                let name = self.stencil(*stencil).map_or("?", |s| s.name.as_str());
                match on {
                    Some(g) => write!(f, "placements({name} on {}", self.group_name(*stencil, *g))?,
                    None => write!(f, "placements({name}")?,
                }
                match orientations {
                    Orientations::One => f.write_str(")"),
                    Orientations::Rotations => f.write_str(", rotations)"),
                    Orientations::Symmetries => f.write_str(", symmetries)"),
                }
            }
        }
    }

    fn pattern(&self, f: &mut Formatter<'_>, p: &Pattern) -> fmt::Result {
        match p {
            Pattern::Here => f.write_str("here"),
            Pattern::Moore(r) => write!(f, "moore({r})"),
            Pattern::VonNeumann(r) => write!(f, "vonneumann({r})"),
            Pattern::Rect { w, h, dx, dy } => write!(f, "rect({w}, {h}) at ({dx}, {dy})"),
            Pattern::Window(v) => f.write_str(self.var(*v)),
            Pattern::Group(v, g) => {
                let group = match self.families.get(v.0 as usize) {
                    Some(Some(Family::Placements { stencil, .. })) => self.group_name(*stencil, *g),
                    _ => '?',
                };
                write!(f, "{}.{group}", self.var(*v))
            }
            Pattern::Around(p, at) => {
                self.pattern(f, p)?;
                write!(f, " around {}", self.pos(*at))
            }
            Pattern::Region(v) => f.write_str(self.var(*v)),
            Pattern::Border(v) => write!(f, "border({})", self.var(*v)),
            Pattern::Except(a, b) => {
                self.pattern(f, a)?;
                f.write_str(" except ")?;
                if matches!(**b, Pattern::Except(..)) {
                    f.write_str("(")?;
                    self.pattern(f, b)?;
                    f.write_str(")")
                } else {
                    self.pattern(f, b)
                }
            }
        }
    }

    /// Prints a guard or body, one top-level conjunct per line.
    fn clause(&self, f: &mut Formatter<'_>, e: &Expr) -> fmt::Result {
        match e {
            Expr::And(parts) if parts.len() > 1 => {
                for (i, part) in parts.iter().enumerate() {
                    if i > 0 {
                        f.write_str("\n   and ")?;
                    }
                    self.expr(f, part, 2)?;
                }
                Ok(())
            }
            other => self.expr(f, other, 0),
        }
    }

    /// Prints `e`, in parentheses when its precedence is below `min`
    /// (0: anything, 1: a conjunct, 2: an operand of `not`).
    fn expr(&self, f: &mut Formatter<'_>, e: &Expr, min: u8) -> fmt::Result {
        let (prec, parts, sep) = match e {
            Expr::Or(parts) => (0, parts, " or "),
            Expr::And(parts) => (1, parts, " and "),
            _ => return self.atom(f, e),
        };
        if prec < min {
            f.write_str("(")?;
        }
        for (i, part) in parts.iter().enumerate() {
            if i > 0 {
                f.write_str(sep)?;
            }
            self.expr(f, part, prec + 1)?;
        }
        if parts.is_empty() {
            f.write_str(if prec == 0 { "false" } else { "true" })?;
        }
        if prec < min {
            f.write_str(")")?;
        }
        Ok(())
    }

    fn atom(&self, f: &mut Formatter<'_>, e: &Expr) -> fmt::Result {
        match e {
            Expr::Bool(b) => write!(f, "{b}"),
            Expr::Not(inner) => match &**inner {
                Expr::Is { view, at, states, .. } => {
                    write!(f, "{}({}) is not {states}", view_name(*view), self.pos(*at))
                }
                Expr::IsFused { at, of, .. } => {
                    write!(f, "cell({}) is not fused({})", self.pos(*at), self.pos(*of))
                }
                other => {
                    f.write_str("not ")?;
                    self.expr(f, other, 2)
                }
            },
            Expr::Is { view, at, states, .. } => {
                write!(f, "{}({}) is {states}", view_name(*view), self.pos(*at))
            }
            Expr::Mass { at, of, cmp, bound, .. } => {
                write!(f, "{} {cmp} ", self.mass(*at, *of))?;
                match bound {
                    MassBound::Ratio(r) => write!(f, "{r}"),
                    MassBound::Mass(q, other) => f.write_str(&self.mass(*q, *other)),
                }
            }
            Expr::IsFused { at, of, .. } => {
                write!(f, "cell({}) is fused({})", self.pos(*at), self.pos(*of))
            }
            Expr::Compare { lhs, cmp, rhs, .. } => {
                self.int(f, lhs, 0)?;
                write!(f, " {cmp} ")?;
                self.int(f, rhs, 0)
            }
            Expr::Count { var, over, cond, cmp, bound, .. } => {
                write!(f, "count({} in ", self.var(*var))?;
                self.pattern(f, over)?;
                f.write_str(": ")?;
                self.expr(f, cond, 0)?;
                write!(f, ") {cmp} {bound}")
            }
            Expr::All { var, over, cond, .. } | Expr::Any { var, over, cond, .. } => {
                let q = if matches!(e, Expr::All { .. }) { "all" } else { "any" };
                write!(f, "{q}({} in ", self.var(*var))?;
                self.pattern(f, over)?;
                f.write_str(": ")?;
                self.expr(f, cond, 0)?;
                f.write_str(")")
            }
            Expr::Some { var, over, cond, .. } => {
                write!(f, "some({} in ", self.var(*var))?;
                self.family(f, over)?;
                f.write_str(": ")?;
                self.expr(f, cond, 0)?;
                f.write_str(")")
            }
            Expr::Or(_) | Expr::And(_) => self.expr(f, e, 0),
        }
    }
}

/// [`collect_families`] inside the counts of integer arithmetic.
fn collect_int_families<'a>(e: &'a IntExpr, out: &mut Vec<Option<&'a Family>>) {
    match e {
        IntExpr::Const(_) | IntExpr::Size(_) | IntExpr::Mass { .. } => {}
        IntExpr::Count { cond, .. } => collect_families(cond, out),
        IntExpr::Neg(inner) => collect_int_families(inner, out),
        IntExpr::Binary { lhs, rhs, .. } => {
            collect_int_families(lhs, out);
            collect_int_families(rhs, out);
        }
    }
}

/// A state set as `regions(...)` takes it: a word for one state or a named set, else braces.
fn states_text(states: crate::map::StateSet) -> String {
    // `any` is a keyword, not an argument.
    if states == crate::map::StateSet::ALL {
        return states.to_string();
    }
    scope_name(states)
}

/// `uncertain`, `fixed` and `any` by name, other sets as listed.
pub(crate) fn scope_name(scope: crate::map::StateSet) -> String {
    use crate::map::StateSet;
    match scope {
        StateSet::UNCERTAIN => "uncertain".into(),
        StateSet::FIXED => "fixed".into(),
        StateSet::ALL => "any".into(),
        other => other.to_string(),
    }
}

fn view_name(view: View) -> &'static str {
    match view {
        View::Fused => "fused",
        View::Assumed => "cell",
    }
}

/// Records the family of every `some` variable in `e`.
fn collect_families<'a>(e: &'a Expr, out: &mut Vec<Option<&'a Family>>) {
    match e {
        Expr::Bool(_) | Expr::Is { .. } | Expr::IsFused { .. } | Expr::Mass { .. } => {}
        Expr::Not(inner) => collect_families(inner, out),
        Expr::And(parts) | Expr::Or(parts) => parts.iter().for_each(|p| collect_families(p, out)),
        Expr::Count { cond, .. } | Expr::All { cond, .. } | Expr::Any { cond, .. } => collect_families(cond, out),
        Expr::Compare { lhs, rhs, .. } => {
            collect_int_families(lhs, out);
            collect_int_families(rhs, out);
        }
        Expr::Some { var, over, cond, .. } => {
            if let Some(slot) = out.get_mut(var.0 as usize) {
                *slot = Some(over);
            }
            collect_families(cond, out)
        }
    }
}

/// A family as `show` prints it inside `rule` (stencil and group names resolved).
#[cfg_attr(not(feature = "lsp"), allow(dead_code))]
pub(crate) fn family_text(program: &Program, rule: &Rule, family: &Family) -> String {
    struct Shown<'a>(Printer<'a>, &'a Family);
    impl Display for Shown<'_> {
        fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
            self.0.family(f, self.1)
        }
    }
    Shown(Printer::new(program, rule), family).to_string()
}

/// A pattern as `show` prints it inside `rule` (variable and group names resolved).
#[cfg_attr(not(feature = "lsp"), allow(dead_code))]
pub(crate) fn pattern_text(program: &Program, rule: &Rule, pattern: &Pattern) -> String {
    struct Shown<'a>(Printer<'a>, &'a Pattern);
    impl Display for Shown<'_> {
        fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
            self.0.pattern(f, self.1)
        }
    }
    Shown(Printer::new(program, rule), pattern).to_string()
}
