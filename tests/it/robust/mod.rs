//! Robustness: bad input, determinism, resource limits, numeric edges, signals.

mod bad_inputs;
mod determinism;
mod includes;
mod limits;
mod numbers;
mod signals;
