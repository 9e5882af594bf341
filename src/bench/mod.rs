//! The benchmarks users run on their own machine: the paper's Tables 2–4, solver
//! scaling and map I/O throughput, with one harness for what they share.
//!
//! | concern | module |
//! |---|---|
//! | methods as values (BL, BK, any closure), measuring one derivation | [`method`] |
//! | a method in a child process of this binary, so its peak memory is its own | [`isolated`] |
//! | peak resident memory from `/proc` | [`memory`] |
//! | a child process's wall, CPU and peak memory, stopped at a deadline | [`process`] |
//! | every method on one map, evaluated against its ground truth | [`run`] |
//! | Markdown cells and the output folder shared by the tables | [`markdown`], [`artifacts`] |
//! | Table 2: basic structures with seeded uncertainty, averaged over seeds | [`basic`] |
//! | Tables 3 and 4: a simulated office and the Intel map, configurations C1..C5 | [`real`] |
//! | real logs judged by what omitted scans reveal (no ground truth) | [`reveal`] |
//! | solver scaling on generated maps, against an external MaxSAT solver | [`solve`] |
//! | mass map load, fuse, categorize and write throughput | [`io`] |
//! | `gridlore fit` judged on maps it never saw (leave one out) | [`fit`] |
//! | the repository's default data files | [`data`] |

pub mod artifacts;
pub mod basic;
pub mod data;
pub mod fit;
pub mod io;
pub mod isolated;
pub mod live;
pub mod markdown;
pub mod memory;
pub mod method;
pub mod process;
pub mod real;
pub mod reveal;
pub mod run;
pub mod solve;

pub use method::{measure, Baseline, FnMethod, Measurement, Method, MethodError, Methods, Rules};
pub use run::{run_methods, At, Run, RunError};
