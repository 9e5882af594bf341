//! Solving: optima against brute-force enumeration and an independent Fu–Malik solver.

mod brute_force;
mod differential;
mod example8;
mod families;
mod language;
mod masses;
mod priorities;
mod revise;
mod session;
mod tiled;
