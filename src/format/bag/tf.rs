//! The TF tree of a bag: every frame's pose in its parent, over time, from
//! `/tf` (stamped) and `/tf_static` (for all time), and the pose of one frame
//! in another at a time as tf2 looks it up: up the tree to the common
//! ancestor, each stamped link interpolated between the samples around the
//! time (translation linearly, rotation by slerp), never extrapolated.

use super::messages::Transform;
use std::collections::HashMap;

/// A rigid transform: rotate by `rotation` (unit quaternion `[x, y, z, w]`), then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rigid {
    /// Metres.
    pub translation: [f64; 3],
    /// Unit quaternion `[x, y, z, w]`.
    pub rotation: [f64; 4],
}

impl Rigid {
    /// No motion.
    pub const IDENTITY: Rigid = Rigid { translation: [0.0; 3], rotation: [0.0, 0.0, 0.0, 1.0] };

    /// `self ∘ other`: `other`'s pose expressed in `self`'s parent.
    pub fn then(&self, other: &Rigid) -> Rigid {
        let t = rotate(self.rotation, other.translation);
        Rigid {
            translation: [self.translation[0] + t[0], self.translation[1] + t[1], self.translation[2] + t[2]],
            rotation: multiply(self.rotation, other.rotation),
        }
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Rigid {
        let [x, y, z, w] = self.rotation;
        let q = [-x, -y, -z, w];
        let t = rotate(q, self.translation);
        Rigid { translation: [-t[0], -t[1], -t[2]], rotation: q }
    }

    /// The heading about z (rad).
    pub fn yaw(&self) -> f64 {
        yaw(self.rotation)
    }
}

/// The yaw of a quaternion `[x, y, z, w]` (rad), as tf2's `getYaw`.
pub fn yaw([x, y, z, w]: [f64; 4]) -> f64 {
    (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
}

fn multiply([ax, ay, az, aw]: [f64; 4], [bx, by, bz, bw]: [f64; 4]) -> [f64; 4] {
    [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]
}

fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    // v + 2w(u × v) + 2u × (u × v), u the vector part.
    let u = [q[0], q[1], q[2]];
    let cross =
        |a: [f64; 3], b: [f64; 3]| [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    let uv = cross(u, v);
    let uuv = cross(u, uv);
    [v[0] + 2.0 * (q[3] * uv[0] + uuv[0]), v[1] + 2.0 * (q[3] * uv[1] + uuv[1]), v[2] + 2.0 * (q[3] * uv[2] + uuv[2])]
}

fn normalised(q: [f64; 4]) -> Option<[f64; 4]> {
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    // A unit quaternion stays bit for bit (no rounding of a norm of 1).
    if (n - 1.0).abs() < 1e-12 {
        return Some(q);
    }
    (n.is_finite() && n > 1e-9).then(|| q.map(|v| v / n))
}

/// Between two rigid transforms, a fraction `s` of the way.
fn interpolate(a: &Rigid, b: &Rigid, s: f64) -> Rigid {
    let lerp = |x: f64, y: f64| x + (y - x) * s;
    let translation = [0, 1, 2].map(|i| lerp(a.translation[i], b.translation[i]));
    let (qa, mut qb) = (a.rotation, b.rotation);
    let mut dot: f64 = (0..4).map(|i| qa[i] * qb[i]).sum();
    if dot < 0.0 {
        qb = qb.map(|v| -v);
        dot = -dot;
    }
    let rotation = if dot > 0.9995 {
        normalised([0, 1, 2, 3].map(|i| lerp(qa[i], qb[i]))).unwrap_or(qa)
    } else {
        let theta = dot.clamp(-1.0, 1.0).acos();
        let (wa, wb) = (((1.0 - s) * theta).sin() / theta.sin(), (s * theta).sin() / theta.sin());
        [0, 1, 2, 3].map(|i| wa * qa[i] + wb * qb[i])
    };
    Rigid { translation, rotation }
}

/// One link: a frame's pose in its parent.
#[derive(Clone, Debug, Default)]
struct Link {
    parent: String,
    /// From `/tf_static`: valid at every time.
    fixed: Option<Rigid>,
    /// From `/tf`, sorted by stamp once [`TfTree::seal`] ran.
    samples: Vec<(i64, Rigid)>,
}

/// Why a pose cannot be looked up.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum LookupError {
    /// No transform names this frame, or the two frames are in different trees.
    #[error("no chain of transforms joins `{0}` and `{1}`")]
    Unconnected(String, String),
    /// A stamped link has no samples around the time.
    #[error("the transform `{parent}` → `{child}` is not known at that time")]
    OutOfRange {
        /// The link's parent frame.
        parent: String,
        /// Its child frame.
        child: String,
    },
}

/// Every link of a bag's TF messages.
#[derive(Clone, Debug, Default)]
pub struct TfTree {
    links: HashMap<String, Link>,
    /// Transforms left out: a zero or non-finite quaternion or translation.
    pub rejected: usize,
}

/// tf2 names frames without a leading slash (ROS 1 bags often have one).
fn frame(name: &str) -> &str {
    name.strip_prefix('/').unwrap_or(name)
}

impl TfTree {
    /// Adds a transform; `fixed` for `/tf_static`. A frame whose parent
    /// changes keeps only the transforms under its latest parent (as tf2).
    pub fn insert(&mut self, t: &Transform, fixed: bool) {
        let (Some(rotation), true) = (normalised(t.rotation), t.translation.iter().all(|v| v.is_finite())) else {
            self.rejected += 1;
            return;
        };
        let rigid = Rigid { translation: t.translation, rotation };
        let parent = frame(&t.parent);
        let link = self.links.entry(frame(&t.child).to_string()).or_default();
        if link.parent != parent {
            *link = Link { parent: parent.to_string(), ..Link::default() };
        }
        if fixed {
            link.fixed = Some(rigid);
        } else {
            link.samples.push((t.stamp, rigid));
        }
    }

    /// Sorts every link's samples by stamp (of equal stamps the last added stays); call once after the inserts.
    pub fn seal(&mut self) {
        for link in self.links.values_mut() {
            // A stable sort keeps the order of insertion among equal stamps.
            link.samples.sort_by_key(|(t, _)| *t);
            let mut kept: Vec<(i64, Rigid)> = Vec::with_capacity(link.samples.len());
            for s in link.samples.drain(..) {
                match kept.last_mut() {
                    Some(last) if last.0 == s.0 => *last = s,
                    _ => kept.push(s),
                }
            }
            link.samples = kept;
        }
    }

    /// The pose of `child` in its parent at `time`.
    fn link_at(&self, child: &str, link: &Link, time: i64) -> Result<Rigid, LookupError> {
        if let Some(fixed) = link.fixed {
            return Ok(fixed);
        }
        let out = || LookupError::OutOfRange { parent: link.parent.clone(), child: child.to_string() };
        let i = link.samples.partition_point(|(t, _)| *t < time);
        match (i.checked_sub(1).and_then(|j| link.samples.get(j)), link.samples.get(i)) {
            (_, Some((t, r))) if *t == time => Ok(*r),
            (Some((ta, a)), Some((tb, b))) => Ok(interpolate(a, b, (time - ta) as f64 / (tb - ta) as f64)),
            _ => Err(out()),
        }
    }

    /// The chain of frames from `frame` up to its root, itself first.
    fn ancestors<'a>(&'a self, mut frame: &'a str) -> Vec<&'a str> {
        let mut chain = vec![frame];
        while let Some(link) = self.links.get(frame) {
            // A loop of parents (corrupt data) ends the chain.
            if chain.contains(&link.parent.as_str()) {
                break;
            }
            frame = &link.parent;
            chain.push(frame);
        }
        chain
    }

    /// The pose of `frame` in its ancestor `ancestor` at `time`.
    fn up_to(&self, frame: &str, ancestor: &str, time: i64) -> Result<Rigid, LookupError> {
        let mut pose = Rigid::IDENTITY;
        let mut at = frame;
        while at != ancestor {
            let link = self.links.get(at).ok_or_else(|| LookupError::Unconnected(frame.into(), ancestor.into()))?;
            pose = self.link_at(at, link, time)?.then(&pose);
            at = &link.parent;
        }
        Ok(pose)
    }

    /// The pose of `source` in `target` at `time` (ns): tf2's `lookupTransform(target, source, time)`.
    ///
    /// # Errors
    /// [`LookupError::Unconnected`] when no chain joins the frames; [`LookupError::OutOfRange`] when a
    /// stamped link on the chain has no samples at or around `time`.
    pub fn lookup(&self, target: &str, source: &str, time: i64) -> Result<Rigid, LookupError> {
        let (target, source) = (frame(target), frame(source));
        let up_target = self.ancestors(target);
        let up_source = self.ancestors(source);
        let common = up_source
            .iter()
            .find(|f| up_target.contains(f))
            .ok_or_else(|| LookupError::Unconnected(target.into(), source.into()))?;
        let source_in_common = self.up_to(source, common, time)?;
        let target_in_common = self.up_to(target, common, time)?;
        Ok(target_in_common.inverse().then(&source_in_common))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn planar(parent: &str, child: &str, stamp: i64, x: f64, y: f64, yaw: f64) -> Transform {
        Transform {
            stamp,
            parent: parent.into(),
            child: child.into(),
            translation: [x, y, 0.0],
            rotation: [0.0, 0.0, (yaw / 2.0).sin(), (yaw / 2.0).cos()],
        }
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn a_chain_composes_and_interpolates_and_static_links_hold_always() {
        let mut tree = TfTree::default();
        tree.insert(&planar("map", "odom", 0, 1.0, 0.0, std::f64::consts::FRAC_PI_2), false);
        tree.insert(&planar("map", "odom", 10, 1.0, 0.0, std::f64::consts::FRAC_PI_2), false);
        tree.insert(&planar("/odom", "base", 0, 0.0, 0.0, 0.0), false);
        tree.insert(&planar("odom", "base", 10, 2.0, 0.0, 0.0), false);
        tree.insert(&planar("base", "laser", 99, 0.5, 0.0, 0.0), true);
        tree.seal();
        let p = tree.lookup("map", "laser", 5).expect("joined");
        // base at x = 1 in odom; laser at 1.5; odom turned 90° at (1, 0).
        assert!(close(p.translation[0], 1.0) && close(p.translation[1], 1.5), "{p:?}");
        assert!(close(p.yaw(), std::f64::consts::FRAC_PI_2));
        let back = tree.lookup("laser", "map", 5).expect("joined");
        assert!(close(back.then(&p).translation[0], 0.0));
        assert_eq!(
            tree.lookup("map", "laser", 11),
            // The first stamped link up from the laser that is not known then.
            Err(LookupError::OutOfRange { parent: "odom".into(), child: "base".into() })
        );
        assert!(matches!(tree.lookup("map", "camera", 5), Err(LookupError::Unconnected(..))));
    }
}
