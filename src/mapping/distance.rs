//! Exact Euclidean distance transform of a grid (Felzenszwalb & Huttenlocher, "Distance
//! transforms of sampled functions", 2012): two passes of the 1-D lower-envelope
//! algorithm, linear in the number of cells.
//!
//! Kept by hand rather than taken from `imageproc` (whose
//! `euclidean_squared_distance_transform` is the same algorithm): that crate would add
//! nalgebra, num, rand 0.10 and about 35 other crates to the build for these 60 lines,
//! and its input is an 8-bit image, which every caller would first have to build.

/// Distance (in cells) from every cell of a `width` × `height` grid (row-major, bottom
/// row first) to the nearest cell where `feature` is true; infinite if there is none.
pub fn distance_transform(width: usize, height: usize, feature: impl Fn(usize) -> bool) -> Vec<f64> {
    let mut d: Vec<f64> = (0..width * height).map(|i| if feature(i) { 0.0 } else { f64::INFINITY }).collect();
    let mut line = vec![0.0; width.max(height)];
    let mut out = vec![0.0; width.max(height)];
    for x in 0..width {
        for y in 0..height {
            line[y] = d[y * width + x];
        }
        squared_1d(&line[..height], &mut out[..height]);
        for y in 0..height {
            d[y * width + x] = out[y];
        }
    }
    for y in 0..height {
        let row = &mut d[y * width..(y + 1) * width];
        line[..width].copy_from_slice(row);
        squared_1d(&line[..width], &mut out[..width]);
        row.copy_from_slice(&out[..width]);
    }
    d.iter_mut().for_each(|v| *v = v.sqrt());
    d
}

/// The 1-D squared distance transform of sampled function `f` into `out`.
fn squared_1d(f: &[f64], out: &mut [f64]) {
    let n = f.len();
    let mut v = vec![0usize; n]; // parabola positions of the lower envelope
    let mut z = vec![0.0f64; n + 1]; // boundaries between them
    let mut k = 0usize;
    let mut started = false;
    for q in 0..n {
        if f[q].is_infinite() {
            continue;
        }
        if !started {
            v[0] = q;
            z[0] = f64::NEG_INFINITY;
            z[1] = f64::INFINITY;
            started = true;
            continue;
        }
        // z[0] = −∞, so the envelope never loses its first parabola here.
        let mut s = intersection(f, v[k], q);
        while s <= z[k] {
            k -= 1;
            s = intersection(f, v[k], q);
        }
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f64::INFINITY;
    }
    if !started {
        out.iter_mut().for_each(|o| *o = f64::INFINITY);
        return;
    }
    let mut k = 0;
    for (q, o) in out.iter_mut().enumerate() {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        let dq = q as f64 - p as f64;
        *o = dq * dq + f[p];
    }
}

/// Where the parabolas rooted at p < q intersect.
fn intersection(f: &[f64], p: usize, q: usize) -> f64 {
    ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_brute_force() {
        let (w, h) = (9, 7);
        let features = [(1usize, 1usize), (7, 2), (4, 6)];
        let is_feature = |i: usize| features.contains(&(i % w, i / w));
        let d = distance_transform(w, h, is_feature);
        for y in 0..h {
            for x in 0..w {
                let brute = features
                    .iter()
                    .map(|&(fx, fy)| ((fx as f64 - x as f64).powi(2) + (fy as f64 - y as f64).powi(2)).sqrt())
                    .fold(f64::INFINITY, f64::min);
                assert!((d[y * w + x] - brute).abs() < 1e-9, "({x},{y})");
            }
        }
        assert!(distance_transform(3, 3, |_| false).iter().all(|v| v.is_infinite()));
    }
}
