//! Evaluation: the paper's quality criteria and its baseline filter (Section 6
//! of the paper, SEMANTICS §5–6). The benchmarks that use them are in [`crate::bench`].
//!
//! | concern | module |
//! |---|---|
//! | CorD, WroD, NotD, ACC, confusion matrix | [`metrics`] |
//! | baseline filter (BL) | [`mod@baseline`] |
//! | the larger-mass filter: e or o by m(e) vs m(o) | [`larger_mass`] |
//! | scoring against what later scans reveal | [`reveal`] |

pub mod baseline;
pub mod larger_mass;
pub mod metrics;
pub mod reveal;

pub use baseline::baseline;
pub use metrics::{evaluate, Counts, Metrics, ShapeMismatch};
