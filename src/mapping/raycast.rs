//! Exact grid traversal of a line segment (Amanatides & Woo, "A fast voxel traversal
//! algorithm for ray tracing", Eurographics 1987): every cell the segment passes through
//! is visited once, in order, with the part of the segment inside it.

/// One cell crossed by a segment; `enter`/`exit` are fractions of the segment length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// Column of the crossed cell.
    pub x: u32,
    /// Row of the crossed cell (y up).
    pub y: u32,
    /// Where the segment enters the cell (0 at `from`).
    pub enter: f64,
    /// Where it leaves the cell (1 at `to`).
    pub exit: f64,
}

/// Visits the cells of a `width` × `height` grid crossed by the segment `from` → `to`,
/// given in cell units (cell (x, y) covers [x, x+1) × [y, y+1)). The segment is clipped
/// to the grid first, so either end may lie outside. The traversal stops early when
/// `visit` returns false.
pub fn traverse(from: [f64; 2], to: [f64; 2], width: u32, height: u32, mut visit: impl FnMut(Crossing) -> bool) {
    let d = [to[0] - from[0], to[1] - from[1]];
    let Some((t0, t1)) = clip(from, d, [width as f64, height as f64]) else {
        return;
    };
    let at = |t: f64, axis: usize| from[axis] + t * d[axis];
    let limit = [width as i64 - 1, height as i64 - 1];
    // The cell of the clipped start; a start on the far border belongs to the last cell.
    let mut cell = [0i64; 2];
    let mut step = [0i64; 2];
    let mut t_max = [f64::INFINITY; 2];
    let mut t_delta = [f64::INFINITY; 2];
    for axis in 0..2 {
        let p = at(t0, axis);
        let mut c = p.floor() as i64;
        if d[axis] < 0.0 && p == p.floor() {
            // Moving down from exactly a boundary: the segment lies in the lower cell.
            c -= 1;
        }
        cell[axis] = c.clamp(0, limit[axis]);
        if d[axis] > 0.0 {
            step[axis] = 1;
            t_max[axis] = (cell[axis] as f64 + 1.0 - from[axis]) / d[axis];
            t_delta[axis] = 1.0 / d[axis];
        } else if d[axis] < 0.0 {
            step[axis] = -1;
            t_max[axis] = (cell[axis] as f64 - from[axis]) / d[axis];
            t_delta[axis] = -1.0 / d[axis];
        }
    }
    let mut enter = t0;
    loop {
        let axis = if t_max[0] < t_max[1] { 0 } else { 1 };
        let exit = t_max[axis].min(t1);
        let go_on = visit(Crossing { x: cell[0] as u32, y: cell[1] as u32, enter, exit });
        if !go_on || exit >= t1 {
            return;
        }
        cell[axis] += step[axis];
        if cell[axis] < 0 || cell[axis] > limit[axis] {
            return;
        }
        enter = exit;
        t_max[axis] += t_delta[axis];
    }
}

/// Liang–Barsky clipping of `from + t·d`, t ∈ [0, 1], to the box [0, size[0]] × [0, size[1]].
fn clip(from: [f64; 2], d: [f64; 2], size: [f64; 2]) -> Option<(f64, f64)> {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for axis in 0..2 {
        for (p, q) in [(-d[axis], from[axis]), (d[axis], size[axis] - from[axis])] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
    }
    (t0 < t1).then_some((t0, t1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(from: [f64; 2], to: [f64; 2], w: u32, h: u32) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        traverse(from, to, w, h, |c| {
            out.push((c.x, c.y));
            true
        });
        out
    }

    #[test]
    fn horizontal_and_diagonal() {
        assert_eq!(cells([0.5, 0.5], [3.5, 0.5], 5, 5), vec![(0, 0), (1, 0), (2, 0), (3, 0)]);
        assert_eq!(cells([3.5, 0.5], [0.5, 0.5], 5, 5), vec![(3, 0), (2, 0), (1, 0), (0, 0)]);
        // A shallow diagonal crosses both x and y boundaries.
        assert_eq!(cells([0.5, 0.5], [2.5, 1.5], 5, 5), vec![(0, 0), (1, 0), (1, 1), (2, 1)]);
    }

    #[test]
    fn clipped_to_the_grid() {
        assert_eq!(cells([-2.0, 1.5], [1.5, 1.5], 3, 3), vec![(0, 1), (1, 1)]);
        assert_eq!(cells([1.5, 1.5], [9.0, 1.5], 3, 3), vec![(1, 1), (2, 1)]);
        assert!(cells([-2.0, -2.0], [-1.0, 5.0], 3, 3).is_empty());
    }

    #[test]
    fn fractions_cover_the_segment() {
        let mut total = 0.0;
        let mut last_exit = 0.0;
        traverse([0.2, 0.7], [4.9, 3.1], 6, 6, |c| {
            assert!((c.enter - last_exit).abs() < 1e-12);
            total += c.exit - c.enter;
            last_exit = c.exit;
            true
        });
        assert!((total - 1.0).abs() < 1e-12);
    }
}
