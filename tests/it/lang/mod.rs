//! The rule language: fixtures with snapshots of programs and diagnostics, generated programs, input that must never panic.

mod documented;
mod fixtures;
mod modules;
mod never_panics;
mod programs;
mod show_round_trip;
