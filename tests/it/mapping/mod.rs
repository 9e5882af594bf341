//! Mapping laser logs and floor plans: grids, CARMEN logs, plans, alignment, the shipped data.

mod align;
mod carmen;
mod grid;
mod plan;
mod real_data;
