//! A laser log mapped scan by scan, derived again after every N scans: what a
//! robot would see of the rules while it drives (`gridlore replay`).

use super::{Session, SessionError, SessionOptions};
use crate::ir::Program;
use crate::map::{Grid, Mass, State};
use crate::mapping::frame::GridFrame;
use crate::mapping::grid_mapping::{batches, rasterise, Fuser, FusionOptions};
use crate::mapping::{Scan, SensorModel};
use std::time::Instant;

/// One update of a replay.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Step {
    /// Scans fused when it ran.
    pub scans: usize,
    /// Cells whose fused state (or masses, for programs that read them) changed since the last update.
    pub fused_changed: usize,
    /// Cells whose derived state changed.
    pub derived_changed: usize,
    /// Components solved again.
    pub resolved: usize,
    /// Whether the whole map was derived again.
    pub whole: bool,
    /// Wall-clock seconds of the update.
    pub seconds: f64,
}

/// What a replay did.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Replay {
    /// Seconds to derive the map before the first scan (every cell unknown).
    pub start_seconds: f64,
    /// Seconds spent rasterising and fusing scans.
    pub mapping_seconds: f64,
    /// Every update, in order.
    pub steps: Vec<Step>,
}

/// Maps `scans` in `frame` one at a time (as `map-log` does, [`Fuser`]) and,
/// after every `every` scans and after the last one, sets the cells whose
/// fused state changed (their masses too when the program reads masses) in a
/// [`Session`] that started on the vacuous map. `on_update` sees the session
/// after each update with the number of scans fused; `progress` the scans done.
///
/// # Errors
/// A session that cannot derive a map (a hard rule the map contradicts, ...), or what `on_update` returns.
#[allow(clippy::too_many_arguments)]
pub fn replay_log<E: From<SessionError>>(
    scans: &[Scan],
    frame: &GridFrame,
    model: &SensorModel,
    fusion: &FusionOptions,
    program: Program,
    options: SessionOptions,
    every: usize,
    progress: &dyn Fn(usize),
    mut on_update: impl FnMut(usize, &Session) -> Result<(), E>,
) -> Result<Replay, E> {
    let every = every.max(1);
    let masses = program.reads_masses();
    let mut fuser = Fuser::new(frame, model, fusion);
    let t = Instant::now();
    let vacuous = Grid::filled(frame.width, frame.height, State::Unknown);
    let evidence = masses.then(|| crate::map::evidence::Evidence::of_masses(&fuser.map));
    let mut session = Session::new(program, vacuous, evidence, options)?;
    let mut replay = Replay { start_seconds: t.elapsed().as_secs_f64(), ..Replay::default() };
    let mut touched = vec![false; fuser.map.len()];
    let mut pending: Vec<usize> = Vec::new();
    let mut done = 0;
    for batch in batches(scans) {
        let t = Instant::now();
        let evidence = rasterise(batch, frame, model);
        replay.mapping_seconds += t.elapsed().as_secs_f64();
        for keys in &evidence {
            let t = Instant::now();
            fuser.fuse(keys, |i| {
                if !touched[i] {
                    touched[i] = true;
                    pending.push(i);
                }
            });
            replay.mapping_seconds += t.elapsed().as_secs_f64();
            done += 1;
            if done % every == 0 || done == scans.len() {
                let step = update(&mut session, &fuser, &mut pending, &mut touched, masses, done)?;
                replay.steps.push(step);
                on_update(done, &session)?;
            }
        }
        progress(done);
    }
    Ok(replay)
}

/// Sets the cells fused since the last update in the session.
fn update(
    session: &mut Session,
    fuser: &Fuser,
    pending: &mut Vec<usize>,
    touched: &mut [bool],
    masses: bool,
    scans: usize,
) -> Result<Step, SessionError> {
    pending.sort_unstable();
    let map = &fuser.map;
    let u = if masses {
        let cells: Vec<(crate::map::Cell, Mass)> = pending.iter().map(|&i| (map.cell_at(i), map.cells()[i])).collect();
        session.set_masses(&cells)?
    } else {
        let cells: Vec<(crate::map::Cell, State)> = pending
            .iter()
            .map(|&i| (map.cell_at(i), map.cells()[i].categorize()))
            .filter(|(c, s)| session.map().get(*c) != s)
            .collect();
        session.set_states(&cells)?
    };
    for &i in pending.iter() {
        touched[i] = false;
    }
    pending.clear();
    Ok(Step {
        scans,
        fused_changed: u.fused_changed,
        derived_changed: u.changed.len(),
        resolved: u.resolved,
        whole: u.whole,
        seconds: u.seconds,
    })
}

/// Median, 95th percentile and maximum of some durations (nearest rank), in seconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Latency {
    /// How many.
    pub count: usize,
    /// The median.
    pub median: f64,
    /// The 95th percentile.
    pub p95: f64,
    /// The largest.
    pub max: f64,
}

impl Latency {
    /// The figures of `seconds` (all zero when empty).
    pub fn of(seconds: impl IntoIterator<Item = f64>) -> Latency {
        let mut s: Vec<f64> = seconds.into_iter().collect();
        if s.is_empty() {
            return Latency::default();
        }
        s.sort_unstable_by(f64::total_cmp);
        let rank = |q: f64| s[((q * s.len() as f64).ceil() as usize).clamp(1, s.len()) - 1];
        Latency { count: s.len(), median: rank(0.5), p95: rank(0.95), max: s[s.len() - 1] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_figures() {
        let l = Latency::of((1..=20).map(f64::from));
        assert_eq!((l.count, l.median, l.p95, l.max), (20, 10.0, 19.0, 20.0));
        assert_eq!(Latency::of([3.0]).p95, 3.0);
        assert_eq!(Latency::of([]), Latency::default());
    }
}
