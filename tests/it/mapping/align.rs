//! Alignment of a floor plan to a map recovers a known similarity transform.

use gridlore::map::Grid;
use gridlore::map::State;
use gridlore::mapping::align::{align_plan, plan_in_map, AlignOptions, Similarity};
use gridlore::mapping::plan::{FloorPlan, PlanPixel};

/// An asymmetric 120 × 80 pixel building: outer walls, an L of inner walls, a short stub.
fn plan() -> FloorPlan {
    let (w, h) = (120u32, 80u32);
    let mut g = Grid::filled(w, h, PlanPixel::Free);
    for y in 0..h {
        for x in 0..w {
            let outside = x < 4 || y < 4 || x >= w - 4 || y >= h - 4;
            let wall = (4..7).contains(&x)
                || (4..7).contains(&y)
                || (w - 7..w - 4).contains(&x)
                || (h - 7..h - 4).contains(&y)
                || ((40..43).contains(&x) && y < 55)
                || ((40..100).contains(&x) && (30..33).contains(&y))
                || ((85..88).contains(&x) && y > 55);
            let p = if outside {
                PlanPixel::Outside
            } else if wall {
                PlanPixel::Wall
            } else {
                PlanPixel::Free
            };
            *g.get_mut(gridlore::map::Cell::new(x, y)) = p;
        }
    }
    g
}

#[test]
fn recovers_a_known_transform() {
    let plan = plan();
    for (mirror, rotation) in [(false, 30f64.to_radians()), (true, 200f64.to_radians())] {
        // Put the plan's centre at (95, 75), off the map's centre (90, 80).
        let mut truth_t = Similarity { scale: 0.8, rotation, mirror, translation: [0.0, 0.0] };
        let c = truth_t.apply([60.0, 40.0]);
        truth_t.translation = [95.0 - c[0], 75.0 - c[1]];
        let map = plan_in_map(&plan, 180, 160, &truth_t);
        assert!(map.cells().contains(&State::Occupied));
        let found = align_plan(&plan, &map, &AlignOptions::default()).expect("walls on both sides");
        let t = found.transform;
        assert_eq!(t.mirror, mirror);
        assert!((t.scale - 0.8).abs() < 0.02, "{t:?}");
        let dr = (t.rotation - rotation).rem_euclid(std::f64::consts::TAU);
        assert!(dr.min(std::f64::consts::TAU - dr) < 1.5f64.to_radians(), "{t:?}");
        // Plan points land within a cell of where the true transform puts them.
        for p in [[10.0, 10.0], [110.0, 70.0], [60.0, 40.0]] {
            let (a, b) = (t.apply(p), truth_t.apply(p));
            assert!((a[0] - b[0]).hypot(a[1] - b[1]) < 1.0, "{p:?}: {a:?} vs {b:?}");
        }
        assert!(found.agreement > 0.97, "agreement {}", found.agreement);
    }
}

#[test]
fn similarity_inverts() {
    let t = Similarity { scale: 1.7, rotation: 0.4, mirror: true, translation: [3.0, -2.0] };
    let p = [5.0, 7.0];
    let q = t.invert(t.apply(p));
    assert!((q[0] - p[0]).abs() < 1e-9 && (q[1] - p[1]).abs() < 1e-9);
}
