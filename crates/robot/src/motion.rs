//! The waypoints of one brick's transfer, as the authors' controller moves: across at a clearance
//! height to above the brick, down to 15 mm above it, onto it, twist 14° in two 7° steps, lift
//! 15 mm, rise back to the clearance height; then the same at the destination with the twist
//! turned back. (The authors pass through home between sites; crossing at a clearance height is
//! shorter and keeps the tool clear of what is built.)
//!
//! The pick twist turns about the disassembly pivot (the engaged edge's bottom, one brick height
//! below the tool tip), levering the brick off its studs; the place twist turns back about the
//! assembly pivot (7.8 mm along the tool's x axis), releasing the tool. Every pose is solved with
//! the closed-form IK, choosing the solution nearest the previous waypoint.
//!
//! The moves on a brick (press, twists, lift), and the approach and the rise where the wrist
//! allows, are straight Cartesian moves of the frame they are planned in ([`Motion::Linear`],
//! [`crate::cartesian`]); the crossings are joint moves. A transfer whose move on a brick the
//! wrist cannot follow (near its singularity) is refused, so that the caller presses another side.

use lego::{Brick, PressSide};
use nalgebra::{IsometryMatrix3, Rotation3, Translation3, UnitQuaternion, Vector3, Vector4};

use crate::cartesian::CartesianPath;
use crate::dh::ToolFrame;
use crate::ik::solve_nearest;
use crate::kinematics::{Joints, LIMITS_DEG, forward};
use crate::tool::grab_pose;
use crate::workcell::PlatePose;

/// Height of the approach and lift poses above the brick, metres.
pub const APPROACH_HEIGHT: f64 = 0.015;

/// One twist step, degrees (two steps make the paper's 14°).
pub const TWIST_STEP_DEG: f64 = 7.0;

/// Twist steps per pick or place.
pub const TWIST_STEPS: usize = 2;

/// What a waypoint is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// The home pose.
    Home,
    /// 15 mm above the brick.
    Approach,
    /// On the brick's edge, pressing.
    Press,
    /// One 7° twist step.
    Twist,
    /// 15 mm up after the twist.
    Lift,
    /// Straight up to the clearance height.
    Rise,
    /// Across to above the destination at the clearance height.
    Cross,
}

impl Stage {
    /// Every stage, for parsing.
    pub const ALL: [Stage; 7] = [
        Stage::Home,
        Stage::Approach,
        Stage::Press,
        Stage::Twist,
        Stage::Lift,
        Stage::Rise,
        Stage::Cross,
    ];

    /// The name written into programs.
    pub const fn name(self) -> &'static str {
        match self {
            Stage::Home => "HOME",
            Stage::Approach => "APPROACH",
            Stage::Press => "PRESS",
            Stage::Twist => "TWIST",
            Stage::Lift => "LIFT",
            Stage::Rise => "RISE",
            Stage::Cross => "CROSS",
        }
    }

    /// True for the moves on a brick: the press, the twists and the lift.
    pub const fn touches_brick(self) -> bool {
        matches!(self, Stage::Press | Stage::Twist | Stage::Lift)
    }

    /// True for the waypoints the arm passes without stopping when the next move allows: those of
    /// free travel (rise, cross), the approach into the press straight below it, the lift into the
    /// rise straight above it, and a twist step into the next about the same pivot.
    pub const fn blends(self) -> bool {
        matches!(
            self,
            Stage::Rise | Stage::Cross | Stage::Approach | Stage::Lift | Stage::Twist
        )
    }

    /// The stage a program names.
    pub fn from_name(name: &str) -> Option<Stage> {
        Stage::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// A joint target with what it is for and which plan step it belongs to.
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoint {
    /// 1-based plan step (0 for the closing return home).
    pub step: usize,
    /// What the move is for.
    pub stage: Stage,
    /// Joint angles, radians (DH convention).
    pub q: Joints,
    /// How the arm moves to it.
    pub motion: Motion,
}

/// How the arm moves to a waypoint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Straight in joint space (the controller's `J`).
    Joint,
    /// The tool frame along a straight Cartesian path (the controller's `L` in that tool frame).
    Linear(ToolFrame),
}

/// A waypoint and, for a straight move to it, the path the tool follows there.
#[derive(Clone, Debug, PartialEq)]
pub struct Move {
    /// The waypoint.
    pub waypoint: Waypoint,
    /// The straight path to it, for [`Motion::Linear`].
    pub path: Option<CartesianPath>,
}

/// Where a brick is picked or placed.
#[derive(Clone, Copy, Debug)]
pub struct Site<'a> {
    /// The plate.
    pub plate: &'a PlatePose,
    /// The brick there (where it is or where it goes).
    pub brick: &'a Brick,
}

/// The moves that carry a brick from `from` to `to`, engaging it at `side`, starting at
/// `current`; `clearance_z` is the crossing height of the tool tip (base frame). On failure, the
/// pose that no configuration within the joint limits reaches.
pub fn transfer(
    step: usize,
    from: Site<'_>,
    to: Site<'_>,
    side: PressSide,
    clearance_z: f64,
    current: &Joints,
) -> Result<Vec<Move>, String> {
    let mut out = Vec::with_capacity(16);
    let mut q = *current;
    let mut go = |stage: Stage, pose: IsometryMatrix3<f64>, tool: ToolFrame, what: &str| {
        let nearest =
            |from: &Joints| solve_nearest(&pose, tool, from).ok_or_else(|| what.to_string());
        // Crossing is free travel: where J4 or J6 has wound close to its limit, take the wrist
        // configuration nearest their middles there, so that the twists never run into a limit
        // (where the tool could not follow its path).
        let (next, motion, path) = match stage {
            Stage::Cross | Stage::Home => {
                let mut next = nearest(&q)?;
                if near_wrist_limit(&next) {
                    next = nearest(&[q[0], q[1], q[2], 0.0, q[4], 0.0])?;
                }
                (next, Motion::Joint, None)
            }
            // On a brick the tool must follow its straight path; up and down above one it
            // does where the wrist allows, else the check sees the joint move.
            _ => match CartesianPath::to_pose(&q, &pose, tool) {
                Ok(path) => (*path.end(), Motion::Linear(tool), Some(path)),
                Err(why) if stage.touches_brick() => return Err(format!("{what}: {why}")),
                Err(_) => (nearest(&q)?, Motion::Joint, None),
            },
        };
        let waypoint = Waypoint {
            step,
            stage,
            q: next,
            motion,
        };
        out.push(Move { waypoint, path });
        q = next;
        Ok::<Joints, String>(next)
    };
    for (site, sign, name) in [(from, 1.0, "the pick"), (to, -1.0, "the place")] {
        let grab = grab_pose(site.plate, site.brick, side);
        let over = raised(&grab, APPROACH_HEIGHT);
        let above = raised(&grab, clearance_z - grab.translation.z);
        go(
            Stage::Cross,
            above,
            ToolFrame::Tool,
            &format!("the crossing above {name}"),
        )?;
        go(
            Stage::Approach,
            over,
            ToolFrame::Tool,
            &format!("15 mm above {name}"),
        )?;
        let mut now = go(
            Stage::Press,
            grab,
            ToolFrame::Tool,
            &format!("the press at {name}"),
        )?;
        let pivot = if sign > 0.0 {
            ToolFrame::Disassemble
        } else {
            ToolFrame::Assemble
        };
        for _ in 0..TWIST_STEPS {
            let turn =
                Rotation3::from_axis_angle(&Vector3::y_axis(), sign * TWIST_STEP_DEG.to_radians());
            let pose =
                forward(&now, pivot) * IsometryMatrix3::from_parts(Translation3::identity(), turn);
            now = go(Stage::Twist, pose, pivot, &format!("the twist at {name}"))?;
        }
        let lift = raised(&forward(&now, ToolFrame::Assemble), APPROACH_HEIGHT);
        now = go(
            Stage::Lift,
            lift,
            ToolFrame::Assemble,
            &format!("the lift at {name}"),
        )?;
        let tip = forward(&now, ToolFrame::Tool);
        let up = raised(&tip, clearance_z - tip.translation.z);
        go(
            Stage::Rise,
            up,
            ToolFrame::Tool,
            &format!("the rise above {name}"),
        )?;
    }
    Ok(out)
}

/// How far the streamed tool may stray from its straight Cartesian path while it is on a brick
/// (press, twist, lift), metres.
pub const PATH_TOLERANCE: f64 = 0.0005;

/// How far `pose` is from the straight path between `start` and `end`: its distance from the line
/// between their positions (metres) and its angle from the nearest rotation on the slerp between
/// theirs (radians).
pub fn off_path(
    pose: &IsometryMatrix3<f64>,
    start: &IsometryMatrix3<f64>,
    end: &IsometryMatrix3<f64>,
) -> (f64, f64) {
    let (a, b, p) = (
        start.translation.vector,
        end.translation.vector,
        pose.translation.vector,
    );
    let d = b - a;
    let t = if d.norm_squared() > 0.0 {
        ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let off_line = (p - (a + t * d)).norm();
    (
        off_line,
        off_slerp(&pose.rotation, &start.rotation, &end.rotation),
    )
}

/// The angle between `rotation` and the nearest rotation on the slerp from `start` to `end`,
/// radians. The slerp is an arc of a great circle of unit quaternions; the nearest point of that
/// circle to `rotation`'s quaternion (either sign) is its projection onto the circle's plane,
/// clamped to the arc.
fn off_slerp(rotation: &Rotation3<f64>, start: &Rotation3<f64>, end: &Rotation3<f64>) -> f64 {
    let quaternion =
        |r: &Rotation3<f64>| UnitQuaternion::from_rotation_matrix(r).into_inner().coords;
    let (q, q0, mut q1) = (quaternion(rotation), quaternion(start), quaternion(end));
    if q0.dot(&q1) < 0.0 {
        q1 = -q1; // the slerp takes the shorter way
    }
    let across = q1 - q0 * q0.dot(&q1);
    let arc = across.norm().atan2(q0.dot(&q1));
    let axis = across.try_normalize(1e-15).unwrap_or_else(Vector4::zeros);
    let nearest = |q: Vector4<f64>| {
        let phase = q.dot(&axis).atan2(q.dot(&q0)).clamp(0.0, arc);
        let on_arc = q0 * phase.cos() + axis * phase.sin();
        let along = q.dot(&on_arc);
        2.0 * (q - on_arc * along).norm().atan2(along)
    };
    nearest(q).min(nearest(-q))
}

/// How close to its limit J4 or J6 may come at a crossing, degrees (the twists and presses that
/// follow turn them by less).
pub const WRIST_MARGIN_DEG: f64 = 45.0;

/// True when J4 or J6 is within [`WRIST_MARGIN_DEG`] of a limit.
fn near_wrist_limit(q: &Joints) -> bool {
    [3, 5].into_iter().any(|j| {
        let (lo, hi) = LIMITS_DEG[j];
        let deg = q[j].to_degrees();
        deg < lo + WRIST_MARGIN_DEG || deg > hi - WRIST_MARGIN_DEG
    })
}

/// `pose` moved up by `height` along the base frame's z.
fn raised(pose: &IsometryMatrix3<f64>, height: f64) -> IsometryMatrix3<f64> {
    let mut up = *pose;
    up.translation.vector.z += height;
    up
}

#[cfg(test)]
mod tests {
    use lego::{BrickKind, Colour, Orientation};

    use super::*;
    use crate::kinematics::home;
    use crate::storage::paper_plates;

    /// The largest distance the twist pivot moves from where it pressed, along the straight paths
    /// of the twists that follow the press at `press`, metres.
    fn pivot_drift(waypoints: &[Waypoint], press: usize, pivot: ToolFrame) -> f64 {
        let at = forward(&waypoints[press].q, pivot).translation.vector;
        let mut drift: f64 = 0.0;
        let twists = waypoints[press + 1..]
            .iter()
            .take_while(|w| w.stage == Stage::Twist)
            .count();
        for pair in waypoints[press..=press + twists].windows(2) {
            assert_eq!(pair[1].motion, Motion::Linear(pivot));
            let path = CartesianPath::new(&pair[0].q, &pair[1].q, pivot).unwrap();
            for k in 0..=50 {
                let q = path.position(f64::from(k) / 50.0);
                drift = drift.max((forward(&q, pivot).translation.vector - at).norm());
            }
        }
        drift
    }

    #[test]
    fn every_twist_keeps_its_pivot_where_it_pressed() {
        let (assembly, storage) = paper_plates();
        let stored = Brick::new(BrickKind::B2x4, Colour::Red, 2, 20, 1, Orientation::AlongY);
        for (x, y) in [(4, 4), (40, 6), (6, 40), (40, 40), (22, 22)] {
            let target = Brick::new(BrickKind::B2x4, Colour::Red, x, y, 1, Orientation::AlongX);
            let from = Site {
                plate: &storage,
                brick: &stored,
            };
            let to = Site {
                plate: &assembly,
                brick: &target,
            };
            let transfers: Vec<Vec<Waypoint>> = PressSide::ALL
                .into_iter()
                .filter_map(|side| transfer(1, from, to, side, 0.08, &home()).ok())
                .map(|moves| moves.into_iter().map(|m| m.waypoint).collect())
                .collect();
            assert!(!transfers.is_empty(), "({x}, {y}): some side is reachable");
            for w in &transfers {
                let presses: Vec<usize> = (0..w.len())
                    .filter(|&i| w[i].stage == Stage::Press)
                    .collect();
                assert_eq!(presses.len(), 2);
                for (press, pivot) in presses
                    .into_iter()
                    .zip([ToolFrame::Disassemble, ToolFrame::Assemble])
                {
                    let drift = pivot_drift(w, press, pivot);
                    assert!(drift <= 1e-4, "({x}, {y}) {pivot:?}: {drift} m");
                }
            }
        }
    }

    #[test]
    fn off_path_turns_from_the_nearest_rotation_on_the_slerp() {
        use crate::kinematics::angle_between;
        let turn = |axis: Vector3<f64>, deg: f64| {
            Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), deg.to_radians())
        };
        let start = turn(Vector3::new(0.3, -1.0, 0.2), 40.0);
        let end = start * turn(Vector3::new(1.0, 0.4, -0.5), 25.0);
        let iso = |r: Rotation3<f64>| IsometryMatrix3::from_parts(Translation3::identity(), r);
        for (axis, deg) in [
            (Vector3::new(0.0, 0.0, 1.0), 3.0),
            (Vector3::new(1.0, 1.0, 0.0), 60.0),
            (Vector3::new(-0.2, 0.7, 0.1), 170.0),
        ] {
            let pose = start * turn(axis, deg);
            let (_, off) = off_path(&iso(pose), &iso(start), &iso(end));
            let sampled = (0..=20_000)
                .map(|k| angle_between(&pose, &start.slerp(&end, f64::from(k) / 20_000.0)))
                .fold(f64::INFINITY, f64::min);
            assert!(
                (off - sampled).abs() < 1e-6,
                "{deg}°: {off} against {sampled}"
            );
        }
        let on = start.slerp(&end, 0.3);
        assert!(off_path(&iso(on), &iso(start), &iso(end)).1 < 1e-7);
    }
}
