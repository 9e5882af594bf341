//! Where a map lies in the world: what a ROS map YAML says besides its image.

/// The metric frame of a map: cell (0, 0)'s bottom-left corner sits at
/// `origin` (x, y in metres, yaw in radians) and cells are `resolution`
/// metres wide, as in ROS map_server.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MapFrame {
    /// Side of a cell in metres; finite and > 0 when built by [`MapFrame::checked`].
    pub resolution: f64,
    /// `[x, y, yaw]`: the world pose of the outer corner of cell (0, 0), in metres and radians.
    pub origin: [f64; 3],
}

impl MapFrame {
    /// What a map without a frame is written with: the paper's 5 cm cells at the world origin.
    pub const DEFAULT: MapFrame = MapFrame { resolution: 0.05, origin: [0.0, 0.0, 0.0] };

    /// A frame whose numbers are usable: a positive finite resolution and a finite origin.
    pub fn checked(resolution: f64, origin: [f64; 3]) -> Option<MapFrame> {
        let usable = resolution.is_finite() && resolution > 0.0 && origin.iter().all(|v| v.is_finite());
        usable.then_some(MapFrame { resolution, origin })
    }

    /// True when both frames place every cell at the same spot (within a
    /// micrometre and a microradian, so a round trip through text agrees).
    pub fn agrees_with(&self, other: &MapFrame) -> bool {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-6;
        close(self.resolution, other.resolution) && self.origin.iter().zip(other.origin).all(|(&a, b)| close(a, b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_usable_numbers_make_a_frame() {
        assert!(MapFrame::checked(0.05, [-10.0, -10.0, 0.0]).is_some());
        for bad in [0.0, -0.05, f64::NAN, f64::INFINITY] {
            assert!(MapFrame::checked(bad, [0.0; 3]).is_none(), "{bad}");
        }
        assert!(MapFrame::checked(0.05, [f64::NAN, 0.0, 0.0]).is_none());
        let a = MapFrame::checked(0.05, [1.0, 2.0, 0.0]).expect("frame");
        assert!(a.agrees_with(&MapFrame { resolution: 0.05 + 1e-9, origin: [1.0, 2.0, 0.0] }));
        assert!(!a.agrees_with(&MapFrame { resolution: 0.1, origin: [1.0, 2.0, 0.0] }));
    }
}
