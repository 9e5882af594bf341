//! `--resolution` and `--origin`: the metric frame written with an output
//! map (into a ROS YAML, or a `.npy`'s sidecar), by default the input's.

use gridlore::map::MapFrame;
use std::path::Path;

#[derive(clap::Args, Clone, Debug, Default)]
pub struct FrameArgs {
    /// Cell size (m) written with the output map (ROS YAML, `.npy` sidecar); default: the input's, else 0.05.
    #[arg(long, value_name = "M")]
    pub resolution: Option<f64>,
    /// World position (m) of cell (0, 0)'s outer corner and the yaw (rad), `X,Y[,YAW]`; default: the input's, else 0,0,0.
    #[arg(long, value_name = "X,Y[,YAW]", value_parser = parse_origin, allow_hyphen_values = true)]
    pub origin: Option<[f64; 3]>,
}

#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum FrameError {
    #[error("`--resolution` must be a positive number of metres, not {0}")]
    #[diagnostic(code(gridlore::cli::frame_resolution))]
    Resolution(f64),
    #[error("the inputs lie in different frames: `{}` has {} m cells at {:?}, `{}` {} m cells at {:?}", first.display(), a.resolution, a.origin, second.display(), b.resolution, b.origin)]
    #[diagnostic(
        code(gridlore::cli::frame_inputs_disagree),
        help("maps combined cell by cell must cover the same place at the same resolution")
    )]
    InputsDisagree { first: std::path::PathBuf, a: MapFrame, second: std::path::PathBuf, b: MapFrame },
}

fn parse_origin(text: &str) -> Result<[f64; 3], String> {
    let parts: Result<Vec<f64>, _> = text.split(',').map(|p| p.trim().parse::<f64>()).collect();
    match parts.as_deref() {
        Ok([x, y]) if x.is_finite() && y.is_finite() => Ok([*x, *y, 0.0]),
        Ok([x, y, yaw]) if [x, y, yaw].iter().all(|v| v.is_finite()) => Ok([*x, *y, *yaw]),
        _ => Err("expected two or three finite numbers `X,Y[,YAW]`, e.g. `-10,-10,0`".to_string()),
    }
}

impl FrameArgs {
    /// Fails on a resolution no frame can have; call before any work.
    pub fn check(&self) -> Result<(), FrameError> {
        match self.resolution {
            Some(r) if !(r.is_finite() && r > 0.0) => Err(FrameError::Resolution(r)),
            _ => Ok(()),
        }
    }

    /// The output's frame: the input's (if any) with the flags given put over it.
    pub fn frame_for(&self, input: Option<MapFrame>) -> Result<Option<MapFrame>, FrameError> {
        self.check()?;
        if self.resolution.is_none() && self.origin.is_none() {
            return Ok(input);
        }
        let base = input.unwrap_or(MapFrame::DEFAULT);
        let resolution = self.resolution.unwrap_or(base.resolution);
        Ok(MapFrame::checked(resolution, self.origin.unwrap_or(base.origin)))
    }
}

/// The frame shared by maps combined cell by cell (the first one any of them
/// has); an error when two of them place their cells differently.
pub fn common_frame(frames: &[(&Path, Option<MapFrame>)]) -> Result<Option<MapFrame>, FrameError> {
    let mut known = frames.iter().filter_map(|(p, f)| f.map(|f| (*p, f)));
    let Some((first, a)) = known.next() else { return Ok(None) };
    for (second, b) in known {
        if !a.agrees_with(&b) {
            return Err(FrameError::InputsDisagree { first: first.to_owned(), a, second: second.to_owned(), b });
        }
    }
    Ok(Some(a))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_go_over_the_input_frame() {
        let input = MapFrame::checked(0.1, [-10.0, -10.0, 0.0]);
        let none = FrameArgs::default();
        assert_eq!(none.frame_for(input).expect("ok"), input);
        assert_eq!(none.frame_for(None).expect("ok"), None);
        let origin = FrameArgs { origin: Some([1.0, 2.0, 0.5]), ..FrameArgs::default() };
        assert_eq!(origin.frame_for(input).expect("ok"), MapFrame::checked(0.1, [1.0, 2.0, 0.5]));
        assert_eq!(origin.frame_for(None).expect("ok"), MapFrame::checked(0.05, [1.0, 2.0, 0.5]));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(FrameArgs { resolution: Some(bad), ..FrameArgs::default() }.check().is_err(), "{bad}");
        }
        assert_eq!(parse_origin("-10,-10"), Ok([-10.0, -10.0, 0.0]));
        assert!(parse_origin("1,2,3,4").is_err());
        assert!(parse_origin("1,nan").is_err());
    }

    #[test]
    fn maps_in_different_frames_do_not_combine() {
        let (a, b) = (Path::new("a.npy"), Path::new("b.npy"));
        let f = MapFrame::checked(0.05, [0.0; 3]);
        let g = MapFrame::checked(0.1, [0.0; 3]);
        assert_eq!(common_frame(&[(a, None), (b, f)]).expect("one frame"), f);
        assert!(common_frame(&[(a, f), (b, g)]).is_err());
    }
}
