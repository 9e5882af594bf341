//! The rule language: fixtures with snapshots of programs and diagnostics, generated programs, input that must never panic,
//! and the formatter's promise to change layout only.

mod documented;
mod fixtures;
mod fmt;
mod modules;
mod never_panics;
mod programs;
mod show_round_trip;
