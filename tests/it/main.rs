//! The integration tests: one binary, one module per area of `src/` (a
//! single link instead of one per file keeps the test build short).

// A test fails by panicking, helpers included.
#![allow(clippy::expect_used, clippy::unwrap_used)]

mod support;

mod bench;
mod cli;
mod eval;
mod fit;
mod format;
mod lang;
mod lower;
mod lsp;
mod map;
mod mapping;
mod regressions;
mod reveal;
mod robust;
mod solve;
