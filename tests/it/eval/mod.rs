//! The paper's metrics, baseline, generator and pictures.

mod baseline;
mod cli;
mod generator;
mod metrics;
mod pictures;
