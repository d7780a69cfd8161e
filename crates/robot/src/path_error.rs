//! How far the streamed tool strays from its planned Cartesian path while it is on a brick: per
//! plan step, the largest distance and angle over the 125 Hz samples of the press, twist and lift
//! moves, measured in the frame each move is planned in (the tool tip for the press, the pivot for
//! a twist, the assembly pivot for the lift).

use serde::Serialize;

use crate::dh::ToolFrame;
use crate::kinematics::{Joints, forward};
use crate::motion::{Stage, Waypoint, off_path};
use crate::trajectory::Sample;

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
/// `waypoints` (segment `i` runs from waypoint `i` to `i + 1`).
pub fn per_step(waypoints: &[Waypoint], samples: &[Sample], steps: usize) -> Vec<PathError> {
    // Per segment on a brick: its frame and the planned poses at its ends.
    let planned: Vec<_> = segment_frames(waypoints)
        .into_iter()
        .zip(waypoints.windows(2))
        .map(|(frame, pair)| {
            frame.map(|frame| {
                (
                    frame,
                    forward(&pair[0].q, frame),
                    forward(&pair[1].q, frame),
                )
            })
        })
        .collect();
    let mut errors = vec![PathError::default(); steps];
    for sample in samples {
        let (Some(Some((frame, start, end))), Some(target)) = (
            planned.get(sample.segment),
            waypoints.get(sample.segment + 1),
        ) else {
            continue;
        };
        let Some(error) = target.step.checked_sub(1).and_then(|i| errors.get_mut(i)) else {
            continue;
        };
        error.widen(off_path(&forward(&sample.positions, *frame), start, end));
    }
    errors
}

/// How far the straight joint-space moves through `waypoints`, starting at `start`, take the
/// tool from its planned path while it is on a brick: the largest distance (metres) at 16 points
/// of each such move, which the stream follows.
pub fn along_moves(start: &Joints, waypoints: &[Waypoint]) -> f64 {
    let mut all = Vec::with_capacity(waypoints.len() + 1);
    all.push(Waypoint {
        step: 0,
        stage: Stage::Home,
        q: *start,
    });
    all.extend_from_slice(waypoints);
    let frames = segment_frames(&all);
    let mut worst: f64 = 0.0;
    for (pair, frame) in all.windows(2).zip(frames) {
        let Some(frame) = frame else {
            continue;
        };
        let (from, to) = (&pair[0].q, &pair[1].q);
        let (begin, end) = (forward(from, frame), forward(to, frame));
        for k in 1..16 {
            let s = f64::from(k) / 16.0;
            let q: Joints = std::array::from_fn(|j| from[j] + s * (to[j] - from[j]));
            worst = worst.max(off_path(&forward(&q, frame), &begin, &end).0);
        }
    }
    worst
}

/// Per segment, the frame its move is planned in while the tool is on a brick; `None` for free
/// moves. Within a step the first press is the pick (its twist about the disassembly pivot), the
/// second the place (about the assembly pivot).
fn segment_frames(waypoints: &[Waypoint]) -> Vec<Option<ToolFrame>> {
    let mut presses = 0;
    let mut previous: Option<&Waypoint> = None;
    waypoints
        .windows(2)
        .map(|pair| {
            let target = &pair[1];
            let new_step = previous.is_none_or(|p| p.step != target.step);
            if new_step {
                presses = 0;
            }
            if target.stage == Stage::Press && pair[0].stage != Stage::Press {
                presses += 1;
            }
            previous = Some(target);
            match target.stage {
                Stage::Press => Some(ToolFrame::Tool),
                Stage::Twist if presses <= 1 => Some(ToolFrame::Disassemble),
                Stage::Twist => Some(ToolFrame::Assemble),
                Stage::Lift => Some(ToolFrame::Assemble),
                _ => None,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(step: usize, stage: Stage) -> Waypoint {
        Waypoint {
            step,
            stage,
            q: [0.0; 6],
        }
    }

    #[test]
    fn the_pick_twists_about_the_disassembly_pivot_and_the_place_about_the_assembly_one() {
        use Stage::*;
        let stages = [
            Home, Cross, Approach, Press, Twist, Twist, Lift, Rise, Cross, Approach,
        ];
        let mut waypoints: Vec<Waypoint> = stages.iter().map(|&s| at(1, s)).collect();
        waypoints.extend([Press, Twist, Lift, Rise].map(|s| at(1, s)));
        waypoints.extend([Cross, Approach, Press, Twist].map(|s| at(2, s)));
        let frames = segment_frames(&waypoints);
        let expected = [
            None, // to the crossing
            None,
            Some(ToolFrame::Tool), // the pick's press
            Some(ToolFrame::Disassemble),
            Some(ToolFrame::Disassemble),
            Some(ToolFrame::Assemble), // the lift
            None,
            None,
            None,
            Some(ToolFrame::Tool), // the place's press
            Some(ToolFrame::Assemble),
            Some(ToolFrame::Assemble),
            None,
            None, // step 2 begins
            None,
            Some(ToolFrame::Tool),
            Some(ToolFrame::Disassemble),
        ];
        assert_eq!(frames, expected);
    }
}
