//! What tile jobs take and give, as plain bytes and strings a scheduler can ship
//! between machines: the job's spec as JSON, a tile's outcome as JSON figures
//! followed by its core's state codes (one byte a cell: JSON numbers would be
//! twice the size and slower to parse), border components as JSON.
//!
//! Results are checked as they are decoded, so bytes from anywhere else (another
//! version, a truncated transfer) give an error rather than a wrong map.

use gridlore::cnf::Levels;
use gridlore::map::{Cell, Grid, Rect, State};
use gridlore::tile::{BorderComponent, Patch, Plan, Tally, TileOutcome};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Everything a job needs besides which tile or cluster it solves.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Spec {
    /// The package version that planned: a worker of another version refuses the job.
    pub version: String,
    /// The fused map, a `.npy` file every worker reads.
    pub map: PathBuf,
    /// The `.rules` text (`None`: the office rules) and its parameter overrides.
    pub rules: Option<String>,
    pub params: Vec<(String, String)>,
    pub plan: Plan,
    pub levels: Levels,
    /// `--encoding` and `--sat` by name.
    pub encoding: String,
    pub sat: String,
    /// Threads of each job (0: every core of its machine).
    pub threads: usize,
    /// When solving stops, in seconds since the Unix epoch (every machine's clock).
    pub deadline: Option<f64>,
}

impl Spec {
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    pub fn of_json(text: &str) -> Result<Spec, String> {
        let spec: Spec =
            serde_json::from_str(text).map_err(|e| format!("not a tile job spec of gridlore.tiles.plan: {e}"))?;
        let here = env!("CARGO_PKG_VERSION");
        if spec.version != here {
            return Err(format!("the job was planned by gridlore {}, this is gridlore {here}", spec.version));
        }
        Ok(spec)
    }
}

/// A tile's outcome but its derived states.
#[derive(Serialize, Deserialize)]
struct TileFigures {
    core: Rect,
    patches: Vec<Patch>,
    crossing: Vec<Vec<u64>>,
    tally: Tally,
    violations: Vec<(u64, Cell)>,
    violated: u64,
    counts: [u64; 3],
}

/// Starts every encoded tile outcome, so that other bytes are told apart.
const MAGIC: &[u8; 8] = b"gltile1\n";

/// The outcome as bytes: [`MAGIC`], the figures' JSON length (8 bytes, little-endian),
/// the JSON, then the core's state codes in the map's own cell order.
pub fn encode_tile(o: TileOutcome) -> Vec<u8> {
    let codes: Vec<u8> = o.derived.cells().iter().map(|s| s.mask()).collect();
    let figures = TileFigures {
        core: o.core,
        patches: o.patches,
        crossing: o.crossing,
        tally: o.tally,
        violations: o.violations,
        violated: o.violated,
        counts: o.counts,
    };
    let json = serde_json::to_vec(&figures).unwrap_or_default();
    let mut out = Vec::with_capacity(MAGIC.len() + 8 + json.len() + codes.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(json.len() as u64).to_le_bytes());
    out.extend_from_slice(&json);
    out.extend_from_slice(&codes);
    out
}

/// The outcome [`encode_tile`] encoded.
pub fn decode_tile(bytes: &[u8]) -> Result<TileOutcome, String> {
    let bad = |why: &str| format!("not a tile result of gridlore.tiles.solve_tile: {why}");
    let rest = bytes.strip_prefix(MAGIC.as_slice()).ok_or_else(|| bad("it does not start as one"))?;
    let (len, rest) = rest.split_first_chunk::<8>().ok_or_else(|| bad("it is cut short"))?;
    let len = usize::try_from(u64::from_le_bytes(*len)).map_err(|_| bad("a bad length"))?;
    if rest.len() < len {
        return Err(bad("it is cut short"));
    }
    let (json, codes) = rest.split_at(len);
    let f: TileFigures = serde_json::from_slice(json).map_err(|e| bad(&e.to_string()))?;
    if codes.len() != f.core.len() {
        return Err(bad(&format!("{} state codes for a core of {} cells", codes.len(), f.core.len())));
    }
    if let Some(c) = codes.iter().find(|&&c| c > 3) {
        return Err(bad(&format!("state code {c}")));
    }
    let cells = codes.iter().map(|&c| State::from_mask(c)).collect();
    let derived = Grid::from_cells(f.core.w, f.core.h, cells).ok_or_else(|| bad("an empty core"))?;
    Ok(TileOutcome {
        core: f.core,
        derived,
        patches: f.patches,
        crossing: f.crossing,
        tally: f.tally,
        violations: f.violations,
        violated: f.violated,
        counts: f.counts,
    })
}

pub fn encode_border(components: &[BorderComponent]) -> Vec<u8> {
    serde_json::to_vec(components).unwrap_or_default()
}

pub fn decode_border(bytes: &[u8]) -> Result<Vec<BorderComponent>, String> {
    serde_json::from_slice(bytes).map_err(|e| format!("not a result of gridlore.tiles.solve_clusters: {e}"))
}
