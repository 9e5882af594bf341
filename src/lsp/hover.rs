//! Hover: what the name, state set, shape or `include` under the cursor
//! stands for, in Markdown, with the values the checker resolved when the
//! program checks (and what is written, when it does not).

use super::analysis::{Analysis, Def, DefKind, IncludeSite, Owner, ShapeSite, StatesSite};
use crate::check::print::{family_text, pattern_text, scope_name};
use crate::check::STATE_WORDS;
use crate::diag::Span;
use crate::ir::{self, Expr, Family, IntExpr, Pattern, Program, Rule};
use crate::map::StateSet;

/// The Markdown for what is at byte `offset`, and the span it describes.
pub fn hover(a: &Analysis, offset: usize) -> Option<(String, Span)> {
    if let Some(o) = a.occurrence_at(offset) {
        return Some((definition(a, o.def)?, o.span));
    }
    if let Some(site) = a.include_at(offset) {
        return Some((include(a, site), site.span));
    }
    if let Some(site) = a.shape_at(offset) {
        return Some((shape(a, site), site.span));
    }
    let site = a.states_at(offset)?;
    Some((states(site)?, site.span))
}

fn code(text: &str) -> String {
    format!("```gridlore\n{}\n```", text.trim_end())
}

/// The text of the program at `span`.
fn text(a: &Analysis, span: Span) -> &str {
    a.sources
        .file_at(span.start)
        .and_then(|f| f.text.get(span.start - f.base..span.end.saturating_sub(f.base)))
        .unwrap_or("")
}

/// "declared in `FILE`" when `span` is not in the document.
fn elsewhere(a: &Analysis, span: Span) -> String {
    match a.sources.file_at(span.start) {
        Some(f) if f.base != 0 => format!("\n\nDeclared in `{}`.", f.name),
        _ => String::new(),
    }
}

fn program(a: &Analysis) -> Option<&Program> {
    a.checked.as_ref().map(|c| &c.program)
}

fn definition(a: &Analysis, index: usize) -> Option<String> {
    let def = a.index.defs.get(index)?;
    let body = match def.kind {
        DefKind::Param => param(a, def),
        DefKind::Stencil => stencil(a, def),
        DefKind::Group { stencil } => group(a, index, stencil),
        DefKind::Rule => rule(a, def),
        DefKind::Variable => variable(a, def),
    };
    Some(body + &elsewhere(a, def.name_span))
}

fn param(a: &Analysis, def: &Def) -> String {
    match program(a).and_then(|p| p.param(&def.name)) {
        Some(p) => {
            let mut decl = format!("param {}: {} = {}", p.name, p.value.type_name(), p.value);
            if let Some((lo, hi)) = p.range {
                decl.push_str(&format!(" in {lo}..{hi}"));
            }
            let range = match p.range {
                Some((lo, hi)) => format!("; it may take `{lo}` to `{hi}`"),
                None => String::new(),
            };
            format!("{}\n\nParameter of type `{}`, value `{}`{range}.", code(&decl), p.value.type_name(), p.value)
        }
        // Not checked: the declaration as written.
        None => format!("{}\n\nParameter (the program does not check: the value as written).", code(text(a, def.span))),
    }
}

fn stencil(a: &Analysis, def: &Def) -> String {
    let drawing = code(text(a, def.span));
    match program(a).and_then(|p| p.stencils.iter().find(|s| s.name == def.name)) {
        Some(s) => {
            let groups: Vec<String> = s
                .groups
                .iter()
                .map(|g| format!("`{}` ({} cell{})", g.name, g.cells.len(), plural(g.cells.len())))
                .collect();
            format!("{drawing}\n\nStencil of {}×{} cells; groups {}.", s.width, s.height, groups.join(", "))
        }
        None => format!("{drawing}\n\nStencil."),
    }
}

fn group(a: &Analysis, index: usize, stencil: usize) -> String {
    let (Some(def), Some(stencil)) = (a.index.defs.get(index), a.index.defs.get(stencil)) else {
        return String::new();
    };
    // The group's cells are its occurrences inside the drawing.
    let inside = |s: Span| stencil.span.start <= s.start && s.end <= stencil.span.end;
    let n = a.index.occurrences.iter().filter(|o| o.def == index && inside(o.span)).count();
    format!("Group `{}` of stencil `{}`: {n} cell{} of the drawing.", def.name, stencil.name, plural(n))
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

fn rule(a: &Analysis, def: &Def) -> String {
    let Some((p, r)) = program(a).and_then(|p| Some((p, p.rules.iter().find(|r| r.name == def.name)?))) else {
        let weight = a.rule_around(def.name_span.start).map(|r| text(a, r.weight.span)).unwrap_or("");
        return format!("Rule `{}`, `{weight}` (the program does not check).", def.name);
    };
    let shown = p.show_rule(r).to_string();
    let header = shown.lines().next().unwrap_or("").trim_end_matches(" {");
    let weight = header.strip_prefix(&format!("rule {} ", r.name)).unwrap_or(header);
    // The level is said apart.
    let weight = weight.split(" @ ").next().unwrap_or(weight);
    let weight = match &r.weight {
        ir::RuleWeight::Hard => "hard: every instance must hold".to_string(),
        ir::RuleWeight::Soft(w) => format!("weight {w}: each falsified instance costs {w}"),
        ir::RuleWeight::Scaled(_) => format!("{weight}: computed at each instance"),
    };
    let level = if r.priority == 0 { String::new() } else { format!(", priority level {}", r.priority) };
    format!("Rule `{}`, {weight}{level}; at `{}`.\n\n{}", r.name, scope_name(r.scope), code(&shown))
}

fn variable(a: &Analysis, def: &Def) -> String {
    let var = program(a)
        .and_then(|p| p.rules.iter().find_map(|r| Some((p, r, r.vars.iter().position(|v| v.span == def.name_span)?))));
    let Some((p, r, v)) = var else {
        return format!("Variable `{}`.", def.name);
    };
    let id = ir::VarId(v as u32);
    let kind = r.vars.get(v).map(|v| v.kind);
    let over = window_family(r, id).map(|f| format!(" over `{}`", family_text(p, r, f))).unwrap_or_default();
    match kind {
        Some(ir::VarKind::Cell) => format!("Cell variable `{}` of rule `{}`.", def.name, r.name),
        Some(ir::VarKind::Window) => format!("Window variable `{}`{over} of rule `{}`.", def.name, r.name),
        Some(ir::VarKind::Region) | None => format!("Region variable `{}` of rule `{}`.", def.name, r.name),
    }
}

/// The family a window variable ranges over.
fn window_family(r: &Rule, var: ir::VarId) -> Option<&Family> {
    if let Some(b) = r.binder.as_ref().filter(|b| b.var == var) {
        return Some(&b.family);
    }
    let mut found = None;
    visit(&r.guard, &mut |e| {
        if let Expr::Some { var: v, over, .. } = e {
            if *v == var {
                found = Some(over);
            }
        }
    });
    visit(&r.body, &mut |e| {
        if let Expr::Some { var: v, over, .. } = e {
            if *v == var {
                found = Some(over);
            }
        }
    });
    found
}

/// Calls `f` on `e` and every expression inside it.
fn visit<'a>(e: &'a Expr, f: &mut dyn FnMut(&'a Expr)) {
    f(e);
    match e {
        Expr::Not(inner) => visit(inner, f),
        Expr::And(parts) | Expr::Or(parts) => parts.iter().for_each(|p| visit(p, f)),
        Expr::Count { cond, .. } | Expr::All { cond, .. } | Expr::Any { cond, .. } | Expr::Some { cond, .. } => {
            visit(cond, f)
        }
        Expr::Compare { lhs, rhs, .. } => {
            visit_int(lhs, f);
            visit_int(rhs, f);
        }
        Expr::Bool(_) | Expr::Is { .. } | Expr::IsFused { .. } | Expr::Mass { .. } => {}
    }
}

fn visit_int<'a>(e: &'a IntExpr, f: &mut dyn FnMut(&'a Expr)) {
    match e {
        IntExpr::Count { cond, .. } => visit(cond, f),
        IntExpr::Neg(inner) => visit_int(inner, f),
        IntExpr::Binary { lhs, rhs, .. } => {
            visit_int(lhs, f);
            visit_int(rhs, f);
        }
        IntExpr::Const(_) | IntExpr::Size(_) | IntExpr::Mass { .. } => {}
    }
}

fn include(a: &Analysis, site: &IncludeSite) -> String {
    let what = match &site.path {
        None => format!("The built-in program `{}`", site.written),
        Some(path) => format!("The file `{}`", path.display()),
    };
    let Some(file) = site.file.and_then(|i| a.sources.files().get(i)) else {
        return format!("{what}, not read here (it is read once, by its first `include`, or it cannot be read).");
    };
    let end = file.base + file.text.len();
    let count = |kind: DefKind| {
        a.index
            .defs
            .iter()
            .filter(|d| d.kind == kind && file.base <= d.name_span.start && d.name_span.end <= end)
            .count()
    };
    let (rules, params, stencils) = (count(DefKind::Rule), count(DefKind::Param), count(DefKind::Stencil));
    format!(
        "{what}: {rules} rule{}, {params} parameter{}, {stencils} stencil{}.",
        plural(rules),
        plural(params),
        plural(stencils)
    )
}

/// What each shape is, as docs/LANGUAGE.md describes it.
pub fn shape_doc(name: &str) -> &'static str {
    match name {
        "moore" => "`moore(r)`: pattern of the cells at Chebyshev distance 1 to r (the centre excluded).",
        "vonneumann" => "`vonneumann(r)`: pattern of the cells at Manhattan distance 1 to r (the centre excluded).",
        "rect" => "`rect(w, h) [at (dx, dy)]`: pattern of a w × h rectangle, centred on the cell or with its bottom-left cell at the offset.",
        "lines" => "`lines(L [, directions])`, `lines(A..B)`: family of the runs of L cells (A to B cells) through the cell.",
        "rects" => "`rects(w, h [, rotations])`: family of the w × h rectangles that contain the cell.",
        "placements" => "`placements(S [on G] [, rotations | symmetries])`: family of the placements of stencil S that put one of its cells (of group G) on the cell.",
        "regions" => "`regions(STATES, CONNECTIVITY, max N)`: the connected components of cells fused in STATES, of at most N cells; one instance each (`for each`).",
        "border" => "`border(r)`: pattern of the cells outside region r that neighbour it.",
        _ => "Not a pattern or family: the shapes are `moore`, `vonneumann`, `rect`, `lines`, `rects`, `placements`, `regions` and `border`.",
    }
}

fn shape(a: &Analysis, site: &ShapeSite) -> String {
    let doc = shape_doc(&site.name);
    let resolved = program(a).zip(site.owner).and_then(|(p, owner)| resolved(p, owner));
    match resolved {
        Some(text) => format!("{doc}\n\n{text}"),
        None => doc.to_string(),
    }
}

/// The checked pattern or family of the construct `owner`, with its cells or windows.
fn resolved(p: &Program, owner: Owner) -> Option<String> {
    for r in &p.rules {
        match owner {
            Owner::Binder(span) => {
                if let Some(b) = r.binder.as_ref().filter(|b| b.span == span) {
                    return Some(family(p, r, &b.family));
                }
                if let Some(each) = r.each.as_ref().filter(|e| e.span == span) {
                    let ir::Regions { states, connectivity, max } = each.regions;
                    return Some(format!(
                        "Regions of cells fused {states}, connected {} ({} neighbours), of at most {max} cells.",
                        connectivity.name(),
                        connectivity.steps().len()
                    ));
                }
            }
            Owner::Expr(span) => {
                let mut found = None;
                let mut look = |e: &Expr| match e {
                    Expr::Some { over, span: s, .. } if *s == span => found = Some(family(p, r, over)),
                    Expr::All { over, span: s, .. }
                    | Expr::Any { over, span: s, .. }
                    | Expr::Count { over, span: s, .. }
                        if *s == span =>
                    {
                        found = Some(pattern(p, r, over))
                    }
                    _ => {}
                };
                visit(&r.guard, &mut look);
                visit(&r.body, &mut look);
                if found.is_some() {
                    return found;
                }
            }
        }
    }
    None
}

fn pattern(p: &Program, r: &Rule, pattern: &Pattern) -> String {
    let cells = match pattern {
        Pattern::Here => Some(1),
        Pattern::Moore(r) => Some((2 * *r as u64 + 1).pow(2) - 1),
        Pattern::VonNeumann(r) => Some(2 * *r as u64 * (*r as u64 + 1)),
        Pattern::Rect { w, h, .. } => Some(u64::from(*w) * u64::from(*h)),
        _ => None,
    };
    let size = cells.map(|n| format!(": {n} cell{} (fewer at the map's edge)", plural(n as usize))).unwrap_or_default();
    format!("Here `{}`{size}.", pattern_text(p, r, pattern))
}

/// A family with the number of its windows through each cell.
fn family(p: &Program, r: &Rule, f: &Family) -> String {
    let shown = family_text(p, r, f);
    let windows = match f {
        Family::Lines { len, longest, dirs } => {
            let per_direction: u64 = (u64::from(*len)..=u64::from(*longest)).sum();
            let names: Vec<&str> = dirs.iter().map(|d| d.name()).collect();
            format!(
                "{} window{} through each cell ({per_direction} per direction: {})",
                per_direction * dirs.len() as u64,
                plural((per_direction * dirs.len() as u64) as usize),
                names.join(", ")
            )
        }
        Family::Rects { w, h, rotations } => {
            let n = u64::from(*w) * u64::from(*h) * if *rotations { 2 } else { 1 };
            let turned = if *rotations { format!(" and {h} × {w}") } else { String::new() };
            format!("{n} window{} of {w} × {h}{turned} cells through each cell", plural(n as usize))
        }
        Family::Placements { stencil, on, turns, .. } => {
            let Some(s) = p.stencils.get(stencil.0 as usize) else {
                return format!("Here `{shown}`.");
            };
            let cells = match on.and_then(|g| s.groups.get(g.0 as usize)) {
                Some(g) => g.cells.len(),
                None => s.groups.iter().map(|g| g.cells.len()).sum(),
            };
            let n = cells * turns.len();
            format!(
                "{n} placement{} through each cell ({cells} cell{} × {} orientation{})",
                plural(n),
                plural(cells),
                turns.len(),
                plural(turns.len())
            )
        }
    };
    format!("Here `{shown}`: {windows}, fewer at the map's edge.")
}

fn states(site: &StatesSite) -> Option<String> {
    let mut set = StateSet::EMPTY;
    for w in &site.words {
        set = set.union(STATE_WORDS.iter().find(|(name, _)| *name == w.node)?.1);
    }
    let written: Vec<&str> = site.words.iter().map(|w| w.node.as_str()).collect();
    let names: Vec<&str> = set.iter().map(|s| s.name()).collect();
    let written = if written.len() == 1 { written[0].to_string() } else { format!("{{{}}}", written.join(", ")) };
    Some(format!("`{written}`: the state{} {}.", plural(names.len()), names.join(", ")))
}
