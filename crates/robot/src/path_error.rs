//! How far the streamed tool strays from its planned Cartesian path while it is on a brick: per
//! plan step, the largest distance and angle over the 125 Hz samples of the press, twist and lift
//! moves, measured in the frame each move is planned in (the tool tip for the press, the pivot for
//! a twist, the assembly pivot for the lift).

use serde::Serialize;

use crate::kinematics::forward;
use crate::motion::{Motion, Waypoint, off_path};
use crate::trajectory::{Sample, Segment};

/// The largest departure from the planned path while the tool is on a brick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct PathError {
    /// Position, millimetres.
    pub mm: f64,
    /// Orientation, degrees.
    pub deg: f64,
}

impl PathError {
    fn widen(&mut self, (metres, radians): (f64, f64)) {
        self.mm = self.mm.max(metres * 1e3);
        self.deg = self.deg.max(radians.to_degrees());
    }
}

/// Per plan step (indexed by step − 1), the largest path error of the `samples` streamed through
/// `waypoints` (segment `i` runs from waypoint `i` to `i + 1`, starting at `starts[i]`) while the
/// tool is on a brick: every sample taken while a move on a brick runs, blended or not, against
/// that move's path.
pub fn per_step(
    waypoints: &[Waypoint],
    segments: &[Segment],
    starts: &[f64],
    samples: &[Sample],
    steps: usize,
) -> Vec<PathError> {
    // Per straight segment: its frame and the planned poses at its ends.
    let planned: Vec<_> = waypoints
        .windows(2)
        .map(|pair| match pair[1].motion {
            Motion::Linear(frame) => Some((
                frame,
                forward(&pair[0].q, frame),
                forward(&pair[1].q, frame),
            )),
            Motion::Joint => None,
        })
        .collect();
    let mut errors = vec![PathError::default(); steps];
    for sample in samples {
        // The moves running at the sample: its segment and, where they blend, the one before.
        let running: Vec<usize> = (sample.segment.saturating_sub(1)..=sample.segment)
            .filter(|&k| {
                starts[k] <= sample.time && sample.time <= starts[k] + segments[k].duration()
            })
            .collect();
        let Some(on_brick) = running
            .iter()
            .rev()
            .find(|&&k| waypoints[k + 1].stage.touches_brick())
        else {
            continue;
        };
        // Off the planned path: the nearest of the running moves' straight paths (two blended
        // moves along one line, or one turn, keep to it); a joint move has no path to keep to.
        let off = running
            .iter()
            .map(|&k| match &planned[k] {
                Some((frame, start, end)) => {
                    off_path(&forward(&sample.positions, *frame), start, end)
                }
                None => (f64::INFINITY, f64::INFINITY),
            })
            .fold((f64::INFINITY, f64::INFINITY), |(m, r), (m2, r2)| {
                (m.min(m2), r.min(r2))
            });
        if let Some(error) = waypoints[on_brick + 1]
            .step
            .checked_sub(1)
            .and_then(|i| errors.get_mut(i))
        {
            error.widen(off);
        }
    }
    errors
}
