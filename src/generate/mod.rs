//! Generators: the seeded random numbers, the synthetic office maps of the tests
//! and benchmarks, and the seeded Θ/∅ insertion of the paper's Table 2.

pub mod rng;
pub mod synth;
pub mod uncertainty;
