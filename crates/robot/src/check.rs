//! The check of every streamed sample: joint limits, speeds and accelerations; the tool (tip to
//! flange) and the brick it carries above the table and outside every brick other than the one
//! the step handles.

use lego::{Brick, Structure};
use nalgebra::{IsometryMatrix3, Point3, Vector3};

use crate::dh::ToolFrame;
use crate::error::RobotError;
use crate::kinematics::{forward, limit_violation};
use crate::motion::{Stage, Waypoint};
use crate::timed::Program;
use crate::tool::grab_offset;
use crate::trajectory::Limits;
use crate::workcell::{PlatePose, Workcell};

/// How deep a tool point may touch a brick's surface before it counts as inside, metres.
pub const CONTACT_TOLERANCE: f64 = 0.0005;

/// Bricks whose top-face centre is farther than this from the tool tip cannot meet the tool
/// (0.11 m to the flange) or the brick it carries (reaching up to 0.07 m from the tip) plus the
/// brick's own half-diagonal (up to 0.04 m), metres.
const NEAR: f64 = 0.25;

/// Points checked along the tool, from its tip up to the flange (metres above the tip along the
/// tool axis).
pub const TOOL_POINTS: [f64; 4] = [0.0, 0.03, 0.07, 0.1142];

/// Checks every sample of `program` (see the module notes); `stored` is the brick of every
/// workcell slot and `slots` the slot of each plan step.
pub fn check(
    program: &Program,
    limits: &Limits,
    plan: &Structure,
    workcell: &Workcell,
    stored: &[Brick],
    slots: &[usize],
) -> Result<(), RobotError> {
    let table_z = workcell.assembly.centre[2].min(workcell.storage.centre[2]);
    let boxes_of = |plate: &PlatePose, bricks: &mut dyn Iterator<Item = &Brick>| {
        bricks
            .map(|b| {
                let [sx, sy, _] = b.kind.size_m();
                let frame = plate.brick_frame(b);
                (frame.inverse(), sx, sy, frame.translation.vector)
            })
            .collect::<Vec<_>>()
    };
    let built = boxes_of(&workcell.assembly, &mut plan.bricks.iter());
    let storage = boxes_of(&workcell.storage, &mut stored.iter());
    let carrying = carrying_flags(&program.waypoints);
    let in_slot: Vec<Option<usize>> = (0..stored.len())
        .map(|s| slots.iter().position(|&x| x == s))
        .collect();
    for s in &program.samples {
        let target = &program.waypoints[s.segment + 1];
        let step = target.step;
        let stage = target.stage.name().to_lowercase();
        let fail = |reason: String| RobotError::UnsafeSample {
            step,
            time: s.time,
            reason: format!("moving to {stage}: {reason}"),
        };
        if let Some((j, deg)) = limit_violation(&s.positions) {
            return Err(fail(format!("J{} at {deg:.2}° is beyond its limit", j + 1)));
        }
        if let Some(j) = (0..6).find(|&j| s.velocities[j].abs() > limits.velocity[j] * (1.0 + 1e-9))
        {
            return Err(fail(format!(
                "J{} moves faster than its speed limit",
                j + 1
            )));
        }
        if let Some(j) =
            (0..6).find(|&j| s.accelerations[j].abs() > limits.acceleration[j] * (1.0 + 1e-6))
        {
            return Err(fail(format!("J{} accelerates beyond its limit", j + 1)));
        }
        let tip = forward(&s.positions, ToolFrame::Tool);
        let up = -tip.rotation.matrix().column(2).into_owned();
        let mut points: Vec<(Point3<f64>, &str, f64)> = TOOL_POINTS
            .iter()
            .map(|along| {
                let p = Point3::from(tip.translation.vector + *along * up);
                (p, "the tool", CONTACT_TOLERANCE)
            })
            .collect();
        // The carried brick hangs below the tip; its bottom may rest on the plate.
        if carrying[s.segment + 1] {
            let brick = &plan.bricks[step - 1];
            let side = brick.meta.press_side.expect("chosen above");
            let frame = tip * grab_offset(brick, side).inverse();
            for p in surface_points(brick) {
                points.push((frame * p, "the carried brick", -CONTACT_TOLERANCE));
            }
        }
        // Only bricks near the tip can meet the tool or what it carries.
        let tip_at = tip.translation.vector;
        let near = |centre: &Vector3<f64>| (centre - tip_at).norm() < NEAR;
        // Built bricks are there up to the step's own brick (exclusive); in both programs, while
        // step n runs, storage holds the unused slots and those of the steps after n (not yet
        // picked, or already returned).
        let near_built: Vec<usize> = (0..step.saturating_sub(1).min(built.len()))
            .filter(|&k| near(&built[k].3))
            .collect();
        let near_stored: Vec<usize> = (0..storage.len())
            .filter(|&k| in_slot[k].is_none_or(|owner| owner + 1 > step) && near(&storage[k].3))
            .collect();
        for (p, what, table_margin) in points {
            if p.z < table_z + table_margin {
                return Err(fail(format!(
                    "{what} touches the table ({:+.1} mm from its top)",
                    (p.z - table_z) * 1e3
                )));
            }
            for &k in &near_built {
                let (to_local, sx, sy, _) = &built[k];
                if inside(to_local, *sx, *sy, &p) {
                    return Err(fail(format!("{what} enters the built {}", plan.bricks[k])));
                }
            }
            for &k in &near_stored {
                let (to_local, sx, sy, _) = &storage[k];
                if inside(to_local, *sx, *sy, &p) {
                    return Err(fail(format!("{what} enters the stored {}", stored[k])));
                }
            }
        }
    }
    Ok(())
}

/// For each waypoint, whether the tool carries a brick on the move to it: from the lift after the
/// pick's twists to the press at the destination, as [`crate::simulate`] runs it (during the
/// pick's twists the brick pivots on its own bottom edge, inside the room the press side keeps
/// free).
fn carrying_flags(waypoints: &[Waypoint]) -> Vec<bool> {
    let mut holding = false;
    let mut previous = Stage::Home;
    waypoints
        .iter()
        .map(|w| {
            if w.stage == Stage::Lift && previous == Stage::Twist {
                holding = !holding;
            }
            previous = w.stage;
            // At the destination the twists release the brick where it was pressed.
            holding && w.stage != Stage::Twist
        })
        .collect()
}

/// Points on a brick's top and bottom faces, at most a stud apart, in its brick frame.
fn surface_points(brick: &Brick) -> Vec<Point3<f64>> {
    let [sx, sy, h] = brick.kind.size_m();
    let (nx, ny) = (brick.kind.short() + 1, brick.kind.long() + 1);
    let mut points = Vec::with_capacity((2 * nx * ny) as usize);
    for i in 0..nx {
        for j in 0..ny {
            let x = -sx / 2.0 + sx * f64::from(i) / f64::from(nx - 1);
            let y = -sy / 2.0 + sy * f64::from(j) / f64::from(ny - 1);
            points.push(Point3::new(x, y, 0.0));
            points.push(Point3::new(x, y, -h));
        }
    }
    points
}

/// True when `p` lies inside the brick body whose top-face frame `to_local` maps into (sides
/// `sx × sy`), deeper than [`CONTACT_TOLERANCE`].
fn inside(to_local: &IsometryMatrix3<f64>, sx: f64, sy: f64, p: &Point3<f64>) -> bool {
    let l: Vector3<f64> = (to_local * p).coords;
    let t = CONTACT_TOLERANCE;
    l.x.abs() < sx / 2.0 - t
        && l.y.abs() < sy / 2.0 - t
        && l.z < -t
        && l.z > -lego::catalogue::BRICK_HEIGHT + t
}
