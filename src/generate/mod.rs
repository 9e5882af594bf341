//! Generators: the seeded random numbers and the synthetic office maps of the tests and benchmarks.

pub mod rng;
pub mod synth;
