//! Type checking of parsed rule programs into the IR.

pub mod ir;
