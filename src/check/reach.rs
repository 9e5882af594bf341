//! How far from its anchor a checked rule reads the map: its **reach**.
//!
//! An instance at cell c reads, through its scope, guard, body and weight, the
//! fused states, masses and assumed states of cells within a Chebyshev distance
//! of c: the largest neighbourhood, rectangle, window or stencil it looks
//! through, plus every offset (`here + (dx, dy)`, `around`) on the way. A change
//! of the map farther than that from c leaves the instance as it was, which is
//! what live re-derivation ([`crate::session`]) relies on. Rules over
//! `regions(...)` read a whole connected region of the map, however far it
//! extends: their reach is unbounded.

use crate::ir::{Anchor, Expr, Family, IntExpr, MassBound, Pattern, Pos, Program, Rule, RuleWeight, VarId};

/// How far the rules of a program read from their anchor cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reach {
    /// Every cell read lies within this Chebyshev distance of the anchor (0: the anchor alone).
    Within(u32),
    /// A rule ranges over `regions(...)`, whose cells may lie anywhere on the map.
    Unbounded,
}

impl Reach {
    /// The radius, `None` when unbounded.
    pub fn radius(self) -> Option<u32> {
        match self {
            Reach::Within(r) => Some(r),
            Reach::Unbounded => None,
        }
    }

    /// `4`, or `unbounded`.
    fn short(self) -> String {
        self.radius().map_or("unbounded".to_owned(), |r| r.to_string())
    }

    fn max(self, other: Reach) -> Reach {
        match (self, other) {
            (Reach::Within(a), Reach::Within(b)) => Reach::Within(a.max(b)),
            _ => Reach::Unbounded,
        }
    }
}

impl std::fmt::Display for Reach {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Reach::Within(r) => write!(f, "{r} cells"),
            Reach::Unbounded => f.write_str("unbounded (regions)"),
        }
    }
}

impl Program {
    /// The largest reach of its rules ([`Rule::reach`]); `Within(0)` for a program without rules.
    pub fn reach(&self) -> Reach {
        self.rules.iter().fold(Reach::Within(0), |r, rule| r.max(rule.reach(self)))
    }

    /// The program's reach as a comment for `gridlore show`: the radius, then each rule's.
    pub fn reach_comment(&self) -> String {
        let rules: Vec<String> = self.rules.iter().map(|r| format!("{} {}", r.name, r.reach(self).short())).collect();
        let whole = match self.reach() {
            Reach::Within(r) => format!("an instance reads the map up to {r} cells from its anchor"),
            Reach::Unbounded => "unbounded: a rule ranges over regions(...), which may extend anywhere".to_owned(),
        };
        format!("# reach: {whole} (Chebyshev distance; by rule: {})", rules.join(", "))
    }

    /// Whether some rule reads fused masses (a mass test, or a mass-scaled weight):
    /// otherwise only the categorical states of the map matter.
    pub fn reads_masses(&self) -> bool {
        self.rules.iter().any(|r| r.walk(self).masses)
    }
}

impl Rule {
    /// How far from its anchor an instance of this rule reads the map:
    /// [`Reach::Unbounded`] for a rule `for each` region.
    pub fn reach(&self, program: &Program) -> Reach {
        let walk = self.walk(program);
        if walk.unbounded || self.each.is_some() {
            Reach::Unbounded
        } else {
            Reach::Within(walk.reach)
        }
    }

    fn walk<'a>(&self, program: &'a Program) -> Walk<'a> {
        let mut walk = Walk { program, radius: vec![0; self.vars.len()], unbounded: false, masses: false, reach: 0 };
        if let Some(binder) = &self.binder {
            let r = walk.family(&binder.family);
            walk.bind(binder.var, r);
        }
        walk.expr(&self.guard);
        walk.expr(&self.body);
        if let RuleWeight::Scaled(w) = &self.weight {
            walk.int(w);
        }
        walk
    }
}

/// The walk over a rule's expressions: each variable's farthest cell from the
/// anchor, and the farthest cell read so far.
struct Walk<'a> {
    program: &'a Program,
    /// Per variable, the largest distance from the anchor of a cell it may stand for
    /// (a cell variable) or contain (a window variable).
    radius: Vec<u32>,
    unbounded: bool,
    /// Whether a mass is read.
    masses: bool,
    reach: u32,
}

impl Walk<'_> {
    fn bind(&mut self, v: VarId, r: u32) {
        if let Some(slot) = self.radius.get_mut(v.0 as usize) {
            *slot = r;
        }
    }

    fn var(&self, v: VarId) -> u32 {
        self.radius.get(v.0 as usize).copied().unwrap_or(0)
    }

    fn read(&mut self, r: u32) {
        self.reach = self.reach.max(r);
    }

    fn pos(&self, p: Pos) -> u32 {
        let (anchor, dx, dy) = p.split();
        let base = match anchor {
            Anchor::Here => 0,
            Anchor::Var(v) | Anchor::First(v) | Anchor::Last(v) => self.var(v),
        };
        base.saturating_add(dx.unsigned_abs().max(dy.unsigned_abs()))
    }

    /// The farthest cell of a family's windows through the anchor.
    fn family(&self, f: &Family) -> u32 {
        match f {
            Family::Lines { len, longest, .. } => (*longest).max(*len).saturating_sub(1),
            Family::Rects { w, h, .. } => (*w).max(*h).saturating_sub(1),
            Family::Placements { stencil, .. } => {
                let s = &self.program.stencils[stencil.0 as usize];
                s.width.max(s.height).saturating_sub(1)
            }
        }
    }

    /// The farthest cell of a pattern centred `centre` cells from the anchor.
    fn pattern(&mut self, p: &Pattern, centre: u32) -> u32 {
        match p {
            Pattern::Here => centre,
            Pattern::Moore(r) | Pattern::VonNeumann(r) => centre.saturating_add(*r),
            Pattern::Rect { w, h, dx, dy } => {
                let far =
                    |d: i32, n: u32| d.unsigned_abs().max((i64::from(d) + i64::from(n) - 1).unsigned_abs() as u32);
                centre.saturating_add(far(*dx, *w).max(far(*dy, *h)))
            }
            Pattern::Window(v) | Pattern::Group(v, _) => self.var(*v),
            Pattern::Except(a, b) => {
                let a = self.pattern(a, centre);
                a.max(self.pattern(b, centre))
            }
            Pattern::Around(inner, at) => {
                let c = self.pos(*at);
                self.pattern(inner, c)
            }
            Pattern::Region(_) | Pattern::Border(_) => {
                self.unbounded = true;
                0
            }
        }
    }

    fn over(&mut self, var: VarId, over: &Pattern, cond: &Expr) {
        let r = self.pattern(over, 0);
        self.read(r);
        self.bind(var, r);
        self.expr(cond);
    }

    fn expr(&mut self, e: &Expr) {
        match e {
            Expr::Bool(_) => {}
            Expr::Not(inner) => self.expr(inner),
            Expr::And(es) | Expr::Or(es) => es.iter().for_each(|e| self.expr(e)),
            Expr::Is { at, .. } => self.read(self.pos(*at)),
            Expr::IsFused { at, of, .. } => self.read(self.pos(*at).max(self.pos(*of))),
            Expr::Mass { at, bound, .. } => {
                self.masses = true;
                self.read(self.pos(*at));
                if let MassBound::Mass(q, _) = bound {
                    self.read(self.pos(*q));
                }
            }
            Expr::Compare { lhs, rhs, .. } => {
                self.int(lhs);
                self.int(rhs);
            }
            Expr::Count { var, over, cond, .. }
            | Expr::All { var, over, cond, .. }
            | Expr::Any { var, over, cond, .. } => self.over(*var, over, cond),
            Expr::Some { var, over, cond, .. } => {
                let r = self.family(over);
                self.read(r);
                self.bind(*var, r);
                self.expr(cond);
            }
        }
    }

    fn int(&mut self, e: &IntExpr) {
        match e {
            IntExpr::Const(_) => {}
            // A window's size is its shape's; a region's size needs the whole region.
            IntExpr::Size(_) => {}
            IntExpr::Mass { at, .. } => {
                self.masses = true;
                self.read(self.pos(*at));
            }
            IntExpr::Count { var, over, cond } => self.over(*var, over, cond),
            IntExpr::Neg(inner) => self.int(inner),
            IntExpr::Binary { lhs, rhs, .. } => {
                self.int(lhs);
                self.int(rhs);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reach(source: &str) -> Reach {
        crate::check::analyse(source, &[]).expect("valid program").program.reach()
    }

    #[test]
    fn the_office_rules_read_up_to_a_wall_window() {
        let office = crate::check::analyse(crate::OFFICE_RULES, &[]).expect("office rules").program;
        // wall_len 5: a window through the cell reaches 4 cells away; moore(1) one.
        assert_eq!(office.reach(), Reach::Within(4));
        let by_rule: Vec<Reach> = office.rules.iter().map(|r| r.reach(&office)).collect();
        assert!(by_rule.contains(&Reach::Within(1)), "{by_rule:?}");
        assert_eq!(
            office.reach_comment(),
            "# reach: an instance reads the map up to 4 cells from its anchor (Chebyshev distance; by rule: \
             default 0, empty 1, wall 4, unexplored 1)"
        );
    }

    #[test]
    fn offsets_patterns_and_regions() {
        assert_eq!(reach("rule r weight 1 { then cell(here) is empty }"), Reach::Within(0));
        assert_eq!(reach("rule r weight 1 { then cell(here + (2, -3)) is empty }"), Reach::Within(3));
        assert_eq!(
            reach("rule r weight 1 { then count(n in moore(2): cell(n + (1, 0)) is empty) >= 3 }"),
            Reach::Within(3)
        );
        assert_eq!(
            reach("rule r weight 1 { then all(n in moore(1) around here + (0, 4): cell(n) is empty) }"),
            Reach::Within(5)
        );
        assert_eq!(
            reach("rule r weight 1 { for some w in lines(7) then all(n in w: cell(n) is occupied) }"),
            Reach::Within(6)
        );
        assert_eq!(
            reach("rule r weight 1 { for each g in regions(unknown, moore, max 9) then cell(here) is empty }"),
            Reach::Unbounded
        );
        let regions = "rule r weight 1 { for each g in regions(unknown, moore, max 9) then cell(here) is empty }";
        let program = crate::check::analyse(regions, &[]).expect("valid program").program;
        assert!(program.reach_comment().starts_with("# reach: unbounded: a rule ranges over regions"));
        assert!(program.reach_comment().ends_with("by rule: r unbounded)"), "{}", program.reach_comment());
    }
}
