//! Lowering: snapshots of generated CNF, and WCNF files cross-checked against an independent solver.

mod cnf;
mod wcnf_cross_check;
