//! A bag's OccupancyGrid messages derived one after another (`gridlore solve
//! BAG -o X.mcap`): one live [`Session`] carried from a message to the next
//! while the geometry stays, so only the cells whose value changed are derived
//! again, and a new session, deriving whole, when it changes.

use super::{Session, SessionError, SessionOptions};
use crate::format::bag::grids::GridMessage;
use crate::format::bag::messages::OccupancyGrid;
use crate::format::ros::Ambiguous;
use crate::format::AnyMap;
use crate::ir::Program;
use crate::map::evidence::Evidence;
use crate::map::{categorize, Cell, Mass, State};
use std::time::Instant;

/// One derived message.
#[derive(Clone, Debug, PartialEq)]
pub struct DerivedGrid {
    /// The input message with the derived cells (−1 / 0 / 100), header and info kept.
    pub grid: OccupancyGrid,
    /// The input's log time (ns).
    pub log_time: i64,
    /// The input's number on its topic, from 1.
    pub index: u64,
    /// Cells the rules changed.
    pub changed: usize,
    /// Conflict cells written as −1 (ROS maps have no conflict value).
    pub conflicts: usize,
    /// Whether a new session derived the map whole (the first message, or a new geometry).
    pub whole: bool,
    /// Wall-clock seconds of the message.
    pub seconds: f64,
}

/// Why a bag's maps cannot be derived.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum GridsError {
    /// A message with no cells.
    #[error("message {index} is an empty grid ({width} × {height} cells)")]
    #[diagnostic(code(gridlore::session::empty_grid))]
    Empty {
        /// The message's number on its topic.
        index: u64,
        /// `info.width`.
        width: u32,
        /// `info.height`.
        height: u32,
    },
    /// The session cannot derive a message (a hard rule it contradicts, ...).
    #[error(transparent)]
    #[diagnostic(transparent)]
    Session(#[from] SessionError),
}

/// Derives `messages` in order; `progress` is told how many are done.
///
/// # Errors
/// [`GridsError::Empty`] for a message without cells; [`GridsError::Session`] when a map cannot be derived.
pub fn derive_grids(
    program: &Program,
    messages: &[&GridMessage],
    options: &SessionOptions,
    ambiguous: Ambiguous,
    progress: &dyn Fn(usize),
) -> Result<Vec<DerivedGrid>, GridsError> {
    let mut session: Option<(Session, &OccupancyGrid)> = None;
    let mut out = Vec::with_capacity(messages.len());
    for (done, g) in messages.iter().enumerate() {
        let t = Instant::now();
        let empty = || GridsError::Empty { index: g.index, width: g.grid.width, height: g.grid.height };
        let (map, masses) = match g.grid.to_map(ambiguous).ok_or_else(empty)? {
            AnyMap::Categorical(m) => (m, None),
            AnyMap::Mass(m) => (categorize(&m), Some(m)),
        };
        let (s, whole) = match &mut session {
            Some((s, before)) if before.same_geometry(&g.grid) => {
                let changed: Vec<usize> = (0..map.len()).filter(|&i| before.data[i] != g.grid.data[i]).collect();
                if masses.is_some() || s.evidence().is_some() {
                    let mass = |i: usize| masses.as_ref().map_or(Mass::categorical(map.cells()[i]), |m| m.cells()[i]);
                    let cells: Vec<(Cell, Mass)> = changed.iter().map(|&i| (map.cell_at(i), mass(i))).collect();
                    s.set_masses(&cells)?;
                } else {
                    let cells: Vec<(Cell, State)> = changed.iter().map(|&i| (map.cell_at(i), map.cells()[i])).collect();
                    s.set_states(&cells)?;
                }
                *before = &g.grid;
                (s, false)
            }
            _ => {
                let evidence = masses.as_ref().map(Evidence::of_masses);
                let s = Session::new(program.clone(), map.clone(), evidence, options.clone())?;
                (&mut session.insert((s, &g.grid)).0, true)
            }
        };
        let derived = s.derived();
        let changed = map.cells().iter().zip(derived.cells()).filter(|(a, b)| a != b).count();
        let (grid, conflicts) = g.grid.with_cells(derived);
        out.push(DerivedGrid {
            grid,
            log_time: g.log_time,
            index: g.index,
            changed,
            conflicts,
            whole,
            seconds: t.elapsed().as_secs_f64(),
        });
        progress(done + 1);
    }
    Ok(out)
}
