//! Trajectories: jerk-limited ("double S") profiles along straight joint-space segments or
//! straight Cartesian paths of a tool frame, all joints in step, sampled at the controller's
//! 125 Hz; a segment may start while the one before decelerates (a blend, [`crate::blend`]).
//!
//! Limits per joint: speed = the data sheet's maximum times a speed scale; acceleration =
//! [`ACCEL_PER_SPEED`] × that speed per second; jerk = [`JERK_PER_ACCEL`] × that acceleration
//! per second. A segment's path parameter s ∈ [0, 1] gets the tightest of `limit_j / rate_j`
//! over the joints, `rate_j` being `|Δq_j|` for a joint move and the largest `|dq_j/ds|` along a
//! Cartesian path, so that no joint exceeds its own limit; a Cartesian move leaves a share of
//! each joint's acceleration for its path's curvature (`q''·ṡ²`), which bounds its speed too.

use crate::cartesian::CartesianPath;
use crate::kinematics::{Joints, MAX_SPEED_DEG};

/// The controller's streaming rate, Hz.
pub const RATE_HZ: f64 = 125.0;

/// Acceleration limit per unit of speed limit, 1/s (the speed is reached in 1/4 s).
pub const ACCEL_PER_SPEED: f64 = 4.0;

/// Jerk limit per unit of acceleration limit, 1/s (the acceleration is reached in 1/8 s).
pub const JERK_PER_ACCEL: f64 = 8.0;

/// The largest share of a joint's acceleration limit a Cartesian move leaves for its path's
/// curvature (the `q''·ṡ²` term of the joint's acceleration); a path that would need more is
/// taken slower.
pub const MAX_CURVATURE_SHARE: f64 = 0.5;

/// Per-joint velocity, acceleration and jerk limits (rad/s, rad/s², rad/s³).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Speed limits.
    pub velocity: Joints,
    /// Acceleration limits.
    pub acceleration: Joints,
    /// Jerk limits.
    pub jerk: Joints,
}

impl Limits {
    /// The data sheet's speeds scaled by `speed_scale` (0 < scale ≤ 1), with the acceleration
    /// and jerk limits of the module notes.
    pub fn scaled(speed_scale: f64) -> Limits {
        let velocity = MAX_SPEED_DEG.map(|v| v.to_radians() * speed_scale);
        let acceleration = velocity.map(|v| v * ACCEL_PER_SPEED);
        let jerk = acceleration.map(|a| a * JERK_PER_ACCEL);
        Limits {
            velocity,
            acceleration,
            jerk,
        }
    }
}

/// A rest-to-rest double-S profile of a scalar from 0 to `length`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleS {
    /// Distance covered.
    pub length: f64,
    /// Jerk used.
    pub jerk: f64,
    /// Duration of each constant-jerk phase.
    pub t_jerk: f64,
    /// Duration of the acceleration (and of the deceleration) phase.
    pub t_accel: f64,
    /// Duration of the constant-speed phase.
    pub t_cruise: f64,
    /// Peak acceleration reached.
    pub peak_accel: f64,
    /// Peak speed reached.
    pub peak_speed: f64,
}

impl DoubleS {
    /// The time-optimal rest-to-rest profile over `length` ≥ 0 under speed `v`, acceleration `a`
    /// and jerk `j` limits (all > 0).
    pub fn new(length: f64, v: f64, a: f64, j: f64) -> DoubleS {
        if length <= 0.0 {
            return DoubleS {
                length: 0.0,
                jerk: j,
                t_jerk: 0.0,
                t_accel: 0.0,
                t_cruise: 0.0,
                peak_accel: 0.0,
                peak_speed: 0.0,
            };
        }
        let (mut t_jerk, mut t_accel) = if v * j >= a * a {
            (a / j, a / j + v / a)
        } else {
            ((v / j).sqrt(), 2.0 * (v / j).sqrt())
        };
        let mut t_cruise = length / v - t_accel;
        if t_cruise < 0.0 {
            t_cruise = 0.0;
            t_jerk = a / j;
            let delta = a.powi(4) / (j * j) + 4.0 * length * a;
            t_accel = (a * a / j + delta.sqrt()) / (2.0 * a);
            if t_accel < 2.0 * t_jerk {
                t_jerk = (length / (2.0 * j)).cbrt();
                t_accel = 2.0 * t_jerk;
            }
        }
        let peak_accel = j * t_jerk;
        DoubleS {
            length,
            jerk: j,
            t_jerk,
            t_accel,
            t_cruise,
            peak_accel,
            peak_speed: (t_accel - t_jerk) * peak_accel,
        }
    }

    /// Total duration, seconds.
    pub fn duration(&self) -> f64 {
        2.0 * self.t_accel + self.t_cruise
    }

    /// Position, speed, acceleration and jerk at time `t` (clamped to the profile).
    pub fn at(&self, t: f64) -> [f64; 4] {
        let total = self.duration();
        if total <= 0.0 {
            return [self.length, 0.0, 0.0, 0.0];
        }
        let t = t.clamp(0.0, total);
        if t <= self.t_accel {
            self.accelerating(t)
        } else if t <= self.t_accel + self.t_cruise {
            let s = self.peak_speed * self.t_accel / 2.0 + self.peak_speed * (t - self.t_accel);
            [s, self.peak_speed, 0.0, 0.0]
        } else {
            let [s, v, a, j] = self.accelerating(total - t);
            [self.length - s, v, -a, j]
        }
    }

    /// The acceleration phase, `0 ≤ t ≤ t_accel`.
    fn accelerating(&self, t: f64) -> [f64; 4] {
        let (j, tj, ta, alim, vlim) = (
            self.jerk,
            self.t_jerk,
            self.t_accel,
            self.peak_accel,
            self.peak_speed,
        );
        if t < tj {
            [j * t.powi(3) / 6.0, j * t * t / 2.0, j * t, j]
        } else if t <= ta - tj {
            [
                alim / 6.0 * (3.0 * t * t - 3.0 * tj * t + tj * tj),
                alim * (t - tj / 2.0),
                alim,
                0.0,
            ]
        } else {
            let r = ta - t;
            [
                vlim * ta / 2.0 - vlim * r + j * r.powi(3) / 6.0,
                vlim - j * r * r / 2.0,
                j * r,
                -j,
            ]
        }
    }
}

/// One move from rest to rest: straight in joint space, or along a straight Cartesian path of a
/// tool frame ([`CartesianPath`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Start configuration.
    pub from: Joints,
    /// End configuration.
    pub to: Joints,
    /// The Cartesian path, for a straight move of a tool frame; `None` for a joint move.
    pub path: Option<CartesianPath>,
    /// The profile of the path parameter s from 0 to 1.
    pub profile: DoubleS,
}

impl Segment {
    /// The fastest straight joint-space move from `from` to `to` within `limits`.
    pub fn new(from: Joints, to: Joints, limits: &Limits) -> Segment {
        let rates: Joints = std::array::from_fn(|i| (to[i] - from[i]).abs());
        Segment {
            from,
            to,
            path: None,
            profile: profile_for(&rates, limits),
        }
    }

    /// The fastest move along `path` from `from` within `limits`: the path parameter's speed,
    /// acceleration and jerk bounded by each joint's limit over its largest rate along the path,
    /// less the share of each joint's acceleration that the path's curvature takes at that speed
    /// (`|q''|·ṡ²`, at most [`MAX_CURVATURE_SHARE`], which then bounds the speed).
    pub fn along(from: Joints, path: CartesianPath, limits: &Limits) -> Segment {
        let (rates, curvatures) = (path.rates(), path.curvatures());
        let share_at = |speed: f64| {
            (0..6)
                .map(|j| curvatures[j] * speed * speed / limits.acceleration[j])
                .fold(0.0, f64::max)
        };
        let mut speed = profile_for(&rates, limits).peak_speed;
        if share_at(speed) > MAX_CURVATURE_SHARE {
            speed = (0..6)
                .filter(|&j| curvatures[j] > 0.0)
                .map(|j| (MAX_CURVATURE_SHARE * limits.acceleration[j] / curvatures[j]).sqrt())
                .fold(speed, f64::min);
        }
        let share = share_at(speed).min(MAX_CURVATURE_SHARE);
        let bounded = Limits {
            velocity: std::array::from_fn(|j| match rates[j] > 0.0 {
                true => limits.velocity[j].min(speed * rates[j]),
                false => limits.velocity[j],
            }),
            acceleration: limits.acceleration.map(|a| a * (1.0 - share)),
            jerk: limits.jerk,
        };
        Segment {
            from,
            to: *path.end(),
            profile: profile_for(&rates, &bounded),
            path: Some(path),
        }
    }

    /// Duration, seconds.
    pub fn duration(&self) -> f64 {
        self.profile.duration()
    }

    /// How long the segment accelerates (and decelerates), seconds.
    pub fn ramp(&self) -> f64 {
        self.profile.t_accel
    }

    /// Joint positions, velocities and accelerations at time `t` into the segment.
    pub fn at(&self, t: f64) -> [Joints; 3] {
        let s = self.profile.at(t)[0];
        let q = match &self.path {
            Some(path) => path.position(s),
            None => std::array::from_fn(|i| self.from[i] + s * (self.to[i] - self.from[i])),
        };
        let [v, a] = self.motion_at(t);
        [q, v, a]
    }

    /// Joint velocities and accelerations at time `t` into the segment (no IK solved).
    pub fn motion_at(&self, t: f64) -> [Joints; 2] {
        let [s, v, a, _] = self.profile.at(t);
        let [rate, curvature] = match &self.path {
            Some(path) => path.derivatives(s),
            None => [std::array::from_fn(|i| self.to[i] - self.from[i]), [0.0; 6]],
        };
        [
            rate.map(|d| v * d),
            std::array::from_fn(|j| rate[j] * a + curvature[j] * v * v),
        ]
    }
}

/// The profile of a path parameter from 0 to 1 whose joints move at `rates` per unit of it.
fn profile_for(rates: &Joints, limits: &Limits) -> DoubleS {
    let mut tightest = [f64::INFINITY; 3];
    for (i, &rate) in rates.iter().enumerate() {
        if rate > 0.0 {
            tightest[0] = tightest[0].min(limits.velocity[i] / rate);
            tightest[1] = tightest[1].min(limits.acceleration[i] / rate);
            tightest[2] = tightest[2].min(limits.jerk[i] / rate);
        }
    }
    let length = if tightest[0].is_finite() { 1.0 } else { 0.0 };
    DoubleS::new(length, tightest[0], tightest[1], tightest[2])
}

/// One streamed point.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Time from the program start, seconds.
    pub time: f64,
    /// Index of the segment it lies in (the later one where two blend).
    pub segment: usize,
    /// Joint positions, rad.
    pub positions: Joints,
    /// Joint velocities, rad/s.
    pub velocities: Joints,
    /// Joint accelerations, rad/s².
    pub accelerations: Joints,
}

/// The segments played from `starts` (seconds; a segment may start while the one before still
/// decelerates, and the two motions then add), sampled every 1/[`RATE_HZ`] s from 0, plus the
/// final point.
pub fn sample(segments: &[Segment], starts: &[f64]) -> Vec<Sample> {
    let total = end_time(segments, starts);
    let dt = 1.0 / RATE_HZ;
    let mut out = Vec::with_capacity((total * RATE_HZ) as usize + 2);
    let mut cursor = Cursor::new(segments, starts);
    let mut k = 0u64;
    loop {
        let time = k as f64 * dt;
        if time > total || segments.is_empty() {
            break;
        }
        out.push(cursor.at(time));
        k += 1;
    }
    if let Some(last) = segments.last()
        && out.last().is_none_or(|s| s.time < total - 1e-12)
    {
        out.push(Sample {
            time: total,
            segment: segments.len() - 1,
            positions: last.to,
            velocities: [0.0; 6],
            accelerations: [0.0; 6],
        });
    }
    out
}

/// When the last of the segments ends, seconds.
pub fn end_time(segments: &[Segment], starts: &[f64]) -> f64 {
    segments
        .iter()
        .zip(starts)
        .map(|(s, t)| t + s.duration())
        .fold(0.0, f64::max)
}

/// Plays blended segments forwards in time: the configuration at a moment is the first
/// segment's start plus every segment's displacement so far.
pub struct Cursor<'a> {
    segments: &'a [Segment],
    starts: &'a [f64],
    /// Segments before this one have ended.
    first_running: usize,
    /// The configuration where segment `first_running` starts.
    base: Joints,
}

impl<'a> Cursor<'a> {
    /// A cursor at the start of `segments` played from `starts`.
    pub fn new(segments: &'a [Segment], starts: &'a [f64]) -> Cursor<'a> {
        Cursor {
            segments,
            starts,
            first_running: 0,
            base: segments.first().map_or([0.0; 6], |s| s.from),
        }
    }

    /// The stream at `time` (not earlier than the last call's).
    pub fn at(&mut self, time: f64) -> Sample {
        let (segments, starts) = (self.segments, self.starts);
        while self.first_running + 1 < segments.len()
            && time >= starts[self.first_running] + segments[self.first_running].duration()
        {
            let s = &segments[self.first_running];
            self.base = std::array::from_fn(|j| self.base[j] + s.to[j] - s.from[j]);
            self.first_running += 1;
        }
        let (mut q, mut v, mut a) = (self.base, [0.0; 6], [0.0; 6]);
        let mut segment = self.first_running;
        for (i, s) in segments.iter().enumerate().skip(self.first_running) {
            if starts[i] > time {
                break;
            }
            segment = i;
            let [qs, vs, as_] = s.at(time - starts[i]);
            for j in 0..6 {
                q[j] += qs[j] - s.from[j];
                v[j] += vs[j];
                a[j] += as_[j];
            }
        }
        Sample {
            time,
            segment,
            positions: q,
            velocities: v,
            accelerations: a,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(profile: &DoubleS, v: f64, a: f64, j: f64) {
        let n = 20_000;
        let total = profile.duration();
        let mut previous = profile.at(0.0);
        assert_eq!(previous[0], 0.0);
        for k in 1..=n {
            let t = total * f64::from(k) / f64::from(n);
            let [s, sv, sa, sj] = profile.at(t);
            assert!(
                sv <= v * (1.0 + 1e-9) && sv >= -1e-12,
                "speed {sv} > {v} at {t}"
            );
            assert!(
                sa.abs() <= a * (1.0 + 1e-9),
                "acceleration {sa} > {a} at {t}"
            );
            assert!(sj.abs() <= j * (1.0 + 1e-9), "jerk {sj} > {j}");
            assert!(s >= previous[0] - 1e-12, "went backwards at {t}");
            // Continuity: position and speed change by what the next derivative allows.
            let dt = total / f64::from(n);
            assert!((s - previous[0]).abs() <= v * dt * (1.0 + 1e-6) + 1e-12);
            assert!((sv - previous[1]).abs() <= a * dt * (1.0 + 1e-6) + 1e-12);
            assert!((sa - previous[2]).abs() <= j * dt * (1.0 + 1e-6) + 1e-12);
            previous = [s, sv, sa, sj];
        }
        assert!(
            (previous[0] - profile.length).abs() < 1e-9,
            "ends at {}",
            previous[0]
        );
        assert!(previous[1].abs() < 1e-9 && previous[2].abs() < 1e-9);
    }

    #[test]
    fn a_jerk_limited_profile_never_exceeds_its_limits() {
        // Long (cruise), medium (acceleration limit reached, no cruise), short (jerk only) moves.
        for length in [10.0, 1.0, 0.2, 0.01, 1e-5] {
            for (v, a, j) in [(2.0, 4.0, 32.0), (1.0, 10.0, 10.0), (5.0, 1.0, 100.0)] {
                let p = DoubleS::new(length, v, a, j);
                check(&p, v, a, j);
            }
        }
    }

    #[test]
    fn a_segment_moves_every_joint_within_its_own_limits() {
        let limits = Limits::scaled(0.5);
        let seg = Segment::new([0.0; 6], [1.0, -0.5, 0.2, 3.0, 0.0, 6.0], &limits);
        let samples = sample(std::slice::from_ref(&seg), &[0.0]);
        assert!(samples.len() > 10);
        for s in &samples {
            for i in 0..6 {
                assert!(s.velocities[i].abs() <= limits.velocity[i] * (1.0 + 1e-9));
                assert!(s.accelerations[i].abs() <= limits.acceleration[i] * (1.0 + 1e-9));
            }
        }
        // J6 (6 rad at 500°/s) bounds the time.
        assert!(seg.duration() > 6.0 / limits.velocity[5]);
        assert_eq!(samples.last().unwrap().positions, seg.to);
    }

    #[test]
    fn a_straight_tool_move_keeps_every_joint_within_its_limits_curvature_included() {
        use crate::dh::ToolFrame;
        use crate::ik::solve_nearest;
        use crate::kinematics::{forward, home};
        use nalgebra::{IsometryMatrix3, Rotation3, Translation3, Vector3};

        // A 14° turn of the tool 2° from the wrist singularity: J4 and J6 swing round on a bent
        // path.
        let mut from = home();
        from[4] = 2f64.to_radians();
        let start = forward(&from, ToolFrame::Tool);
        let turn = Rotation3::from_axis_angle(&Vector3::x_axis(), 14f64.to_radians());
        let end = start * IsometryMatrix3::from_parts(Translation3::identity(), turn);
        let to = solve_nearest(&end, ToolFrame::Tool, &from).unwrap();
        let path = CartesianPath::new(&from, &to, ToolFrame::Tool).unwrap();
        assert!(path.curvatures().iter().any(|&c| c > 0.0));
        let limits = Limits::scaled(1.0);
        let segment = Segment::along(from, path, &limits);
        let samples = sample(std::slice::from_ref(&segment), &[0.0]);
        for s in &samples {
            for j in 0..6 {
                assert!(s.velocities[j].abs() <= limits.velocity[j] * (1.0 + 1e-9));
                assert!(s.accelerations[j].abs() <= limits.acceleration[j] * (1.0 + 1e-9));
            }
        }
        // The stream's own second differences agree that no joint accelerates past its limit.
        for w in samples.windows(3) {
            let dt = 1.0 / RATE_HZ;
            if w[2].time - w[0].time < 2.0 * dt - 1e-9 {
                continue;
            }
            for j in 0..6 {
                let a =
                    (w[2].positions[j] - 2.0 * w[1].positions[j] + w[0].positions[j]) / (dt * dt);
                assert!(a.abs() <= limits.acceleration[j] * 1.05, "J{}: {a}", j + 1);
            }
        }
    }
}
