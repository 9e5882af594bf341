//! The command line: each command end to end.

mod bags;
mod check;
mod fmt;
mod frames;
mod generate;
mod maps;
mod outputs;
mod replay;
mod rule_tests;
mod serve;
mod simulate;
mod snapshots;
mod solve;
mod tiled;
