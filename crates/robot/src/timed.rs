//! One timed program (assembly or disassembly): the waypoints, the moves between them and when
//! each starts (blended through the waypoints of free travel), the 125 Hz stream, the seconds
//! spent on each plan step and how far each step's stream strays from its planned path.

use crate::blend::schedule;
use crate::motion::{Stage, Waypoint};
use crate::path_error::{PathError, per_step};
use crate::trajectory::{Limits, Sample, Segment, end_time, sample};

/// One timed program (assembly or disassembly).
#[derive(Clone, Debug)]
pub struct Program {
    /// The joint targets, in order, starting and ending at home.
    pub waypoints: Vec<Waypoint>,
    /// The moves between consecutive waypoints.
    pub segments: Vec<Segment>,
    /// When each move starts, seconds.
    pub starts: Vec<f64>,
    /// Per waypoint, the share of the shorter ramp blended there (0: the arm stops).
    pub blends: Vec<f64>,
    /// The 125 Hz stream.
    pub samples: Vec<Sample>,
    /// Seconds spent on each plan step, indexed by step − 1 (the opening and closing moves home
    /// count to the first and last brick handled).
    pub step_seconds: Vec<f64>,
    /// The largest departure of the stream from the planned Cartesian path while the tool is on
    /// a brick, per plan step (indexed by step − 1).
    pub path_errors: Vec<PathError>,
}

impl Program {
    /// Total duration, seconds.
    pub fn duration(&self) -> f64 {
        end_time(&self.segments, &self.starts)
    }

    /// When waypoint `index` is reached, seconds.
    pub fn arrival(&self, index: usize) -> Option<f64> {
        match index {
            0 => Some(0.0),
            i => Some(self.starts.get(i - 1)? + self.segments[i - 1].duration()),
        }
    }

    /// The step (1-based) whose stream strays furthest from its path while on a brick (by
    /// distance), and that error; `None` for a program of no steps.
    pub fn worst_path_error(&self) -> Option<(usize, PathError)> {
        self.path_errors
            .iter()
            .copied()
            .enumerate()
            .max_by(|(_, a), (_, b)| a.mm.total_cmp(&b.mm))
            .map(|(i, e)| (i + 1, e))
    }
}

/// Times the `segments` between the waypoints (segment `i` from waypoint `i` to `i + 1`),
/// blending where `blendable` (per waypoint) allows, and splits the duration by step.
pub(crate) fn timed(
    waypoints: Vec<Waypoint>,
    segments: Vec<Segment>,
    blendable: &[bool],
    limits: &Limits,
    steps: usize,
) -> Program {
    let (starts, blends) = schedule(&segments, blendable, limits);
    let mut step_seconds = vec![0.0; steps];
    let mut previous_end = 0.0;
    for (i, target) in waypoints[1..].iter().enumerate() {
        let end = starts[i] + segments[i].duration();
        if let Some(t) = target
            .step
            .checked_sub(1)
            .and_then(|k| step_seconds.get_mut(k))
        {
            *t += end - previous_end;
        }
        previous_end = end;
    }
    let samples = sample(&segments, &starts);
    let path_errors = per_step(&waypoints, &segments, &starts, &samples, steps);
    Program {
        waypoints,
        segments,
        starts,
        blends,
        samples,
        step_seconds,
        path_errors,
    }
}

/// Per waypoint, whether the arm may pass it without stopping ([`crate::motion::Stage::blends`]):
/// never at the press, where the tool must be down before it twists, nor at the last twist step,
/// where it must have turned before it lifts.
pub(crate) fn blendable(waypoints: &[Waypoint]) -> Vec<bool> {
    (0..waypoints.len())
        .map(|i| {
            let (this, next) = (&waypoints[i], waypoints.get(i + 1));
            i > 0
                && next.is_some_and(|next| {
                    this.stage.blends()
                        && (this.stage != Stage::Twist || next.stage == Stage::Twist)
                })
        })
        .collect()
}
