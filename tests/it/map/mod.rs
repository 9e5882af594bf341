//! The map model: fusion of mass maps.

mod fusion;
