//! Map file formats: round trips, and every error with its file, line and column.

mod bags;
mod codecs;
mod npy_windows;
mod ros_modes;
