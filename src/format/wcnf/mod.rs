//! WCNF files: written for other MaxSAT solvers, read for `gridlore maxsat`.

mod read;
mod write;

pub use read::*;
pub use write::*;
