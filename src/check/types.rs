//! The types of the rule language, as named in messages.

use std::fmt;

/// The type of an expression or name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    /// One of `empty`, `occupied`, `unknown`, `conflict`.
    State,
    /// A set of states (`uncertain`, `{empty, occupied}`).
    States,
    /// A non-negative integer (`5`, an `int` parameter).
    Int,
    /// An exact rational in [0, 1] (`70%`, a `ratio` parameter).
    Ratio,
    /// A positive integer weight (a `weight` parameter).
    Weight,
    /// A condition.
    Bool,
    /// A cell (`here`, a variable of `count`/`all`/`any`).
    Cell,
    /// A window or placement (a variable of `some`/`for some`).
    Window,
    /// A connected set of cells (a variable of `for each`).
    Region,
    /// A set of cells around the instance (`moore(1)`, `w except here`).
    Pattern,
    /// A set of windows through the instance (`lines(5)`, `placements(S)`).
    Family,
    /// A stencil drawing.
    Stencil,
}

impl fmt::Display for Type {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Type::State => "a state",
            Type::States => "a set of states",
            Type::Int => "an integer",
            Type::Ratio => "a ratio",
            Type::Weight => "a weight",
            Type::Bool => "a condition",
            Type::Cell => "a cell",
            Type::Window => "a window",
            Type::Region => "a region",
            Type::Pattern => "a pattern",
            Type::Family => "a family",
            Type::Stencil => "a stencil",
        })
    }
}
