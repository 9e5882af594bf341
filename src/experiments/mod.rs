//! The paper's real-map experiments (Section 6.3, Tables 3 and 4): one fused map
//! with its ground truth, the baseline and a list of rule configurations.
//!
//! | concern | module |
//! |---|---|
//! | configurations C1..C5 (wall length as a share of the width, weights) | [`configs`] |
//! | running every method on the map, time and memory | [`run`] |
//! | the table in the layout of Tables 3 and 4 | [`table`] |
//! | table, JSON, pictures and the sheet on disk | [`artifacts`] |

pub mod artifacts;
pub mod configs;
pub mod run;
pub mod table;

pub use configs::{intel_configs, office_configs, wall_len_for, Config, Weights};
pub use run::{run_methods, MapRun, RunError};
