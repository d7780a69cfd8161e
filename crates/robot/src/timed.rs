//! One timed program (assembly or disassembly): the waypoints, the moves between them, the
//! 125 Hz stream, the seconds spent on each plan step and how far each step's stream strays from
//! its planned path.

use crate::motion::Waypoint;
use crate::path_error::{PathError, per_step};
use crate::trajectory::{Limits, Sample, Segment, sample};

/// One timed program (assembly or disassembly).
#[derive(Clone, Debug)]
pub struct Program {
    /// The joint targets, in order, starting and ending at home.
    pub waypoints: Vec<Waypoint>,
    /// The moves between consecutive waypoints.
    pub segments: Vec<Segment>,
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
        self.segments.iter().map(Segment::duration).sum()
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

/// Times the waypoints and splits the duration by step.
pub(crate) fn timed(waypoints: Vec<Waypoint>, limits: &Limits, steps: usize) -> Program {
    let segments: Vec<Segment> = waypoints
        .windows(2)
        .map(|w| Segment::new(w[0].q, w[1].q, limits))
        .collect();
    let mut step_seconds = vec![0.0; steps];
    for (segment, target) in segments.iter().zip(&waypoints[1..]) {
        if let Some(t) = target
            .step
            .checked_sub(1)
            .and_then(|i| step_seconds.get_mut(i))
        {
            *t += segment.duration();
        }
    }
    let samples = sample(&segments);
    let path_errors = per_step(&waypoints, &samples, steps);
    Program {
        waypoints,
        segments,
        samples,
        step_seconds,
        path_errors,
    }
}
