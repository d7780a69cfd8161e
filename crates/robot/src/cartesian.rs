//! A straight Cartesian move of one tool frame: its position along the line between the ends, its
//! rotation along the slerp between them, as joint angles at knots along the way.
//!
//! Knots lie at most [`KNOT_SPACING`] apart (a rotation counting at a 0.1 m lever), each solved
//! by the closed-form IK nearest the knot before; an interval whose joint-space middle strays more
//! than [`KNOT_TOLERANCE`] from the path is halved, up to [`MAX_HALVINGS`] times, so that the
//! joints between knots stay on the configuration the knots follow. Where that does not suffice
//! the IK jumps to another configuration (the path passes the wrist singularity, where J4 and J6
//! would have to spin about an axis they share, or J4 or J6 reaches its limit) and the move is
//! refused: the caller chooses another way to do the task.
//!
//! The stream solves the IK at every sample, nearest the knots' interpolation, so it lies on the
//! path exactly; the knots give the joints' rates and curvatures that time the move.

use nalgebra::{IsometryMatrix3, Translation3};

use crate::dh::ToolFrame;
use crate::ik::solve_nearest;
use crate::kinematics::{Joints, angle_between, forward};

/// The largest distance between knots, metres (a rotation counts at a 0.1 m lever).
pub const KNOT_SPACING: f64 = 0.001;

/// How far the joint-space middle of two knots may be from the path, metres (a rotation counts at
/// a 0.1 m lever): a tenth of the 0.5 mm the stream must keep to.
pub const KNOT_TOLERANCE: f64 = 0.000_05;

/// How many times an interval between knots may be halved before the move is refused.
pub const MAX_HALVINGS: u32 = 16;

/// The lever at which a rotation counts as a distance, metres.
const LEVER: f64 = 0.1;

/// A straight Cartesian move of `frame`, as joint angles at knots `s ∈ [0, 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct CartesianPath {
    /// The tool frame that moves straight.
    pub frame: ToolFrame,
    /// Where it starts and ends.
    ends: [IsometryMatrix3<f64>; 2],
    /// The path parameter of each knot, from 0 to 1.
    knots: Vec<f64>,
    /// The joint angles at each knot.
    joints: Vec<Joints>,
}

impl CartesianPath {
    /// The straight move of `frame` from where it is at `from` to where it is at `to`, ending at
    /// `to` exactly (`to` as a program gives it, within 1e-5 rad of the configuration the path
    /// reaches); why not, when the IK cannot follow it within the knot tolerance or it reaches
    /// another configuration.
    pub fn new(from: &Joints, to: &Joints, frame: ToolFrame) -> Result<CartesianPath, String> {
        let mut path = CartesianPath::to_pose(from, &forward(to, frame), frame)?;
        let last = path.joints.last_mut().expect("the start");
        if (0..6).any(|j| (last[j] - to[j]).abs() > 1e-5) {
            return Err("the straight path ends in another wrist configuration".into());
        }
        *last = *to;
        Ok(path)
    }

    /// The straight move of `frame` from where it is at `from` to `end`, ending in the
    /// configuration the path reaches; why not, when the IK cannot follow it within the knot
    /// tolerance.
    pub fn to_pose(
        from: &Joints,
        end: &IsometryMatrix3<f64>,
        frame: ToolFrame,
    ) -> Result<CartesianPath, String> {
        let start = forward(from, frame);
        let end = *end;
        let length = (end.translation.vector - start.translation.vector).norm()
            + LEVER * angle_between(&start.rotation, &end.rotation);
        let intervals = ((length / KNOT_SPACING).ceil() as usize).max(1);
        let mut path = CartesianPath {
            frame,
            ends: [start, end],
            knots: vec![0.0],
            joints: vec![*from],
        };
        for k in 1..=intervals {
            let s = k as f64 / intervals as f64;
            path.extend_to(s, &start, &end, MAX_HALVINGS)?;
        }
        Ok(path)
    }

    /// Adds the knot at `s` (after the last one), halving the interval where its joint-space
    /// middle strays from the path.
    fn extend_to(
        &mut self,
        s: f64,
        start: &IsometryMatrix3<f64>,
        end: &IsometryMatrix3<f64>,
        halvings: u32,
    ) -> Result<(), String> {
        let (s0, q0) = (
            *self.knots.last().expect("the start"),
            *self.joints.last().expect("the start"),
        );
        let q = solve_nearest(&along(start, end, s), self.frame, &q0)
            .ok_or("the straight path leaves the joint limits")?;
        let middle: Joints = std::array::from_fn(|j| 0.5 * (q0[j] + q[j]));
        let goal = along(start, end, 0.5 * (s0 + s));
        if distance(&forward(&middle, self.frame), &goal) <= KNOT_TOLERANCE {
            self.knots.push(s);
            self.joints.push(q);
            return Ok(());
        }
        if halvings == 0 {
            return Err(
                "the straight path needs the wrist to turn through its singularity or past \
                 J4's or J6's limit"
                    .into(),
            );
        }
        self.extend_to(0.5 * (s0 + s), start, end, halvings - 1)?;
        self.extend_to(s, start, end, halvings - 1)
    }

    /// The joint angles at `s ∈ [0, 1]`: solved on the path, nearest the knots' interpolation.
    pub fn position(&self, s: f64) -> Joints {
        let (i, u) = self.interval(s);
        let (q0, q1) = (&self.joints[i - 1], &self.joints[i]);
        let between: Joints = std::array::from_fn(|j| q0[j] + u * (q1[j] - q0[j]));
        match u {
            0.0 => *q0,
            1.0 => *q1,
            _ => solve_nearest(
                &along(&self.ends[0], &self.ends[1], s.clamp(0.0, 1.0)),
                self.frame,
                &between,
            )
            .unwrap_or(between),
        }
    }

    /// The joint angles' first and second derivatives by `s` at `s ∈ [0, 1]`, from the knots:
    /// the slope of the interval, the curvature at its start knot ([`CartesianPath::curvatures`]).
    pub fn derivatives(&self, s: f64) -> [Joints; 2] {
        let (i, _) = self.interval(s);
        let (s0, s1) = (self.knots[i - 1], self.knots[i]);
        let (q0, q1) = (&self.joints[i - 1], &self.joints[i]);
        let knot = if i >= 2 { i - 1 } else { 1 };
        [
            std::array::from_fn(|j| (q1[j] - q0[j]) / (s1 - s0)),
            std::array::from_fn(|j| self.curvature_at(knot, j)),
        ]
    }

    /// The interval `s ∈ [0, 1]` lies in (it ends at knot `i`) and how far into it, from 0 to 1.
    fn interval(&self, s: f64) -> (usize, f64) {
        let s = s.clamp(0.0, 1.0);
        let i = self
            .knots
            .partition_point(|&k| k <= s)
            .clamp(1, self.knots.len() - 1);
        let (s0, s1) = (self.knots[i - 1], self.knots[i]);
        (i, (s - s0) / (s1 - s0))
    }

    /// Joint `j`'s second difference at inner knot `i` (0 on a path of one interval).
    fn curvature_at(&self, i: usize, j: usize) -> f64 {
        if i + 1 >= self.knots.len() {
            return 0.0;
        }
        let (s0, s2) = (self.knots[i - 1], self.knots[i + 1]);
        let slope = |a: usize, b: usize| {
            (self.joints[b][j] - self.joints[a][j]) / (self.knots[b] - self.knots[a])
        };
        (slope(i, i + 1) - slope(i - 1, i)) / (0.5 * (s2 - s0))
    }

    /// Per joint, the largest rate `|dq/ds|` along the path, rad per unit of `s`.
    pub fn rates(&self) -> Joints {
        let mut rates = [0.0f64; 6];
        for i in 1..self.knots.len() {
            let ds = self.knots[i] - self.knots[i - 1];
            for (j, rate) in rates.iter_mut().enumerate() {
                *rate = rate.max((self.joints[i][j] - self.joints[i - 1][j]).abs() / ds);
            }
        }
        rates
    }

    /// Per joint, the largest curvature `|d²q/ds²|` along the path (second differences over the
    /// knots), rad per unit of `s` squared.
    pub fn curvatures(&self) -> Joints {
        std::array::from_fn(|j| {
            (1..self.knots.len().saturating_sub(1))
                .map(|i| self.curvature_at(i, j).abs())
                .fold(0.0, f64::max)
        })
    }

    /// The end configuration.
    pub fn end(&self) -> &Joints {
        self.joints.last().expect("the start")
    }
}

/// The pose a fraction `s` of the way from `start` to `end`: position on the line, rotation on the
/// slerp.
pub fn along(
    start: &IsometryMatrix3<f64>,
    end: &IsometryMatrix3<f64>,
    s: f64,
) -> IsometryMatrix3<f64> {
    IsometryMatrix3::from_parts(
        Translation3::from(start.translation.vector.lerp(&end.translation.vector, s)),
        start.rotation.slerp(&end.rotation, s),
    )
}

/// The distance between two poses, metres, a rotation counting at a 0.1 m lever.
fn distance(a: &IsometryMatrix3<f64>, b: &IsometryMatrix3<f64>) -> f64 {
    (a.translation.vector - b.translation.vector).norm()
        + LEVER * angle_between(&a.rotation, &b.rotation)
}

#[cfg(test)]
mod tests {
    use nalgebra::{Rotation3, Vector3};

    use super::*;
    use crate::kinematics::home;
    use crate::motion::off_path;

    fn pose_near_home(dz: f64, turn_deg: f64) -> (Joints, Joints) {
        let from = {
            let mut q = home();
            q[4] -= 0.6;
            q
        };
        let start = forward(&from, ToolFrame::Tool);
        let turn = Rotation3::from_axis_angle(&Vector3::y_axis(), turn_deg.to_radians());
        let mut end = start * IsometryMatrix3::from_parts(Translation3::identity(), turn);
        end.translation.vector.z += dz;
        let to = solve_nearest(&end, ToolFrame::Tool, &from).unwrap();
        (from, to)
    }

    #[test]
    fn a_straight_move_keeps_the_tool_on_its_line_between_knots() {
        let (from, to) = pose_near_home(-0.04, 14.0);
        let path = CartesianPath::new(&from, &to, ToolFrame::Tool).unwrap();
        let (start, end) = (
            forward(&from, ToolFrame::Tool),
            forward(&to, ToolFrame::Tool),
        );
        for k in 0..=997 {
            let q = path.position(f64::from(k) / 997.0);
            let (metres, radians) = off_path(&forward(&q, ToolFrame::Tool), &start, &end);
            assert!(
                metres < 1e-4 && radians < 1e-3,
                "{k}: {metres} m, {radians} rad"
            );
        }
        assert_eq!(path.position(1.0), to);
        assert_eq!(path.position(0.0), from);
    }
}
