//! One open document's program, analysed once per change: the checker's
//! outcome and diagnostics, and an index of every name in every file of the
//! program (declarations and uses, by byte span in the program's offsets)
//! that hover, navigation, completion and symbols read.

use crate::ast::{self, ArgKind, CompareRhs, DomainKind, ExprKind, IncludeTarget, IntExprKind, Item, MassRhs};
use crate::check::report::Record;
use crate::check::{self, Checked, Includes, Root, Sources};
use crate::diag::Span;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// What a declared name is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DefKind {
    /// `param NAME: TYPE = VALUE`.
    Param,
    /// `stencil NAME { ... }`.
    Stencil,
    /// A group character of a stencil's drawing; `stencil` indexes [`Index::defs`].
    Group {
        /// The stencil's definition.
        stencil: usize,
    },
    /// `rule NAME ...` (or the rule of `revise STATE`).
    Rule,
    /// A variable bound in a rule (`for some w in ...`, `count(n in ...)`).
    Variable,
}

/// A declaration.
#[derive(Clone, Debug)]
pub struct Def {
    /// What it declares.
    pub kind: DefKind,
    /// The name (for a group, its character).
    pub name: String,
    /// The name where it is declared (for a group, its first cell in the drawing).
    pub name_span: Span,
    /// The whole declaration (for a variable, where it is visible).
    pub span: Span,
}

/// A name written somewhere, and the declaration it refers to.
#[derive(Clone, Copy, Debug)]
pub struct Occurrence {
    /// Where it is written.
    pub span: Span,
    /// Index into [`Index::defs`].
    pub def: usize,
    /// True at the declaration itself.
    pub decl: bool,
}

/// An `include` of some file of the program.
#[derive(Clone, Debug)]
pub struct IncludeSite {
    /// The quoted path's text, or the built-in program's name.
    pub span: Span,
    /// The whole `include` declaration.
    pub whole: Span,
    /// The file on disk it names (resolved like the loader does), or `None` for a built-in program.
    pub path: Option<PathBuf>,
    /// The built-in program's name, or the path as written.
    pub written: String,
    /// The index of the file it read in [`Sources::files`], if it read one here.
    pub file: Option<usize>,
}

/// Where a domain's pattern or family is bound, to find it in the checked program.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Owner {
    /// `for some` / `for each`: the clause's span, as in [`crate::ir::Binder::span`].
    Binder(Span),
    /// `some(...)`, `all(...)`, `any(...)`, or the comparison around a `count(...)`: the expression's span.
    Expr(Span),
}

/// A pattern or family named in a domain: `moore(1)`, `lines(5)`, ...
#[derive(Clone, Debug)]
pub struct ShapeSite {
    /// The shape's name as written.
    pub name: String,
    /// Where the name is written.
    pub span: Span,
    /// The construct that ranges over the domain it is part of.
    pub owner: Option<Owner>,
}

/// A state word or set as written: `uncertain`, `{unknown, conflict}`.
#[derive(Clone, Debug)]
pub struct StatesSite {
    /// The word or the whole set.
    pub span: Span,
    /// The words.
    pub words: Vec<ast::Ident>,
}

/// Every name of a program, in the offsets of its [`Sources`].
#[derive(Debug, Default)]
pub struct Index {
    /// The declarations.
    pub defs: Vec<Def>,
    /// The names written, declarations included.
    pub occurrences: Vec<Occurrence>,
    /// The `include` declarations.
    pub includes: Vec<IncludeSite>,
    /// The shapes of domains.
    pub shapes: Vec<ShapeSite>,
    /// The state words and sets.
    pub states: Vec<StatesSite>,
}

/// A document's program, analysed.
pub struct Analysis {
    /// The files read: the document first (at offset 0), then what it includes.
    pub sources: Sources,
    /// The checked program, when it checks.
    pub checked: Option<Checked>,
    /// The diagnostics, as `gridlore check --format json` lists them.
    pub records: Vec<Record>,
    /// The document's declarations: all of them when it parses, else those that parse on their own.
    pub items: Vec<Item>,
    /// Every name of every file.
    pub index: Index,
}

impl Analysis {
    /// Checks `text` as `check` checks a file named `name` at `path` (which relative includes start from).
    pub fn new(name: &str, text: &str, path: Option<PathBuf>) -> Analysis {
        let root = Root { name: name.to_string(), text: text.to_string(), path, includes: Includes::Files };
        let (sources, outcome) = check::analyse_roots(&[root], &[]);
        let (checked, records) = match outcome {
            Ok(checked) => {
                let records = checked.warnings.iter().map(|w| Record::new(w, &sources)).collect();
                (Some(checked), records)
            }
            Err(failure) => (None, failure.diagnostics().into_iter().map(|d| Record::new(d, &sources)).collect()),
        };
        let mut files: Vec<Vec<Item>> = Vec::new();
        for (i, file) in sources.files().iter().enumerate() {
            let items = match crate::parse::parse_at(&file.text, file.base) {
                Ok(parsed) => parsed.items,
                Err(_) if i == 0 => declarations_that_parse(&file.text, file.base),
                Err(_) => Vec::new(),
            };
            files.push(items);
        }
        let index = Indexer::build(&sources, &files);
        let items = files.into_iter().next().unwrap_or_default();
        Analysis { sources, checked, records, items, index }
    }

    /// The innermost occurrence of a name at byte `offset`.
    pub fn occurrence_at(&self, offset: usize) -> Option<&Occurrence> {
        self.index.occurrences.iter().filter(|o| contains(o.span, offset)).min_by_key(|o| o.span.len())
    }

    /// The `include` whose target is at byte `offset`.
    pub fn include_at(&self, offset: usize) -> Option<&IncludeSite> {
        self.index.includes.iter().find(|i| contains(i.whole, offset))
    }

    /// The shape whose name is at byte `offset`.
    pub fn shape_at(&self, offset: usize) -> Option<&ShapeSite> {
        self.index.shapes.iter().find(|s| contains(s.span, offset))
    }

    /// The state word or set at byte `offset`.
    pub fn states_at(&self, offset: usize) -> Option<&StatesSite> {
        self.index.states.iter().filter(|s| contains(s.span, offset)).min_by_key(|s| s.span.len())
    }

    /// The rule declared at byte `offset` (in the document), if any.
    pub fn rule_around(&self, offset: usize) -> Option<&ast::Rule> {
        self.items.iter().find_map(|item| match item {
            Item::Rule(r) | Item::Revise(r) if contains(r.span, offset) => Some(&**r),
            _ => None,
        })
    }
}

/// Whether `offset` is in `span` or just after it (where a cursor after the last character is).
pub fn contains(span: Span, offset: usize) -> bool {
    span.start <= offset && offset <= span.end
}

/// The declarations of a text that does not parse as a whole, each cut at the
/// next line starting with a declaration keyword (as `check` resumes after a
/// syntax error), kept when they parse on their own: a rule being typed does
/// not hide the rest of the file.
fn declarations_that_parse(text: &str, base: usize) -> Vec<Item> {
    const STARTS: [&str; 6] = ["param", "stencil", "rule", "include", "override", "revise"];
    let mut starts = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let word: String = line.chars().take_while(char::is_ascii_alphabetic).collect();
        if STARTS.contains(&word.as_str()) {
            starts.push(offset);
        }
        offset += line.len();
    }
    starts.push(text.len());
    let mut items = Vec::new();
    for pair in starts.windows(2) {
        if let Ok(parsed) = crate::parse::parse_at(&text[pair[0]..pair[1]], base + pair[0]) {
            items.extend(parsed.items);
        }
    }
    items
}

/// The file an `include` reads: `(path, name in the program's files)`, as the loader resolves it.
fn resolve_include(target: &IncludeTarget, including: Option<&Path>) -> (Option<PathBuf>, String, String) {
    match target {
        IncludeTarget::Builtin(name) => (None, format!("{}.rules (built in)", name.node), name.node.clone()),
        IncludeTarget::Path(p) => {
            let dir = including.and_then(Path::parent).map(Path::to_path_buf).unwrap_or_default();
            let resolved = dir.join(&p.node);
            let name = resolved.display().to_string();
            (Some(resolved), name, p.node.clone())
        }
    }
}

/// A bound variable while walking a rule: its name, definition, and the
/// stencil it places (for `p.L`).
struct Bound {
    name: String,
    def: usize,
    stencil: Option<String>,
}

struct Indexer<'a> {
    sources: &'a Sources,
    index: Index,
    /// Parameters and stencils by name (the first declaration, as the checker keeps it).
    globals: HashMap<String, usize>,
    vars: Vec<Bound>,
}

impl<'a> Indexer<'a> {
    fn build(sources: &'a Sources, files: &[Vec<Item>]) -> Index {
        let mut this = Indexer { sources, index: Index::default(), globals: HashMap::new(), vars: Vec::new() };
        for items in files {
            for item in items {
                this.declare(item);
            }
        }
        for (i, items) in files.iter().enumerate() {
            let path = sources.files().get(i).and_then(|f| f.path.clone());
            for item in items {
                this.item(item, path.as_deref());
            }
        }
        this.index
    }

    fn def(&mut self, kind: DefKind, name: &str, name_span: Span, span: Span) -> usize {
        self.index.defs.push(Def { kind, name: name.to_string(), name_span, span });
        self.index.defs.len() - 1
    }

    fn declare(&mut self, item: &Item) {
        match item {
            Item::Param(p) => {
                let d = self.def(DefKind::Param, &p.name.node, p.name.span, p.span);
                self.globals.entry(p.name.node.clone()).or_insert(d);
            }
            Item::Stencil(s) => {
                let d = self.def(DefKind::Stencil, &s.name.node, s.name.span, s.span);
                self.globals.entry(s.name.node.clone()).or_insert(d);
                for row in &s.rows {
                    for (i, ch) in row.node.char_indices() {
                        if !ch.is_ascii_alphanumeric() {
                            continue;
                        }
                        let cell = Span::new(row.span.start + i, row.span.start + i + 1);
                        let group = self.index.defs.iter().position(|g| {
                            g.kind == DefKind::Group { stencil: d } && g.name.chars().eq(std::iter::once(ch))
                        });
                        match group {
                            Some(g) => self.index.occurrences.push(Occurrence { span: cell, def: g, decl: false }),
                            None => {
                                let g = self.def(DefKind::Group { stencil: d }, &ch.to_string(), cell, s.span);
                                self.index.occurrences.push(Occurrence { span: cell, def: g, decl: true });
                            }
                        }
                    }
                }
            }
            Item::Rule(r) | Item::Revise(r) => {
                self.def(DefKind::Rule, &r.name.node, r.name.span, r.span);
            }
            Item::Include(_) | Item::Override(_) => {}
        }
    }

    /// The definition of `name` of `kind` declared at `span`.
    fn def_at(&self, kind: DefKind, span: Span) -> Option<usize> {
        self.index.defs.iter().position(|d| d.kind == kind && d.name_span == span)
    }

    fn item(&mut self, item: &Item, path: Option<&Path>) {
        match item {
            Item::Param(p) => {
                if let Some(d) = self.def_at(DefKind::Param, p.name.span) {
                    self.index.occurrences.push(Occurrence { span: p.name.span, def: d, decl: true });
                }
            }
            Item::Stencil(s) => {
                if let Some(d) = self.def_at(DefKind::Stencil, s.name.span) {
                    self.index.occurrences.push(Occurrence { span: s.name.span, def: d, decl: true });
                }
            }
            Item::Override(o) => self.global(&o.name),
            Item::Include(include) => {
                let (resolved, name, written) = resolve_include(&include.target, path);
                let span = match &include.target {
                    IncludeTarget::Builtin(n) => n.span,
                    IncludeTarget::Path(p) => p.span,
                };
                let file = self.sources.files().iter().position(|f| f.name == name);
                self.index.includes.push(IncludeSite { span, whole: include.span, path: resolved, written, file });
            }
            Item::Rule(r) => {
                if let Some(d) = self.def_at(DefKind::Rule, r.name.span) {
                    self.index.occurrences.push(Occurrence { span: r.name.span, def: d, decl: true });
                }
                self.rule(r);
            }
            Item::Revise(r) => {
                // The body is made up from the state word: only the weight and the word are written.
                self.weight(&r.weight);
                if let Some(at) = &r.at {
                    self.states(at);
                }
            }
        }
    }

    fn rule(&mut self, r: &ast::Rule) {
        self.vars.clear();
        if let Some(at) = &r.at {
            self.states(at);
        }
        if let Some(b) = &r.binder {
            self.domain(&b.domain, Some(Owner::Binder(b.span)));
            let stencil = placed_stencil(&b.domain);
            self.bind(&b.var, r.span, stencil);
        }
        // After the binder, as the checker reads it: `weight w * size(r)` names the region.
        self.weight(&r.weight);
        if let Some(g) = &r.guard {
            self.expr(g);
        }
        self.expr(&r.body);
        self.vars.clear();
    }

    fn weight(&mut self, w: &crate::diag::Spanned<ast::Weight>) {
        if let ast::Weight::Soft(operand, level) = &w.node {
            self.operand(operand);
            if let Some(level) = level {
                self.int(level, None);
            }
        }
    }

    /// A name that may be a parameter or stencil (or a word such as a direction, which refers to nothing).
    fn global(&mut self, name: &ast::Ident) {
        if let Some(&def) = self.globals.get(&name.node) {
            self.index.occurrences.push(Occurrence { span: name.span, def, decl: false });
        }
    }

    fn group(&mut self, stencil: Option<&str>, group: &ast::Ident) {
        let Some(stencil) = stencil.and_then(|s| self.globals.get(s)).copied() else {
            return;
        };
        let found = self.index.defs.iter().position(|d| d.kind == DefKind::Group { stencil } && d.name == group.node);
        if let Some(def) = found {
            self.index.occurrences.push(Occurrence { span: group.span, def, decl: false });
        }
    }

    fn bind(&mut self, var: &ast::Ident, visible: Span, stencil: Option<String>) {
        let def = self.def(DefKind::Variable, &var.node, var.span, visible);
        self.index.occurrences.push(Occurrence { span: var.span, def, decl: true });
        self.vars.push(Bound { name: var.node.clone(), def, stencil });
    }

    fn unbind(&mut self) {
        self.vars.pop();
    }

    fn variable(&mut self, name: &str, span: Span) {
        if let Some(v) = self.vars.iter().rev().find(|v| v.name == name) {
            self.index.occurrences.push(Occurrence { span, def: v.def, decl: false });
        }
    }

    fn states(&mut self, s: &ast::States) {
        let words = match &s.node {
            ast::StatesKind::Word(w) => vec![w.clone()],
            ast::StatesKind::Set(ws) => ws.clone(),
        };
        // Each word on its own, and the set as a whole.
        if words.len() > 1 {
            for w in &words {
                self.index.states.push(StatesSite { span: w.span, words: vec![w.clone()] });
            }
        }
        self.index.states.push(StatesSite { span: s.span, words });
    }

    fn state_word(&mut self, w: &ast::Ident) {
        self.index.states.push(StatesSite { span: w.span, words: vec![w.clone()] });
    }

    fn operand(&mut self, o: &ast::Operand) {
        match o {
            ast::Operand::Literal(_) => {}
            ast::Operand::Name(n) => self.global(n),
            ast::Operand::Expr(e) => self.int(e, None),
        }
    }

    fn expr(&mut self, e: &ast::Expr) {
        match &e.node {
            ExprKind::Bool(_) => {}
            ExprKind::Not(inner) => self.expr(inner),
            ExprKind::And(parts) | ExprKind::Or(parts) => parts.iter().for_each(|p| self.expr(p)),
            ExprKind::Is { view, rhs, .. } => {
                self.position(&view.at);
                match rhs {
                    ast::IsRhs::States(s) => self.states(s),
                    ast::IsRhs::View(v) => self.position(&v.at),
                }
            }
            ExprKind::Compare { lhs, rhs, .. } => {
                self.int(lhs, Some(Owner::Expr(e.span)));
                if let CompareRhs::Sum(rhs) = &**rhs {
                    self.int(rhs, Some(Owner::Expr(e.span)));
                }
            }
            ExprKind::Mass { lhs, rhs, .. } => {
                self.mass(lhs);
                match rhs {
                    MassRhs::Bound(o) => self.operand(o),
                    MassRhs::Mass(m) => self.mass(m),
                }
            }
            ExprKind::Quantified { var, domain, cond, .. } => {
                self.domain(domain, Some(Owner::Expr(e.span)));
                self.bind(var, e.span, placed_stencil(domain));
                self.expr(cond);
                self.unbind();
            }
        }
    }

    fn mass(&mut self, m: &ast::MassRef) {
        self.position(&m.at);
        self.state_word(&m.state);
    }

    fn int(&mut self, e: &ast::IntExpr, owner: Option<Owner>) {
        match &e.node {
            IntExprKind::Int(_) => {}
            IntExprKind::Name(n) => self.global(n),
            IntExprKind::Count { var, domain, cond } => {
                self.domain(domain, owner);
                self.bind(var, e.span, placed_stencil(domain));
                self.expr(cond);
                self.unbind();
            }
            IntExprKind::Size(v) => self.variable(&v.node, v.span),
            IntExprKind::Mass(m) => self.mass(m),
            IntExprKind::Neg(inner) => self.int(inner, owner),
            IntExprKind::Binary { lhs, rhs, .. } => {
                self.int(lhs, owner);
                self.int(rhs, owner);
            }
        }
    }

    fn offset(&mut self, o: &ast::Offset) {
        match &o.node {
            ast::OffsetKind::Int(_) => {}
            ast::OffsetKind::Name(n) => self.global(n),
            ast::OffsetKind::Expr(e) => self.int(e, None),
        }
    }

    fn position(&mut self, p: &ast::Position) {
        match &p.node {
            ast::PositionKind::Here => {}
            ast::PositionKind::Name(n) => self.variable(n, p.span),
            ast::PositionKind::End { window, .. } => {
                // `first(w)`: the name is the last word before `)`.
                let text = self.text(p.span);
                if let Some(at) = text.rfind(window.as_str()) {
                    let start = p.span.start + at;
                    self.variable(window, Span::new(start, start + window.len()));
                }
            }
            ast::PositionKind::Shifted { base, offsets } => {
                self.position(base);
                for (dx, dy) in offsets {
                    self.offset(dx);
                    self.offset(dy);
                }
            }
        }
    }

    fn domain(&mut self, d: &ast::Domain, owner: Option<Owner>) {
        match &d.node {
            DomainKind::Here => {}
            DomainKind::Name(n) => self.variable(&n.node, n.span),
            DomainKind::Group { var, group } => {
                self.variable(&var.node, var.span);
                let stencil = self.vars.iter().rev().find(|v| v.name == var.node).and_then(|v| v.stencil.clone());
                self.group(stencil.as_deref(), group);
            }
            DomainKind::Shape { name, args, shift, around } => {
                self.index.shapes.push(ShapeSite { name: name.node.clone(), span: name.span, owner });
                for arg in args {
                    self.arg(arg);
                }
                if let Some(shift) = shift {
                    self.offset(&shift.dx);
                    self.offset(&shift.dy);
                }
                if let Some(around) = around {
                    self.position(around);
                }
            }
            DomainKind::Except(a, b) => {
                self.domain(a, owner);
                self.domain(b, owner);
            }
        }
    }

    fn arg(&mut self, a: &ast::Arg) {
        match &a.node {
            ArgKind::Int(_) => {}
            ArgKind::Name(n) => self.global(n),
            ArgKind::Expr(e) | ArgKind::Max(e) => self.int(e, None),
            ArgKind::On { stencil, group } => {
                self.global(stencil);
                self.group(Some(&stencil.node), group);
            }
            ArgKind::Range(lo, hi) => {
                self.int(lo, None);
                self.int(hi, None);
            }
            ArgKind::States(s) => self.states(s),
        }
    }

    /// The program's text at a span (empty if it is not within one file).
    fn text(&self, span: Span) -> &str {
        self.sources
            .file_at(span.start)
            .and_then(|f| f.text.get(span.start - f.base..span.end.saturating_sub(f.base)))
            .unwrap_or("")
    }
}

/// The stencil that `placements(S ...)` places, if `d` is that.
fn placed_stencil(d: &ast::Domain) -> Option<String> {
    let DomainKind::Shape { name, args, .. } = &d.node else {
        return None;
    };
    if name.node != "placements" {
        return None;
    }
    match &args.first()?.node {
        ArgKind::Name(s) | ArgKind::On { stencil: s, .. } => Some(s.node.clone()),
        _ => None,
    }
}
