//! Judging derivations by what later scans reveal (`bench reveal`, SEMANTICS §9):
//! thinned and full maps on one grid, the metrics by hand, the command on a tiny log.

mod cli;
mod fit;
mod grid;
mod metrics;
mod program;
