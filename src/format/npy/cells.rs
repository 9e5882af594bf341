//! One row of a `.npy` file's bytes decoded into cells and validated: masses by
//! SEMANTICS §2.6's rule, state codes 0–3. The whole-file readers and the
//! windowed reader share it, so a window holds exactly the cells a whole read does.

use super::header::Dtype;
use crate::format::FormatError;
use crate::map::{Cell, Mass, MassError, State};
use std::path::Path;

/// Why a cell of a `.npy` file is rejected.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum BadCell {
    /// Masses NaN, negative or not summing to 1.
    Mass(MassError),
    /// A state code above 3.
    Code(u8),
}

impl BadCell {
    /// The error naming the file and the cell (map coordinates).
    pub(crate) fn at(self, path: &Path, cell: Cell) -> FormatError {
        let path = path.to_path_buf();
        match self {
            BadCell::Mass(problem) => FormatError::BadMass { path, cell, problem },
            BadCell::Code(value) => FormatError::BadStateCode { path, cell, value },
        }
    }
}

/// A cell type a `.npy` file is read into.
pub(crate) trait FileCell: Clone + Send + Sync {
    /// A value to allocate a grid with before its cells are read.
    fn blank() -> Self;
    /// Decodes one row of the file (`data`, `row.len()` cells of `dtype`) into `row`,
    /// validating each cell; on error the column (in `row`) of the first bad one.
    fn decode_row(dtype: Dtype, data: &[u8], row: &mut [Self]) -> Result<(), (usize, BadCell)>;
}

impl FileCell for Mass {
    fn blank() -> Mass {
        Mass::VACUOUS
    }

    /// Masses as they are; state codes as one-hot masses.
    fn decode_row(dtype: Dtype, data: &[u8], row: &mut [Mass]) -> Result<(), (usize, BadCell)> {
        // One loop per element type, so the conversion is inlined into it.
        let r = match dtype {
            Dtype::F64Le => decode_with::<8>(data, row, f64::from_le_bytes, false),
            Dtype::F64Be => decode_with::<8>(data, row, f64::from_be_bytes, false),
            Dtype::F32Le => decode_with::<4>(data, row, |b| f32::from_le_bytes(b) as f64, true),
            Dtype::F32Be => decode_with::<4>(data, row, |b| f32::from_be_bytes(b) as f64, true),
            Dtype::U8 => return decode_codes(data, row, Mass::categorical),
        };
        r.map_err(|(x, e)| (x, BadCell::Mass(e)))
    }
}

impl FileCell for State {
    fn blank() -> State {
        State::Unknown
    }

    /// State codes as they are; masses categorized (Eq. 8) once accepted.
    fn decode_row(dtype: Dtype, data: &[u8], row: &mut [State]) -> Result<(), (usize, BadCell)> {
        if dtype == Dtype::U8 {
            return decode_codes(data, row, |s| s);
        }
        // Through a small buffer of masses, so a mass file never needs 32 bytes a cell here.
        let mut masses = [Mass::VACUOUS; 256];
        let cell_bytes = dtype.size() * 4;
        for (start, (states, data)) in row.chunks_mut(256).zip(data.chunks(256 * cell_bytes)).enumerate() {
            let masses = &mut masses[..states.len()];
            Mass::decode_row(dtype, data, masses).map_err(|(x, e)| (start * 256 + x, e))?;
            for (s, m) in states.iter_mut().zip(masses.iter()) {
                *s = m.categorize();
            }
        }
        Ok(())
    }
}

fn decode_codes<T>(data: &[u8], row: &mut [T], cell: impl Fn(State) -> T) -> Result<(), (usize, BadCell)> {
    for (x, (c, &code)) in row.iter_mut().zip(data).enumerate() {
        if code > 3 {
            return Err((x, BadCell::Code(code)));
        }
        *c = cell(State::from_mask(code));
    }
    Ok(())
}

#[inline(always)]
fn decode_with<const N: usize>(
    data: &[u8],
    row: &mut [Mass],
    value: impl Fn([u8; N]) -> f64,
    float32: bool,
) -> Result<(), (usize, MassError)> {
    let at = |b: &[u8], i: usize| {
        let mut a = [0u8; N];
        a.copy_from_slice(&b[i * N..(i + 1) * N]);
        value(a)
    };
    for (x, (cell, b)) in row.iter_mut().zip(data.chunks_exact(4 * N)).enumerate() {
        *cell = accept_masses(Mass([at(b, 0), at(b, 1), at(b, 2), at(b, 3)]), float32).map_err(|e| (x, e))?;
    }
    Ok(())
}

/// One cell's masses as numpy holds them, accepted by SEMANTICS §2.6's rule: float32
/// values (`float32`), or float64 values that are all float32 numbers, summing to one
/// within float32 precision are rescaled to sum to one; then [`Mass::validate`].
///
/// # Errors
/// The [`MassError`] of [`Mass::validate`].
pub fn accept_masses(mut m: Mass, float32: bool) -> Result<Mass, MassError> {
    // float64 arrays often hold float32 values (`a.astype(np.float64)`): they miss 1 alike.
    if float32 || m.0.iter().all(|v| f64::from(*v as f32) == *v) {
        m = renormalised_f32(m);
    }
    m.validate()?;
    Ok(m)
}

/// How far float32 masses may be from summing to one: four values rounded to
/// 24-bit mantissas miss 1 by up to a few 1e-8, far above `SUM_TOLERANCE`.
const F32_SUM_TOLERANCE: f64 = 1e-6;

/// Masses that sum to one within float32 precision are scaled to sum to one
/// in f64; anything else is left for `Mass::validate` to reject.
fn renormalised_f32(m: Mass) -> Mass {
    let sum: f64 = m.0.iter().sum();
    if m.0.iter().all(|v| *v >= 0.0) && (sum - 1.0).abs() <= F32_SUM_TOLERANCE {
        Mass(m.0.map(|v| v / sum))
    } else {
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_read_as_states_or_one_hot_masses_and_four_is_rejected() {
        let data = [0u8, 1, 2, 3, 4];
        let mut states = [State::Unknown; 4];
        State::decode_row(Dtype::U8, &data[..4], &mut states).expect("codes 0-3");
        assert_eq!(states, State::ALL);
        let mut masses = [Mass::VACUOUS; 4];
        Mass::decode_row(Dtype::U8, &data[..4], &mut masses).expect("codes 0-3");
        assert_eq!(masses, State::ALL.map(Mass::categorical));
        let mut five = [State::Unknown; 5];
        assert_eq!(State::decode_row(Dtype::U8, &data, &mut five), Err((4, BadCell::Code(4))));
    }

    #[test]
    fn masses_read_as_states_are_categorized_past_the_buffer() {
        // 300 cells: past the 256-cell buffer, with a bad cell in the second chunk.
        let cells: Vec<Mass> = (0..300).map(|i| Mass::categorical(State::from_mask(i as u8))).collect();
        let mut data: Vec<u8> = cells.iter().flat_map(|m| m.0).flat_map(f64::to_le_bytes).collect();
        let mut states = vec![State::Conflict; 300];
        State::decode_row(Dtype::F64Le, &data, &mut states).expect("valid");
        assert!(states.iter().zip(&cells).all(|(s, m)| *s == m.categorize()));
        data[(270 * 4) * 8..(270 * 4 + 1) * 8].copy_from_slice(&f64::NAN.to_le_bytes());
        let (x, bad) = State::decode_row(Dtype::F64Le, &data, &mut states).expect_err("a NaN");
        assert_eq!(x, 270);
        assert!(matches!(bad, BadCell::Mass(_)));
    }
}
