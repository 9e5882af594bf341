//! Writes `examples/ros/office_scale.yaml` + `office_scale.png`: the shipped
//! office map as a probabilistic occupancy grid in map_server's `mode: scale`,
//! the kind most robots save (e.g. a TurtleBot3 map from slam_toolbox or
//! Cartographer saved with `map_saver_cli --mode scale`).
//! Run: `cargo run --release --example make_ros_scale`.
//!
//! Each cell's occupancy is drawn from its state in `examples/office.map`: free
//! cells 0–15 %, occupied 70–100 %, conflict cells 25–60 % (observed, between
//! the YAML's thresholds 0.196 and 0.65: the graded cells), unknown cells
//! transparent. The grey of a pixel is 1 − occupancy, as map_saver writes it.

use gridlore::format::read_categorical;
use gridlore::generate::rng::Rng;
use gridlore::map::{Cell, State};
use image::{Rgba, RgbaImage};
use std::path::Path;

fn main() -> miette::Result<()> {
    let map = read_categorical(Path::new("examples/office.map"))?;
    let (w, h) = (map.width(), map.height());
    let mut rng = Rng::new(19);
    let mut img = RgbaImage::new(w, h);
    for y in 0..h {
        for x in 0..w {
            let mut occupancy = |lo: f64, hi: f64| lo + (hi - lo) * rng.unit();
            let pixel = match map.get(Cell::new(x, y)) {
                State::Unknown => None,
                State::Empty => Some(occupancy(0.0, 0.15)),
                State::Occupied => Some(occupancy(0.70, 1.0)),
                State::Conflict => Some(occupancy(0.25, 0.60)),
            };
            let rgba = match pixel {
                None => Rgba([128, 128, 128, 0]),
                Some(p) => {
                    let grey = ((1.0 - p) * 255.0).round() as u8;
                    Rgba([grey, grey, grey, 255])
                }
            };
            // The picture's top row is the map's top row y = h − 1.
            img.put_pixel(x, h - 1 - y, rgba);
        }
    }
    img.save("examples/ros/office_scale.png").map_err(|e| miette::miette!("cannot write the PNG: {e}"))?;
    let yaml = "image: office_scale.png\nmode: scale\nresolution: 0.05\norigin: [-6.0, -4.5, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    std::fs::write("examples/ros/office_scale.yaml", yaml)
        .map_err(|e| miette::miette!("cannot write the YAML: {e}"))?;
    Ok(())
}
