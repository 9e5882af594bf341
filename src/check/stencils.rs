//! Stencil drawings: rows top-down, `.` outside, letters and digits name groups.

use super::error::CheckError;
use super::limits::MAX_STENCIL_SIDE;
use super::{Checker, Global};
use crate::ast;
use crate::ir::{Group, Stencil};

impl Checker {
    pub(super) fn declare_stencil(&mut self, s: &ast::Stencil) {
        if !self.claim_global(&s.name, "stencil") {
            return;
        }
        let name = s.name.node.clone();
        let errors_before = self.errors.len();
        let width = s.rows.first().map_or(0, |r| r.node.chars().count());
        let height = s.rows.len();
        for row in &s.rows {
            let w = row.node.chars().count();
            if w != width {
                self.errors.push(CheckError::RaggedStencil {
                    stencil: name.clone(),
                    width: w,
                    expected: width,
                    span: row.span.into(),
                });
            }
            // One report per row is enough to show what is wrong.
            if let Some((i, ch)) = row.node.char_indices().find(|(_, c)| *c != '.' && !c.is_ascii_alphanumeric()) {
                let start = row.span.start + i;
                self.errors.push(CheckError::StencilCharacter {
                    stencil: name.clone(),
                    ch,
                    span: (start, ch.len_utf8()).into(),
                });
            }
        }
        for (what, value) in [("width", width), ("height", height)] {
            if value > MAX_STENCIL_SIDE as usize {
                self.errors.push(CheckError::SizeOutOfRange {
                    what: format!("the {what} of stencil `{name}`"),
                    value: value as i128,
                    min: 1,
                    max: MAX_STENCIL_SIDE.into(),
                    span: s.name.span.into(),
                    help: format!("stencils are at most {MAX_STENCIL_SIDE}×{MAX_STENCIL_SIDE} cells"),
                });
            }
        }
        let mut groups: Vec<Group> = Vec::new();
        for (row_index, row) in s.rows.iter().enumerate() {
            let dy = (height - 1 - row_index) as i32;
            for (dx, ch) in row.node.chars().enumerate() {
                if !ch.is_ascii_alphanumeric() {
                    continue;
                }
                let cell = (dx as i32, dy);
                match groups.iter_mut().find(|g| g.name == ch) {
                    Some(g) => g.cells.push(cell),
                    None => groups.push(Group { name: ch, cells: vec![cell] }),
                }
            }
        }
        if groups.is_empty() && self.errors.len() == errors_before {
            self.errors.push(CheckError::EmptyStencil { stencil: name.clone(), span: s.name.span.into() });
        }
        if self.errors.len() != errors_before {
            self.globals.insert(name, (Global::Broken, s.name.span));
            return;
        }
        for g in &mut groups {
            g.cells.sort_by_key(|&(dx, dy)| (dy, dx));
        }
        let index = self.stencils.len();
        self.stencils.push(Stencil {
            name: name.clone(),
            span: s.span,
            width: width as u32,
            height: height as u32,
            groups,
        });
        self.globals.insert(name, (Global::Stencil(index), s.name.span));
    }
}
