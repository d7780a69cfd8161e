//! One timed program (assembly or disassembly): the waypoints, the moves between them, the
//! 125 Hz stream and the seconds spent on each plan step.

use crate::motion::Waypoint;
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
}

impl Program {
    /// Total duration, seconds.
    pub fn duration(&self) -> f64 {
        self.segments.iter().map(Segment::duration).sum()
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
    Program {
        waypoints,
        segments,
        samples,
        step_seconds,
    }
}
