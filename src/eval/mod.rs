//! Evaluation: the paper's quality criteria and its baseline filter (Section 6
//! of the paper, SEMANTICS §5–6). The benchmarks that use them are in [`crate::bench`].
//!
//! | concern | module |
//! |---|---|
//! | CorD, WroD, NotD, ACC, confusion matrix | [`metrics`] |
//! | baseline filter (BL) | [`mod@baseline`] |

pub mod baseline;
pub mod metrics;

pub use baseline::baseline;
pub use metrics::{evaluate, Counts, Metrics, ShapeMismatch};
