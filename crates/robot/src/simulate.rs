//! Simulated execution: the programs run against a world of stored and built bricks.
//!
//! The world knows nothing of the plan. When the tool has pressed (`PRESS`), twisted and starts
//! to lift, an empty tool picks the brick whose edge it pressed (found from forward kinematics of
//! the press pose: the tool frame within [`POSITION_TOLERANCE`] and [`ANGLE_TOLERANCE`] of a
//! free brick's grab pose on some side), and a loaded tool places its brick where forward
//! kinematics puts it, snapped to the stud grid of the plate under it; a place more than the
//! tolerance off the grid, into another brick, or onto nothing is refused.
//!
//! [`run`] logs every pick and place as an [`Event`] with the world after it, so that a moment of
//! the program can be shown as it was ([`crate::timeline`]).

use lego::{Brick, BrickKind, Colour, Orientation, PressSide, Structure};
use nalgebra::IsometryMatrix3;

use crate::dh::ToolFrame;
use crate::error::RobotError;
use crate::kinematics::{angle_between, forward};
use crate::motion::{Stage, Waypoint};
use crate::tool::{grab_offset, grab_pose};
use crate::workcell::{PlatePose, Workcell};

/// How far the tool may be from a brick's grab pose, or a placed brick from the grid, metres.
pub const POSITION_TOLERANCE: f64 = 0.0005;

/// How far the tool or a placed brick may be turned from the grid, radians (1°).
pub const ANGLE_TOLERANCE: f64 = 0.017_453_292_519_943_295;

/// Which plate a brick is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// The build plate.
    Assembly,
    /// The storage plate.
    Storage,
}

/// The bricks on both plates.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    /// On the build plate, in the order they arrived.
    pub built: Vec<Brick>,
    /// On the storage plate.
    pub stored: Vec<Brick>,
}

impl World {
    fn bricks(&self, place: Place) -> &Vec<Brick> {
        match place {
            Place::Assembly => &self.built,
            Place::Storage => &self.stored,
        }
    }

    fn bricks_mut(&mut self, place: Place) -> &mut Vec<Brick> {
        match place {
            Place::Assembly => &mut self.built,
            Place::Storage => &mut self.stored,
        }
    }
}

/// The brick in the tool: its type, colour and the edge the tool holds it by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Held {
    /// The brick type.
    pub kind: BrickKind,
    /// Its colour.
    pub colour: Colour,
    /// The edge the tool engaged.
    pub side: PressSide,
}

impl Held {
    /// The held brick's frame (top-face centre, x along its short side) for a tool frame `tool`:
    /// rigid with the tool from the press that engages it to the press that sets it down.
    pub fn brick_frame(&self, tool: &IsometryMatrix3<f64>) -> IsometryMatrix3<f64> {
        let probe = Brick::new(self.kind, self.colour, 0, 0, 1, Orientation::AlongY);
        tool * grab_offset(&probe, self.side).inverse()
    }
}

/// A pick or a place, as [`run`] carried it out.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// The index of the press waypoint where the tool engaged the brick: from there a picked brick
    /// moves with the tool and a placed one stays on its plate.
    pub press: usize,
    /// The brick in the tool afterwards (`None` after a place).
    pub holding: Option<Held>,
    /// Both plates afterwards.
    pub world: World,
}

/// Runs one program's waypoints on `world`, returning every pick and place in order.
pub fn run(
    waypoints: &[Waypoint],
    workcell: &Workcell,
    world: &mut World,
) -> Result<Vec<Event>, RobotError> {
    let plates = [
        (Place::Assembly, &workcell.assembly),
        (Place::Storage, &workcell.storage),
    ];
    let mut press: Option<(usize, IsometryMatrix3<f64>)> = None;
    let mut holding: Option<Held> = None;
    let mut previous = Stage::Home;
    let mut events = Vec::new();
    for (i, w) in waypoints.iter().enumerate() {
        let fail = |reason: String| RobotError::Simulation {
            step: w.step,
            reason,
        };
        match w.stage {
            Stage::Press => press = Some((i, forward(&w.q, ToolFrame::Tool))),
            Stage::Lift if previous == Stage::Twist => {
                let (at, pose) = press
                    .take()
                    .ok_or_else(|| fail("a twist without a press".into()))?;
                holding = match holding.take() {
                    None => Some(pick(&pose, &plates, world).map_err(fail)?),
                    Some(carried) => {
                        place(&pose, carried, &plates, world).map_err(fail)?;
                        None
                    }
                };
                events.push(Event {
                    press: at,
                    holding,
                    world: world.clone(),
                });
            }
            _ => {}
        }
        previous = w.stage;
    }
    match holding {
        Some(Held { kind, colour, .. }) => Err(RobotError::Simulation {
            step: waypoints.last().map_or(0, |w| w.step),
            reason: format!("the program ends with a {colour} {kind} still in the tool"),
        }),
        None => Ok(events),
    }
}

/// Takes the free brick whose grab pose the tool pressed.
fn pick(
    pose: &IsometryMatrix3<f64>,
    plates: &[(Place, &PlatePose)],
    world: &mut World,
) -> Result<Held, String> {
    for &(place, plate) in plates {
        let bricks = world.bricks(place);
        let found = bricks.iter().enumerate().find_map(|(i, b)| {
            let covered = bricks
                .iter()
                .any(|o| o.z == b.z + 1 && o.overlaps_footprint(b));
            if covered {
                return None;
            }
            PressSide::ALL
                .into_iter()
                .find(|s| close(&grab_pose(plate, b, *s), pose))
                .map(|s| (i, s))
        });
        if let Some((i, side)) = found {
            let brick = world.bricks_mut(place).remove(i);
            return Ok(Held {
                kind: brick.kind,
                colour: brick.colour,
                side,
            });
        }
    }
    let t = pose.translation.vector;
    Err(format!(
        "the tool pressed at ({:.4}, {:.4}, {:.4}) m where no free brick's edge is",
        t.x, t.y, t.z
    ))
}

/// Puts the carried brick where the tool holds it, snapped to the grid.
fn place(
    pose: &IsometryMatrix3<f64>,
    held: Held,
    plates: &[(Place, &PlatePose)],
    world: &mut World,
) -> Result<(), String> {
    let Held { kind, colour, .. } = held;
    let frame = held.brick_frame(pose);
    let best = plates
        .iter()
        .filter_map(|&(place, plate)| plate.snap(kind, &frame).map(|s| (place, s)))
        .min_by(|a, b| a.1.position_error.total_cmp(&b.1.position_error));
    let Some((place, snapped)) = best else {
        return Err(format!("the {colour} {kind} was released off both plates"));
    };
    if snapped.position_error > POSITION_TOLERANCE || snapped.yaw_error > ANGLE_TOLERANCE {
        return Err(format!(
            "the {colour} {kind} was released {:.2} mm and {:.2}° off the stud grid",
            snapped.position_error * 1e3,
            snapped.yaw_error.to_degrees()
        ));
    }
    let brick = Brick::new(kind, colour, snapped.x, snapped.y, snapped.z, snapped.ori);
    let bricks = world.bricks_mut(place);
    if let Some(other) = bricks.iter().find(|o| o.collides(&brick)) {
        return Err(format!("{brick} was pressed into {other}"));
    }
    let supported = brick.z == 1
        || bricks
            .iter()
            .any(|o| o.z + 1 == brick.z && o.overlaps_footprint(&brick));
    if !supported {
        return Err(format!("{brick} was released with nothing under it"));
    }
    bricks.push(brick);
    Ok(())
}

/// True when two tool frames agree within the tolerances.
fn close(a: &IsometryMatrix3<f64>, b: &IsometryMatrix3<f64>) -> bool {
    let dp = (a.translation.vector - b.translation.vector).norm();
    let angle = angle_between(&a.rotation, &b.rotation);
    dp <= POSITION_TOLERANCE && angle <= ANGLE_TOLERANCE
}

/// True when both lists hold the same placements (in any order).
pub fn same_bricks(a: &[Brick], b: &[Brick]) -> bool {
    let mut used = vec![false; b.len()];
    a.len() == b.len()
        && a.iter().all(|x| {
            let found = (0..b.len()).find(|&i| !used[i] && b[i].same_placement(x));
            found.map(|i| used[i] = true).is_some()
        })
}

/// What the simulated runs found.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The build plate after assembly.
    pub built: Vec<Brick>,
    /// True when it holds exactly the plan's bricks.
    pub built_matches_plan: bool,
    /// True when, after disassembly, the build plate is empty and the storage is as it was.
    pub storage_restored: bool,
}

/// Runs the assembly and then the disassembly on a world that starts with `stored` in storage
/// and an empty build plate, and compares the results with the plan and the starting storage.
pub fn verify(
    assembly: &[Waypoint],
    disassembly: &[Waypoint],
    plan: &Structure,
    workcell: &Workcell,
    stored: &[Brick],
) -> Result<Report, RobotError> {
    let mut world = World {
        built: Vec::new(),
        stored: stored.to_vec(),
    };
    run(assembly, workcell, &mut world)?;
    let built = world.built.clone();
    let built_matches_plan = same_bricks(&built, &plan.bricks);
    run(disassembly, workcell, &mut world)?;
    let storage_restored = world.built.is_empty() && same_bricks(&world.stored, stored);
    Ok(Report {
        built,
        built_matches_plan,
        storage_restored,
    })
}
