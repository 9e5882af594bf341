//! The map model: cell states, mass functions and grids.

pub mod categorize;
pub mod evidence;
pub mod frame;
pub mod fuse;
pub mod grid;
pub mod mass;
pub mod state;
pub mod window;

pub use categorize::categorize;
pub use frame::MapFrame;
pub use fuse::{fuse, Fusion, ShapeMismatch};
pub use grid::{CategoricalMap, Cell, Fractions, Grid, MassMap};
pub use mass::{Mass, MassError};
pub use state::{State, StateSet};
pub use window::{InMemory, MapSource, Rect, Window};
