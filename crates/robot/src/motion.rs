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

use lego::{Brick, PressSide};
use nalgebra::{IsometryMatrix3, Rotation3, Translation3, Vector3};

use crate::dh::ToolFrame;
use crate::ik::{solve_nearest, wrap};
use crate::kinematics::{Joints, LIMITS_DEG, angle_between, forward};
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
}

/// Where a brick is picked or placed.
#[derive(Clone, Copy, Debug)]
pub struct Site<'a> {
    /// The plate.
    pub plate: &'a PlatePose,
    /// The brick there (where it is or where it goes).
    pub brick: &'a Brick,
}

/// The waypoints that carry a brick from `from` to `to`, engaging it at `side`, starting at
/// `current`; `clearance_z` is the crossing height of the tool tip (base frame). On failure, the
/// pose that no configuration within the joint limits reaches.
pub fn transfer(
    step: usize,
    from: Site<'_>,
    to: Site<'_>,
    side: PressSide,
    clearance_z: f64,
    current: &Joints,
) -> Result<Vec<Waypoint>, String> {
    let mut out = Vec::with_capacity(16);
    let mut q = *current;
    let mut go = |stage: Stage, pose: IsometryMatrix3<f64>, tool: ToolFrame, what: &str| {
        let mut next = solve_nearest(&pose, tool, &q).ok_or_else(|| what.to_string())?;
        // Crossing is free travel: where J4 or J6 has wound close to its limit, unwind it
        // towards its middle there, so that the twists never run into the limit (which would
        // flip the wrist over the brick).
        if stage == Stage::Cross && near_wrist_limit(&next) {
            let mut unwound = q;
            unwound[3] = wrap(unwound[3]);
            unwound[5] = wrap(unwound[5]);
            next = solve_nearest(&pose, tool, &unwound).ok_or_else(|| what.to_string())?;
        }
        if matches!(stage, Stage::Press | Stage::Twist | Stage::Lift) {
            // The tool is on the brick: follow the straight Cartesian path where the wrist allows.
            let start = forward(&q, tool);
            let mut path = Vec::new();
            if engaged_path(&q, &next, &start, &pose, tool, MAX_SPLITS, &mut path).is_none() {
                path = vec![next];
            }
            out.extend(path.into_iter().map(|q| Waypoint { step, stage, q }));
        } else {
            out.push(Waypoint {
                step,
                stage,
                q: next,
            });
        }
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

/// How far the tool frame may drift from the straight Cartesian path (positions on the line
/// between the ends, rotations on the slerp between them) while the tool is on a brick (press,
/// twist, lift), metres; a rotation counts at a 0.1 m lever.
pub const PATH_TOLERANCE: f64 = 0.0005;

/// How many times a move on a brick may be halved to keep within [`PATH_TOLERANCE`].
const MAX_SPLITS: u32 = 6;

/// Appends to `out` the joint targets that take `tool` from `start` (at `from`) to `end` (at `to`)
/// within [`PATH_TOLERANCE`] of the straight Cartesian path: `to` alone where the joint-space line
/// already keeps to it, otherwise the path halved (by IK of the midpoint, nearest `from`) until
/// it does. `None` when `splits` halvings do not suffice: near the wrist singularity (J5 = 0),
/// where J4 and J6 must spin round, the caller keeps the plain joint-space move.
fn engaged_path(
    from: &Joints,
    to: &Joints,
    start: &IsometryMatrix3<f64>,
    end: &IsometryMatrix3<f64>,
    tool: ToolFrame,
    splits: u32,
    out: &mut Vec<Joints>,
) -> Option<()> {
    let strays = (1..8).any(|k| {
        let s = f64::from(k) / 8.0;
        let q: Joints = std::array::from_fn(|j| from[j] + s * (to[j] - from[j]));
        distance_from_path(&forward(&q, tool), start, end) > PATH_TOLERANCE
    });
    if !strays {
        out.push(*to);
        return Some(());
    }
    if splits == 0 {
        return None;
    }
    let middle = IsometryMatrix3::from_parts(
        Translation3::from(start.translation.vector.lerp(&end.translation.vector, 0.5)),
        start.rotation.slerp(&end.rotation, 0.5),
    );
    let q_middle = solve_nearest(&middle, tool, from)?;
    engaged_path(from, &q_middle, start, &middle, tool, splits - 1, out)?;
    engaged_path(&q_middle, to, &middle, end, tool, splits - 1, out)
}

/// How far `pose` is from the straight path between `start` and `end`: its distance from the line
/// between their positions plus, at a 0.1 m lever, its angle from the nearest rotation on the
/// slerp between theirs, metres.
fn distance_from_path(
    pose: &IsometryMatrix3<f64>,
    start: &IsometryMatrix3<f64>,
    end: &IsometryMatrix3<f64>,
) -> f64 {
    let (off_line, off_turn) = off_path(pose, start, end);
    off_line + 0.1 * off_turn
}

/// How far `pose` is from the straight path between `start` and `end`: its distance from the line
/// between their positions (metres) and its angle from the nearest rotation on the slerp between
/// theirs, sampled every 1/64 of the way (radians).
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
    let off_turn = (0..=64)
        .map(|k| {
            let on_path = start.rotation.slerp(&end.rotation, f64::from(k) / 64.0);
            angle_between(&pose.rotation, &on_path)
        })
        .fold(f64::INFINITY, f64::min);
    (off_line, off_turn)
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

    /// The largest distance the twist pivot moves from where it pressed, over every move of the
    /// twists (sampled along the joint-space lines), metres.
    fn pivot_drift(waypoints: &[Waypoint], press: usize, pivot: ToolFrame) -> f64 {
        let at = forward(&waypoints[press].q, pivot).translation.vector;
        let mut drift: f64 = 0.0;
        let twists = waypoints[press + 1..]
            .iter()
            .take_while(|w| w.stage == Stage::Twist)
            .count();
        for pair in waypoints[press..=press + twists].windows(2) {
            for k in 0..=20 {
                let s = f64::from(k) / 20.0;
                let q: Joints =
                    std::array::from_fn(|j| pair[0].q[j] + s * (pair[1].q[j] - pair[0].q[j]));
                drift = drift.max((forward(&q, pivot).translation.vector - at).norm());
            }
        }
        drift
    }

    #[test]
    fn twists_away_from_the_wrist_singularity_keep_their_pivot() {
        let (assembly, storage) = paper_plates();
        let stored = Brick::new(BrickKind::B2x4, Colour::Red, 2, 20, 1, Orientation::AlongY);
        for (x, y) in [(4, 4), (40, 6), (6, 40), (40, 40)] {
            let target = Brick::new(BrickKind::B2x4, Colour::Red, x, y, 1, Orientation::AlongX);
            let from = Site {
                plate: &storage,
                brick: &stored,
            };
            let to = Site {
                plate: &assembly,
                brick: &target,
            };
            let w = transfer(1, from, to, PressSide::MinusY, 0.08, &home()).unwrap();
            let presses: Vec<usize> = (0..w.len())
                .filter(|&i| w[i].stage == Stage::Press)
                .collect();
            let last_press = |before: usize| presses.iter().rev().find(|&&p| p < before).copied();
            let twists: Vec<usize> = (1..w.len())
                .filter(|&i| w[i].stage == Stage::Twist && w[i - 1].stage == Stage::Press)
                .collect();
            assert_eq!(twists.len(), 2);
            for (k, pivot) in [ToolFrame::Disassemble, ToolFrame::Assemble]
                .into_iter()
                .enumerate()
            {
                let press = last_press(twists[k]).unwrap();
                if w[press].q[4].abs() < 10f64.to_radians() {
                    continue; // near the singularity the plain joint move is kept
                }
                let drift = pivot_drift(&w, press, pivot);
                assert!(
                    drift <= PATH_TOLERANCE + 1e-4,
                    "({x}, {y}) {pivot:?}: {drift} m"
                );
            }
        }
    }
}
