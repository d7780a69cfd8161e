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
        q = next;
        out.push(Waypoint { step, stage, q });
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
