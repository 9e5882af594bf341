//! gridlore: expert rules over evidential occupancy grid maps, compiled to
//! weighted CNF and solved to the exact MaxSAT optimum.
//!
//! The pipeline, one module per stage:
//!
//! ```text
//! .rules text ──parse──▶ ast ──check──▶ ir::Program
//! fused map + ir::Program ──ground──▶ ground instances ──lower──▶ weighted CNF
//! weighted CNF ──solve──▶ assignment ──▶ derived map ──explain──▶ reasons per cell
//! ```
//!
//! Beside it: the map model (`map`) and its file formats (`format`).

pub mod check;
pub mod eval;
pub mod experiments;
pub mod explain;
pub mod format;
pub mod ground;
pub mod lower;
pub mod map;
pub mod mapping;
pub mod output;
pub mod parse;
pub mod pipeline;
pub mod render;
pub mod rng;
pub mod solve;
pub mod span;
pub mod synth;

/// The paper's four rules, used whenever no `--rules` file is given.
pub const OFFICE_RULES: &str = include_str!("../rules/office.rules");
