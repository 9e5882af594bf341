//! Patterns (sets of cells) and families (sets of windows).

use super::error::{CheckError, Kind};
use super::limits::*;
use super::scope::RuleScope;
use super::types::Type;
use super::{Checker, Global};
use crate::ast::{self, ArgKind, DomainKind, OffsetKind};
use crate::diag::suggest;
use crate::diag::Span;
use crate::ir::{Connectivity, Direction, Family, GroupId, Orientations, Pattern, Regions, StencilId, VarKind};

/// A checked domain: which of the three it is decides where it may stand.
enum Dom {
    Pattern(Pattern),
    Family(Family),
    Regions(Regions),
}

/// The shapes, in the order suggestions are tried.
pub(crate) const SHAPES: [&str; 8] =
    ["moore", "vonneumann", "rect", "lines", "rects", "placements", "regions", "border"];

impl Checker {
    /// A domain that must be a pattern.
    pub(super) fn pattern(&mut self, sc: &mut RuleScope, d: &ast::Domain) -> Option<Pattern> {
        match self.domain(sc, d)? {
            Dom::Pattern(p) => Some(p),
            Dom::Regions(_) => {
                self.regions_misplaced(d.span);
                None
            }
            Dom::Family(_) => {
                self.errors.push(CheckError::TypeMismatch {
                    expected: Type::Pattern.into(),
                    found: Type::Family.into(),
                    span: d.span.into(),
                    help: Some(
                        "a family is a set of windows; pick one with `some(w in FAMILY: ...)` or `for some w in FAMILY`, then use `w`".into(),
                    ),
                });
                None
            }
        }
    }

    /// A domain that must be a family.
    pub(super) fn family(&mut self, sc: &mut RuleScope, d: &ast::Domain) -> Option<Family> {
        match self.domain(sc, d)? {
            Dom::Family(f) => Some(f),
            Dom::Regions(_) => {
                self.regions_misplaced(d.span);
                None
            }
            Dom::Pattern(_) => {
                self.errors.push(CheckError::TypeMismatch {
                    expected: Type::Family.into(),
                    found: Type::Pattern.into(),
                    span: d.span.into(),
                    help: Some(
                        "`some` and `for some` range over `lines(...)`, `rects(...)` or `placements(...)`; quantify over a pattern with `all` or `any`".into(),
                    ),
                });
                None
            }
        }
    }

    /// The domain of `for each`: `regions(...)`.
    pub(super) fn regions_domain(&mut self, sc: &mut RuleScope, d: &ast::Domain) -> Option<Regions> {
        match self.domain(sc, d)? {
            Dom::Regions(r) => Some(r),
            Dom::Pattern(_) | Dom::Family(_) => {
                self.errors.push(CheckError::TypeMismatch {
                    expected: Kind::Regions,
                    found: Type::Family.into(),
                    span: d.span.into(),
                    help: Some(
                        "`for each` ranges over `regions(STATES, vonneumann | moore, max N)`; windows through a cell \
                         are bound with `for some w in FAMILY`"
                            .into(),
                    ),
                });
                None
            }
        }
    }

    fn regions_misplaced(&mut self, span: Span) {
        self.errors.push(CheckError::Misplaced {
            what: "`regions(...)` stands only in `for each`".into(),
            span: span.into(),
            label: "regions".into(),
            help: "write `for each r in regions(...)` after the weight: one instance per region".into(),
        });
    }

    fn domain(&mut self, sc: &mut RuleScope, d: &ast::Domain) -> Option<Dom> {
        match &d.node {
            DomainKind::Here => Some(Dom::Pattern(Pattern::Here)),
            DomainKind::Name(name) => {
                let var = self.variable(sc, name, Type::Pattern)?;
                match sc.info(var).map(|i| i.kind) {
                    Some(VarKind::Window) => Some(Dom::Pattern(Pattern::Window(var))),
                    Some(VarKind::Region) => Some(Dom::Pattern(Pattern::Region(var))),
                    _ => {
                        self.errors.push(CheckError::TypeMismatch {
                            expected: Type::Pattern.into(),
                            found: Type::Cell.into(),
                            span: name.span.into(),
                            help: Some(format!(
                                "`{}` is a single cell; patterns around it are not supported, write `here` or a pattern such as `moore(1)`",
                                name.node
                            )),
                        });
                        None
                    }
                }
            }
            DomainKind::Group { var, group } => self.group(sc, var, group).map(Dom::Pattern),
            DomainKind::Shape { name, args, shift: None, around: None } if name.node == "border" => {
                self.border(sc, args, d.span).map(Dom::Pattern)
            }
            DomainKind::Shape { name, args, shift, around } => {
                let dom = self.shape(name, args, d.span)?;
                let dom = match (dom, shift) {
                    (dom, None) => Some(dom),
                    (Dom::Pattern(Pattern::Rect { w, h, .. }), Some(shift)) => {
                        let dx = self.offset(&shift.dx);
                        let dy = self.offset(&shift.dy);
                        Some(Dom::Pattern(Pattern::Rect { w, h, dx: dx?, dy: dy? }))
                    }
                    (_, Some(shift)) => {
                        self.errors.push(CheckError::MisplacedOffset { span: shift.span.into() });
                        None
                    }
                }?;
                let Some(around) = around else { return Some(dom) };
                let centre = self.position(sc, around);
                match dom {
                    Dom::Pattern(p @ (Pattern::Moore(_) | Pattern::VonNeumann(_) | Pattern::Rect { .. })) => {
                        Some(Dom::Pattern(Pattern::Around(Box::new(p), centre?)))
                    }
                    _ => {
                        self.errors.push(CheckError::Misplaced {
                            what: "`around` moves a pattern centred on a cell".into(),
                            span: d.span.into(),
                            label: "not `moore`, `vonneumann` or `rect`".into(),
                            help: "write `moore(r) around P`, `vonneumann(r) around P` or `rect(w, h) around P`".into(),
                        });
                        None
                    }
                }
            }
            DomainKind::Except(a, b) => {
                let a = self.pattern(sc, a);
                let b = self.pattern(sc, b);
                Some(Dom::Pattern(Pattern::Except(Box::new(a?), Box::new(b?))))
            }
        }
    }

    /// `border(r)` of a region variable.
    fn border(&mut self, sc: &RuleScope, args: &[ast::Arg], span: Span) -> Option<Pattern> {
        let name = match args {
            [arg] => match &arg.node {
                ArgKind::Name(n) => Some(n),
                _ => None,
            },
            _ => None,
        };
        let Some(name) = name else {
            self.errors.push(CheckError::Arity {
                name: "border".into(),
                expected: "one region",
                found: args.len(),
                span: span.into(),
                help: "write the region variable of `for each`, as in `border(r)`".into(),
            });
            return None;
        };
        let var = self.variable(sc, name, Type::Region)?;
        if sc.info(var).map(|i| i.kind) == Some(VarKind::Region) {
            return Some(Pattern::Border(var));
        }
        self.errors.push(CheckError::TypeMismatch {
            expected: Type::Region.into(),
            found: match sc.info(var).map(|i| i.kind) {
                Some(VarKind::Window) => Type::Window.into(),
                _ => Type::Cell.into(),
            },
            span: name.span.into(),
            help: Some("`border` is the ring of cells around a region bound by `for each r in regions(...)`".into()),
        });
        None
    }

    /// `regions(STATES, vonneumann | moore, max N)`.
    fn regions(&mut self, name: &ast::Ident, args: &[ast::Arg], span: Span) -> Option<Dom> {
        if args.len() != 3 {
            self.errors.push(CheckError::Arity {
                name: name.node.clone(),
                expected: "three arguments",
                found: args.len(),
                span: span.into(),
                help: "write the states, the connectivity and the largest size, as in \
                       `regions({unknown, conflict}, vonneumann, max 40)`"
                    .into(),
            });
            return None;
        }
        let states = match &args[0].node {
            ArgKind::States(s) => self.states(s),
            ArgKind::Name(n) => {
                let word = crate::diag::Spanned::new(ast::StatesKind::Word(n.clone()), n.span);
                self.states(&word)
            }
            _ => {
                self.errors.push(CheckError::TypeMismatch {
                    expected: Type::States.into(),
                    found: Type::Int.into(),
                    span: args[0].span.into(),
                    help: Some("the first argument names the regions' states, as in `{unknown, conflict}`".into()),
                });
                None
            }
        };
        let connectivity = match &args[1].node {
            ArgKind::Name(n) if n.node == "vonneumann" => Some(Connectivity::VonNeumann),
            ArgKind::Name(n) if n.node == "moore" => Some(Connectivity::Moore),
            ArgKind::Name(n) => {
                let help = match suggest::closest(&n.node, ["vonneumann", "moore"]) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => "`vonneumann`: cells that share an edge connect; `moore`: a corner is enough".into(),
                };
                self.errors.push(CheckError::UnknownName {
                    kind: "connectivity",
                    name: n.node.clone(),
                    span: n.span.into(),
                    help: Some(help),
                });
                None
            }
            _ => {
                self.errors.push(CheckError::TypeMismatch {
                    expected: Kind::Connectivity,
                    found: Type::Int.into(),
                    span: args[1].span.into(),
                    help: Some("`vonneumann`: cells that share an edge connect; `moore`: a corner is enough".into()),
                });
                None
            }
        };
        let max = match &args[2].node {
            ArgKind::Max(e) => self.int_expr(e).and_then(|v| {
                if v < 1 || v > i64::from(MAX_REGION) {
                    self.errors.push(CheckError::SizeOutOfRange {
                        what: "the largest region".into(),
                        value: i128::from(v),
                        min: 1,
                        max: i64::from(MAX_REGION),
                        span: args[2].span.into(),
                        help: format!("a region's instance reads all its cells; the limit is {MAX_REGION}"),
                    });
                    return None;
                }
                u32::try_from(v).ok()
            }),
            _ => {
                self.errors.push(CheckError::Misplaced {
                    what: "the third argument of `regions` is `max N`".into(),
                    span: args[2].span.into(),
                    label: "expected `max N`".into(),
                    help: "write the largest region taken, as in `max 40`; larger components get no instance".into(),
                });
                None
            }
        };
        let states = states?;
        if states.is_empty() {
            return None;
        }
        Some(Dom::Regions(Regions { states, connectivity: connectivity?, max: max? }))
    }

    fn group(&mut self, sc: &RuleScope, var: &ast::Ident, group: &ast::Ident) -> Option<Pattern> {
        let id = self.variable(sc, var, Type::Window)?;
        let stencil = match (sc.info(id).map(|i| i.kind), sc.family(id)) {
            (Some(VarKind::Window), Some(Family::Placements { stencil, .. })) => *stencil,
            (Some(VarKind::Window), None) => return None,
            (kind, family) => {
                let found = match (kind, family) {
                    (Some(VarKind::Window), Some(Family::Lines { .. })) => Kind::LinesWindow,
                    (Some(VarKind::Window), Some(Family::Rects { .. })) => Kind::RectsWindow,
                    _ => Kind::Type(Type::Cell),
                };
                self.errors.push(CheckError::TypeMismatch {
                    expected: Kind::StencilPlacement,
                    found,
                    span: var.span.into(),
                    help: Some(format!("groups belong to stencils: bind `{}` with `placements(S)`", var.node)),
                });
                return None;
            }
        };
        let gid = self.group_id(stencil, group)?;
        Some(Pattern::Group(id, gid))
    }

    /// The group called `group` in the stencil, or an error listing the groups.
    fn group_id(&mut self, stencil: StencilId, group: &ast::Ident) -> Option<GroupId> {
        let s = self.stencils.get(stencil.0 as usize)?;
        let mut chars = group.node.chars();
        let found = match (chars.next(), chars.next()) {
            (Some(c), None) => s.groups.iter().position(|g| g.name == c),
            _ => None,
        };
        if let Some(i) = found {
            return Some(GroupId(i as u32));
        }
        let names: Vec<String> = s.groups.iter().map(|g| format!("`{}`", g.name)).collect();
        self.errors.push(CheckError::UnknownGroup {
            stencil: s.name.clone(),
            group: group.node.clone(),
            span: group.span.into(),
            help: format!("a group is one character of the drawing; `{}` has {}", s.name, names.join(", ")),
        });
        None
    }

    fn shape(&mut self, name: &ast::Ident, args: &[ast::Arg], span: Span) -> Option<Dom> {
        let arity = |this: &mut Checker, expected: &'static str, ok: bool, help: &str| {
            if !ok {
                this.errors.push(CheckError::Arity {
                    name: name.node.clone(),
                    expected,
                    found: args.len(),
                    span: span.into(),
                    help: help.into(),
                });
            }
            ok
        };
        match name.node.as_str() {
            "regions" => self.regions(name, args, span),
            "border" => {
                self.errors.push(CheckError::Misplaced {
                    what: "`border(r)` takes no offset and no `around`".into(),
                    span: span.into(),
                    label: "border".into(),
                    help: "write `border(r)` alone: the cells around the region".into(),
                });
                None
            }
            "moore" | "vonneumann" => {
                if !arity(self, "one argument", args.len() == 1, "write the radius, as in `moore(1)`") {
                    return None;
                }
                let r = self.size(&args[0], &format!("the radius of `{}`", name.node), 1, MAX_RADIUS)?;
                Some(Dom::Pattern(if name.node == "moore" { Pattern::Moore(r) } else { Pattern::VonNeumann(r) }))
            }
            "rect" => {
                if !arity(self, "two arguments", args.len() == 2, "write width and height, as in `rect(3, 2)`") {
                    return None;
                }
                let w = self.size(&args[0], "the width of `rect`", 1, MAX_RECT_SIDE);
                let h = self.size(&args[1], "the height of `rect`", 1, MAX_RECT_SIDE);
                let (w, h) = (w?, h?);
                // Centred: for even sides the extra cell lies right of / above the centre.
                Some(Dom::Pattern(Pattern::Rect { w, h, dx: -(((w - 1) / 2) as i32), dy: -(((h - 1) / 2) as i32) }))
            }
            "rects" => {
                if !arity(
                    self,
                    "two or three arguments",
                    (2..=3).contains(&args.len()),
                    "write width and height, then optionally `rotations`, as in `rects(3, 2, rotations)`",
                ) {
                    return None;
                }
                let w = self.size(&args[0], "the width of `rects`", 1, MAX_RECTS_SIDE);
                let h = self.size(&args[1], "the height of `rects`", 1, MAX_RECTS_SIDE);
                let rotations = match args.get(2) {
                    None => Some(false),
                    Some(arg) => self.orientations(arg),
                };
                let (w, h, rotations) = (w?, h?, rotations?);
                Some(Dom::Family(Family::Rects { w, h, rotations: rotations && w != h }))
            }
            "lines" => {
                if !arity(
                    self,
                    "a length and up to four directions",
                    (1..=5).contains(&args.len()),
                    "write the length, then optionally directions, as in `lines(5, horizontal, vertical)`",
                ) {
                    return None;
                }
                let (len, longest) = match &args[0].node {
                    ArgKind::Range(from, to) => {
                        let lo = self.range_end(from, "the shortest length of `lines`");
                        let hi = self.range_end(to, "the longest length of `lines`");
                        match (lo, hi) {
                            (Some(lo), Some(hi)) if lo > hi => {
                                self.errors.push(CheckError::SizeOutOfRange {
                                    what: "the longest length of `lines`".into(),
                                    value: i128::from(hi),
                                    min: i64::from(lo),
                                    max: i64::from(MAX_LINE),
                                    span: args[0].span.into(),
                                    help: "a range runs from the shorter length to the longer: `lines(3..10)`".into(),
                                });
                                (None, None)
                            }
                            (lo, hi) => (lo, hi),
                        }
                    }
                    _ => {
                        let len = self.size(&args[0], "the length of `lines`", 1, MAX_LINE);
                        (len, len)
                    }
                };
                let dirs = if args.len() == 1 { Some(Direction::ALL.to_vec()) } else { self.directions(&args[1..]) };
                Some(Dom::Family(Family::Lines { len: len?, longest: longest?, dirs: dirs? }))
            }
            "placements" => {
                if !arity(
                    self,
                    "one or two arguments",
                    (1..=2).contains(&args.len()),
                    "write the stencil, then optionally `rotations` or `symmetries`, as in `placements(chair on L, rotations)`",
                ) {
                    return None;
                }
                let orientations = match args.get(1) {
                    None => Some(Orientations::One),
                    Some(arg) => self.orientation_kind(arg),
                };
                let (stencil_name, group) = match &args[0].node {
                    ArgKind::Name(n) => (n, None),
                    ArgKind::On { stencil, group } => (stencil, Some(group)),
                    ArgKind::Int(_) | ArgKind::Expr(_) | ArgKind::Max(_) | ArgKind::States(_) | ArgKind::Range(..) => {
                        self.errors.push(CheckError::TypeMismatch {
                            expected: Type::Stencil.into(),
                            found: Type::Int.into(),
                            span: args[0].span.into(),
                            help: Some("write a stencil name, as in `placements(chair)`".into()),
                        });
                        return None;
                    }
                };
                let stencil = self.stencil(stencil_name)?;
                let on = match group {
                    Some(g) => Some(self.group_id(stencil, g)?),
                    None => None,
                };
                let orientations = orientations?;
                let turns = self.stencils.get(stencil.0 as usize).map(|s| s.turns(orientations))?;
                Some(Dom::Family(Family::Placements { stencil, on, orientations, turns }))
            }
            other => {
                let help = match suggest::closest(other, SHAPES) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => {
                        "patterns are `moore`, `vonneumann` and `rect`; families are `lines`, `rects` and `placements`"
                            .into()
                    }
                };
                self.errors.push(CheckError::UnknownName {
                    kind: "pattern or family",
                    name: other.into(),
                    span: name.span.into(),
                    help: Some(help),
                });
                None
            }
        }
    }

    /// `rotations` or `symmetries` (the same for rectangles: a mirrored
    /// rectangle is the rectangle): true; any other argument is an error.
    fn orientations(&mut self, arg: &ast::Arg) -> Option<bool> {
        self.orientation_kind(arg).map(|o| o != Orientations::One)
    }

    /// `rotations` or `symmetries`; any other argument is an error.
    fn orientation_kind(&mut self, arg: &ast::Arg) -> Option<Orientations> {
        match &arg.node {
            ArgKind::Name(n) if n.node == "rotations" => Some(Orientations::Rotations),
            ArgKind::Name(n) if n.node == "symmetries" => Some(Orientations::Symmetries),
            ArgKind::Name(n) => {
                self.errors.push(CheckError::UnknownName {
                    kind: "orientation option",
                    name: n.node.clone(),
                    span: n.span.into(),
                    help: Some("write `rotations` (or `symmetries`) to take both orientations".into()),
                });
                None
            }
            _ => {
                self.errors.push(CheckError::TypeMismatch {
                    expected: Kind::Orientations,
                    found: Type::Int.into(),
                    span: arg.span.into(),
                    help: Some("the orientations of `rects` and `placements` are `rotations` or `symmetries`".into()),
                });
                None
            }
        }
    }

    /// One end of a range of line lengths, within `1..=MAX_LINE`.
    fn range_end(&mut self, e: &ast::IntExpr, what: &str) -> Option<u32> {
        let arg = crate::diag::Spanned::new(ArgKind::Expr(e.clone()), e.span);
        self.size(&arg, what, 1, MAX_LINE)
    }

    /// An integer argument within `min..=max`.
    fn size(&mut self, arg: &ast::Arg, what: &str, min: u32, max: u32) -> Option<u32> {
        let value = self.int_operand(arg)?;
        if value < u64::from(min) || value > u64::from(max) {
            self.errors.push(CheckError::SizeOutOfRange {
                what: what.into(),
                value: i128::from(value),
                min: min.into(),
                max: max.into(),
                span: arg.span.into(),
                help: format!("larger sizes make grounding impractical; the limit is {max}"),
            });
            return None;
        }
        u32::try_from(value).ok()
    }

    pub(super) fn offset(&mut self, offset: &ast::Offset) -> Option<i32> {
        let value = match &offset.node {
            OffsetKind::Int(n) => *n,
            OffsetKind::Name(name) => {
                let arg = crate::diag::Spanned::new(ArgKind::Name(name.clone()), name.span);
                i64::try_from(self.int_operand(&arg)?).unwrap_or(i64::MAX)
            }
            OffsetKind::Expr(e) => self.int_expr(e)?,
        };
        if value.abs() > MAX_OFFSET {
            self.errors.push(CheckError::SizeOutOfRange {
                what: "the offset".into(),
                value: i128::from(value),
                min: -MAX_OFFSET,
                max: MAX_OFFSET,
                span: offset.span.into(),
                help: format!("offsets are at most {MAX_OFFSET} cells"),
            });
            return None;
        }
        i32::try_from(value).ok()
    }

    fn directions(&mut self, args: &[ast::Arg]) -> Option<Vec<Direction>> {
        let mut dirs: Vec<(Direction, Span)> = Vec::new();
        let mut ok = true;
        for arg in args {
            let ArgKind::Name(name) = &arg.node else {
                self.errors.push(CheckError::TypeMismatch {
                    expected: Kind::Direction,
                    found: if matches!(arg.node, ArgKind::Int(_) | ArgKind::Expr(_)) {
                        Kind::Type(Type::Int)
                    } else {
                        Kind::StencilGroup
                    },
                    span: arg.span.into(),
                    help: Some("directions are `horizontal`, `vertical`, `diagonal` and `antidiagonal`".into()),
                });
                ok = false;
                continue;
            };
            let Some(dir) = Direction::ALL.into_iter().find(|d| d.name() == name.node) else {
                let help = match suggest::closest(&name.node, Direction::ALL.map(Direction::name)) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => "directions are `horizontal`, `vertical`, `diagonal` and `antidiagonal`".into(),
                };
                self.errors.push(CheckError::UnknownName {
                    kind: "direction",
                    name: name.node.clone(),
                    span: name.span.into(),
                    help: Some(help),
                });
                ok = false;
                continue;
            };
            if let Some((_, first)) = dirs.iter().find(|(d, _)| *d == dir) {
                self.errors.push(CheckError::DuplicateName {
                    kind: "direction",
                    name: name.node.clone(),
                    span: name.span.into(),
                    first: (*first).into(),
                    help: "list each direction once",
                });
                ok = false;
                continue;
            }
            dirs.push((dir, name.span));
        }
        let mut dirs: Vec<Direction> = dirs.into_iter().map(|(d, _)| d).collect();
        dirs.sort();
        ok.then_some(dirs)
    }

    fn stencil(&mut self, name: &ast::Ident) -> Option<StencilId> {
        match self.globals.get(&name.node) {
            Some((Global::Stencil(i), _)) => Some(StencilId(*i as u32)),
            Some((Global::Broken, _)) => None,
            Some((Global::Param(_), _)) => {
                self.errors.push(CheckError::TypeMismatch {
                    expected: Type::Stencil.into(),
                    found: Kind::Parameter,
                    span: name.span.into(),
                    help: Some(format!("declare a stencil with `stencil {} {{ ... }}`", name.node)),
                });
                None
            }
            None => {
                let names: Vec<&str> = self.stencils.iter().map(|s| s.name.as_str()).collect();
                let help = match suggest::closest(&name.node, names.iter().copied()) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => format!("declare it with `stencil {} {{ ... }}`", name.node),
                };
                self.errors.push(CheckError::UnknownName {
                    kind: "stencil",
                    name: name.node.clone(),
                    span: name.span.into(),
                    help: Some(help),
                });
                None
            }
        }
    }
}
