//! Evaluation: the paper's quality criteria, its baseline filter, the basic
//! office structures with seeded uncertainty, and the benchmark that compares
//! derivation methods on them (Section 6 of the paper, SEMANTICS §5–7).
//!
//! | concern | module |
//! |---|---|
//! | CorD, WroD, NotD, ACC, confusion matrix | [`metrics`] |
//! | baseline filter (BL) | [`mod@baseline`] |
//! | methods as values | [`method`] |
//! | 15 × 15 ground truths | [`basic`] |
//! | seeded Θ/∅ insertion | [`uncertainty`], [`crate::generate::rng`] |
//! | running and averaging | [`mod@bench`], [`memory`] |
//! | Markdown table | [`table`] |
//! | output folder (pictures in [`crate::render`]) | [`artifacts`] |

pub mod artifacts;
pub mod baseline;
pub mod basic;
pub mod bench;
pub mod memory;
pub mod method;
pub mod metrics;
pub mod table;
pub mod uncertainty;

pub use baseline::baseline;
pub use method::{measure, Baseline, FnMethod, Measurement, Method, MethodError, Rules};
pub use metrics::{evaluate, Counts, Metrics, ShapeMismatch};
