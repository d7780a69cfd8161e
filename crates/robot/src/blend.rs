//! Blends at the waypoints the arm need not stop at ([`crate::motion::Stage::blends`]): the move
//! out of such a waypoint starts while the move into it still decelerates, and the two motions add
//! (the controller's `CNT`), so that the arm passes the waypoint without stopping.
//!
//! The overlap at a waypoint is a share of the shorter of the two ramps (the first move's
//! deceleration, the second's acceleration): all of it where the summed motion keeps every joint
//! within its speed and acceleration limits (at 65 points across the overlap, with 1 % of the
//! acceleration to spare for the moments between them), else a half, a quarter, or none (a full
//! stop, `FINE`). The arm then cuts the corner by at most what the overlapping parts of the two moves
//! cover; the sample-by-sample check ([`crate::check`]) sees the cut corner like any other motion.

use crate::trajectory::{Limits, Segment};

/// The shares of the shorter ramp tried, largest first.
const SHARES: [f64; 3] = [1.0, 0.5, 0.25];

/// Points checked across an overlap.
const CHECKS: usize = 64;

/// The share of each joint's acceleration limit the summed motion may use at the points checked,
/// beyond what either move alone uses (each keeps within the limit by itself), so that the sum
/// keeps within it between them: a Cartesian move's acceleration steps at its knots.
const HEADROOM: f64 = 0.99;

/// When each segment starts, seconds, and the share of the ramp blended at each waypoint
/// (segment `i` runs from waypoint `i` to `i + 1`; 0 where the arm stops): waypoints with
/// `blendable` set are blended as far as `limits` allow, the others stopped at.
pub fn schedule(segments: &[Segment], blendable: &[bool], limits: &Limits) -> (Vec<f64>, Vec<f64>) {
    let mut starts = Vec::with_capacity(segments.len());
    let mut shares = vec![0.0; segments.len() + 1];
    let mut end_of_previous = 0.0;
    for (i, segment) in segments.iter().enumerate() {
        let mut start = end_of_previous;
        if i > 0 && blendable.get(i).copied().unwrap_or(false) {
            let previous = (&segments[i - 1], starts[i - 1]);
            let ramp = previous.0.ramp().min(segment.ramp());
            if let Some(share) = SHARES.into_iter().find(|share| {
                within_limits(previous, (segment, end_of_previous - share * ramp), limits)
            }) {
                shares[i] = share;
                start = end_of_previous - share * ramp;
            }
        }
        starts.push(start);
        end_of_previous = start + segment.duration();
    }
    (starts, shares)
}

/// True when `first` and `second`, each with its start time, move every joint within its speed
/// and acceleration limits where they overlap.
fn within_limits(first: (&Segment, f64), second: (&Segment, f64), limits: &Limits) -> bool {
    let end = first.1 + first.0.duration();
    let begin = second.1;
    if begin >= end {
        return true;
    }
    (0..=CHECKS).all(|k| {
        let t = begin + (end - begin) * k as f64 / CHECKS as f64;
        let [v1, a1] = first.0.motion_at(t - first.1);
        let [v2, a2] = second.0.motion_at(t - second.1);
        (0..6).all(|j| {
            let summed = (a1[j] + a2[j]).abs();
            (v1[j] + v2[j]).abs() <= limits.velocity[j] * (1.0 + 1e-9)
                && (summed <= limits.acceleration[j] * HEADROOM
                    || summed <= a1[j].abs().max(a2[j].abs()))
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::sample;

    #[test]
    fn a_blended_corner_is_quicker_and_keeps_every_joint_within_its_limits() {
        let limits = Limits::scaled(0.5);
        let a = [0.0; 6];
        let b = [0.5, 0.2, 0.0, 0.0, 0.0, 0.0];
        let c = [0.5, 0.6, -0.3, 0.0, 0.0, 0.0];
        let segments = [Segment::new(a, b, &limits), Segment::new(b, c, &limits)];
        let stopped: f64 = segments.iter().map(Segment::duration).sum();
        let (starts, shares) = schedule(&segments, &[false, true, false], &limits);
        assert!(shares[1] > 0.0);
        let end = starts[1] + segments[1].duration();
        assert!(end < stopped - 0.05, "{end} s against {stopped} s stopping");
        let samples = sample(&segments, &starts);
        for s in &samples {
            for j in 0..6 {
                assert!(s.velocities[j].abs() <= limits.velocity[j] * (1.0 + 1e-6));
                assert!(s.accelerations[j].abs() <= limits.acceleration[j] * (1.0 + 1e-6));
            }
        }
        assert_eq!(samples.last().unwrap().positions, c);
        // Not blendable: a full stop.
        let (starts, shares) = schedule(&segments, &[false, false, false], &limits);
        assert_eq!(shares[1], 0.0);
        assert_eq!(starts[1], segments[0].duration());
    }
}
