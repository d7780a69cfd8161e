//! The assembly and disassembly programs of a plan: storage allocation, press sides, waypoints,
//! timed trajectories, each checked sample by sample ([`crate::check`]).

use lego::{Brick, PressSide, Structure};

use crate::check::check;
use crate::error::RobotError;
use crate::kinematics::{Joints, home};
use crate::motion::{Motion, Site, Stage, Waypoint, transfer};
use crate::storage::{allocate, stored_bricks, with_brick_seq};
use crate::timed::{blendable, segment, timed};
use crate::tool::{PREFERENCE, obstruction};
use crate::trajectory::Limits;
use crate::workcell::{PlatePose, Workcell};

pub use crate::timed::Program;

/// How many press sides the disassembly may drop, one step at a time, for motions the check
/// refuses, before it falls back to the assembly's sides.
const MAX_DROPPED: usize = 8;

/// How far above the highest brick (built or stored) the tool tip crosses, metres.
pub const CLEARANCE: f64 = 0.04;

/// Options for building programs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Fraction of the data sheet's joint speeds used (0 < scale ≤ 1).
    pub speed_scale: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options { speed_scale: 0.5 }
    }
}

/// Both programs of a plan.
#[derive(Clone, Debug)]
pub struct Programs {
    /// The plan with each step's `brick_seq` and `press_side` filled in.
    pub plan: Structure,
    /// Workcell slot of each step.
    pub slots: Vec<usize>,
    /// Builds the plan from storage.
    pub assembly: Program,
    /// Takes it apart, last brick first, back to the slots.
    pub disassembly: Program,
}

/// Refuses a plan that cannot be built as written: the first buildability finding.
fn refuse_unbuildable(plan: &Structure) -> Result<(), RobotError> {
    match lego::buildability::check(plan).findings.first() {
        Some(finding) => Err(RobotError::NotBuildable {
            step: finding.step(),
            reason: finding.to_string(),
        }),
        None => Ok(()),
    }
}

/// Refuses a plan any of whose states would fall ([`lego::stability::first_fall`]).
fn refuse_unstable(plan: &Structure) -> Result<(), RobotError> {
    let fall = lego::stability::first_fall(plan, |_| {}).map_err(|e| RobotError::Unstable {
        step: 0,
        reason: format!("the stability analysis failed: {e}"),
    })?;
    match fall {
        Some(fall) => Err(RobotError::Unstable {
            step: fall.step,
            reason: format!(
                "step {}: the structure would fall once this brick is placed",
                fall.step
            ),
        }),
        None => Ok(()),
    }
}

/// Builds and checks both programs, or refuses the plan with the step and the reason.
pub fn build(
    plan: &Structure,
    workcell: &Workcell,
    options: &Options,
) -> Result<Programs, RobotError> {
    if !(options.speed_scale > 0.0 && options.speed_scale <= 1.0) {
        return Err(RobotError::Parse {
            source_name: "options".into(),
            reason: format!("speed scale {} is not in (0, 1]", options.speed_scale),
        });
    }
    // The cheap checks first: buildability and storage are linear in the bricks, stability is
    // not.
    refuse_unbuildable(plan)?;
    let slots = allocate(plan, workcell)?;
    refuse_unstable(plan)?;
    let mut plan = with_brick_seq(plan, workcell, &slots);
    let stored: Vec<Brick> = stored_bricks(workcell, &plan, &slots);
    let clearance_z = clearance_height(workcell, &plan, &stored);
    let limits = Limits::scaled(options.speed_scale);

    // Assembly: choose each step's press side and its waypoints.
    let start = home();
    let mut waypoints = vec![Waypoint {
        step: 1,
        stage: Stage::Home,
        q: start,
        motion: Motion::Joint,
    }];
    let mut sides = Vec::with_capacity(plan.bricks.len());
    let mut free_sides = Vec::with_capacity(plan.bricks.len());
    for i in 0..plan.bricks.len() {
        let step = i + 1;
        let target = &plan.bricks[i];
        let in_storage = present_in_storage(workcell, &stored, &slots, i);
        let slot_brick = &stored[slots[i]];
        let mut blocked = Vec::new();
        let mut unreachable = Vec::new();
        let given = target.meta.press_side;
        let candidates = given
            .into_iter()
            .chain(PREFERENCE.into_iter().filter(|s| Some(*s) != given));
        let mut free = Vec::new();
        for side in candidates {
            if let Some(b) = obstruction(target, side, &plan.bricks[..i]) {
                blocked.push(format!("side {}: the tool would hit {b}", side.code()));
            } else if let Some(b) = obstruction(slot_brick, side, in_storage.iter().copied()) {
                blocked.push(format!(
                    "side {}: in storage the tool would hit {b}",
                    side.code()
                ));
            } else {
                free.push(side);
            }
        }
        let q = waypoints.last().expect("starts at home").q;
        let from = Site {
            plate: &workcell.storage,
            brick: slot_brick,
        };
        let to = Site {
            plate: &workcell.assembly,
            brick: target,
        };
        let found = quickest(&free, given, &q, &limits, &mut unreachable, |side| {
            transfer(step, from, to, side, clearance_z, &q)
        });
        free_sides.push(free);
        let Some((side, w)) = found else {
            let slot = &workcell.slots[slots[i]].name;
            return Err(if unreachable.is_empty() {
                RobotError::Blocked {
                    step,
                    reason: format!("no press side leaves the tool room: {}", blocked.join("; ")),
                }
            } else {
                unreachable.extend(blocked);
                RobotError::Unreachable {
                    step,
                    what: format!(
                        "{target} from storage slot {slot}: {}",
                        unreachable.join("; ")
                    ),
                }
            });
        };
        sides.push(side);
        waypoints.extend(w);
    }
    let last_step = plan.bricks.len().max(1);
    waypoints.push(Waypoint {
        step: last_step,
        stage: Stage::Home,
        q: start,
        motion: Motion::Joint,
    });
    for (brick, side) in plan.bricks.iter_mut().zip(&sides) {
        brick.meta.press_side = Some(*side);
    }

    // Disassembly: the same steps in reverse, each brick back to its slot; pressing where its
    // transfer is quickest, unless that carries a brick into another (the checks say), then on
    // the assembly's sides.
    let checked = Checked {
        limits: &limits,
        workcell,
        stored: &stored,
        slots: &slots,
    };
    let assembly = checked.program(waypoints, &plan)?;
    let layout = Layout {
        plan: &plan,
        workcell,
        stored: &stored,
        slots: &slots,
        clearance_z,
    };
    // The check places the carried brick by the side each step presses, so it is given the plan
    // as the disassembly presses it.
    // A side whose motion the check refuses (the carried brick swung into a neighbour) is
    // dropped for its step and the disassembly laid out again.
    let taken_apart = |free: Option<&[Vec<PressSide>]>| {
        let mut dropped: Vec<(usize, PressSide)> = Vec::new();
        loop {
            let (back, pressed) = layout.disassembly(&sides, free, &dropped, &limits)?;
            let refused = match checked.program(back, &pressed) {
                Ok(program) => return Ok(program),
                Err(e) => e,
            };
            let RobotError::UnsafeSample { step, .. } = refused else {
                return Err(refused);
            };
            let side = pressed.bricks[step - 1].meta.press_side.expect("pressed");
            if free.is_none() || dropped.len() >= MAX_DROPPED || dropped.contains(&(step, side)) {
                return Err(refused);
            }
            dropped.push((step, side));
        }
    };
    let disassembly = match taken_apart(Some(&free_sides)) {
        Ok(program) => program,
        Err(_) => taken_apart(None)?,
    };
    Ok(Programs {
        plan,
        slots,
        assembly,
        disassembly,
    })
}

/// What the disassembly is laid out in.
struct Layout<'a> {
    plan: &'a Structure,
    workcell: &'a Workcell,
    stored: &'a [Brick],
    slots: &'a [usize],
    clearance_z: f64,
}

impl Layout<'_> {
    /// The disassembly's waypoints: the plan's steps in reverse, each brick back to its slot,
    /// pressed on the assembly's side or, given each step's free sides, on the quickest among
    /// them but those `dropped` for its step; and the plan with the sides it presses.
    fn disassembly(
        &self,
        sides: &[PressSide],
        free_sides: Option<&[Vec<PressSide>]>,
        dropped: &[(usize, PressSide)],
        limits: &Limits,
    ) -> Result<(Vec<Waypoint>, Structure), RobotError> {
        let (plan, workcell) = (self.plan, self.workcell);
        let mut pressed = plan.clone();
        let start = home();
        let mut back = vec![Waypoint {
            step: plan.bricks.len().max(1),
            stage: Stage::Home,
            q: start,
            motion: Motion::Joint,
        }];
        for i in (0..plan.bricks.len()).rev() {
            let q = back.last().expect("starts at home").q;
            let from = Site {
                plate: &workcell.assembly,
                brick: &plan.bricks[i],
            };
            let to = Site {
                plate: &workcell.storage,
                brick: &self.stored[self.slots[i]],
            };
            let others = free_sides.map_or(&[][..], |free| &free[i][..]);
            let order: Vec<PressSide> = std::iter::once(sides[i])
                .chain(others.iter().copied().filter(|&s| s != sides[i]))
                .filter(|&s| !dropped.contains(&(i + 1, s)))
                .collect();
            let mut unreachable = Vec::new();
            let found = quickest(&order, None, &q, limits, &mut unreachable, |side| {
                transfer(i + 1, from, to, side, self.clearance_z, &q)
            });
            let Some((side, w)) = found else {
                return Err(RobotError::Unreachable {
                    step: i + 1,
                    what: format!(
                        "taking {} apart: {}",
                        plan.bricks[i],
                        unreachable.join("; ")
                    ),
                });
            };
            pressed.bricks[i].meta.press_side = Some(side);
            back.extend(w);
        }
        back.push(Waypoint {
            step: 1,
            stage: Stage::Home,
            q: start,
            motion: Motion::Joint,
        });
        Ok((back, pressed))
    }
}

/// Of the `sides`, `given` where it is among them and reachable (the plan's own choice), else
/// the one whose transfer from `start` takes least time; `None` when none is reachable, with each
/// reason in `unreachable`. The moves on a brick follow their straight paths on every side, so
/// the time tells the sides apart: near the wrist singularity J4 and J6 turn far for a little
/// tool motion, and that side is slow.
fn quickest(
    sides: &[PressSide],
    given: Option<PressSide>,
    start: &Joints,
    limits: &Limits,
    unreachable: &mut Vec<String>,
    mut transfer_by: impl FnMut(PressSide) -> Result<Vec<Waypoint>, String>,
) -> Option<(PressSide, Vec<Waypoint>)> {
    let mut best: Option<(PressSide, Vec<Waypoint>, f64)> = None;
    for &side in sides {
        match transfer_by(side) {
            Ok(w) => {
                let seconds = rest_to_rest_seconds(start, &w, limits);
                if Some(side) == given {
                    return Some((side, w));
                }
                if best.as_ref().is_none_or(|(_, _, least)| seconds < *least) {
                    best = Some((side, w, seconds));
                }
            }
            Err(what) => unreachable.push(format!("side {}: {what}", side.code())),
        }
    }
    best.map(|(side, w, _)| (side, w))
}

/// The seconds the moves through `waypoints` from `start` take, stopping at each.
fn rest_to_rest_seconds(start: &Joints, waypoints: &[Waypoint], limits: &Limits) -> f64 {
    let mut from = Waypoint {
        step: 0,
        stage: Stage::Home,
        q: *start,
        motion: Motion::Joint,
    };
    let mut seconds = 0.0;
    for to in waypoints {
        seconds += segment(&from, to, limits).map_or(f64::INFINITY, |s| s.duration());
        from = to.clone();
    }
    seconds
}

/// What a program is checked against.
struct Checked<'a> {
    limits: &'a Limits,
    workcell: &'a Workcell,
    stored: &'a [Brick],
    slots: &'a [usize],
}

impl Checked<'_> {
    /// The program through `waypoints`, timed and checked against `plan` (pressed as it says),
    /// blended where the check allows: a step whose blended motion the check refuses stops at its
    /// waypoints instead.
    fn program(&self, waypoints: Vec<Waypoint>, plan: &Structure) -> Result<Program, RobotError> {
        let mut blend = blendable(&waypoints);
        loop {
            let program = timed(waypoints.clone(), &blend, self.limits, plan.bricks.len())?;
            let refused = match check(
                &program,
                self.limits,
                plan,
                self.workcell,
                self.stored,
                self.slots,
            ) {
                Ok(()) => return Ok(program),
                Err(e) => e,
            };
            let RobotError::UnsafeSample { step, .. } = refused else {
                return Err(refused);
            };
            // The step's own waypoints and the one it starts from.
            let first = waypoints.iter().position(|w| w.step == step).unwrap_or(0);
            let mut changed = false;
            for (i, b) in blend.iter_mut().enumerate() {
                if *b && (waypoints[i].step == step || i + 1 == first) {
                    *b = false;
                    changed = true;
                }
            }
            if !changed {
                return Err(refused);
            }
        }
    }
}

/// The stored bricks still in storage when step `i` (0-based) picks its brick, other than its own.
fn present_in_storage<'a>(
    workcell: &Workcell,
    stored: &'a [Brick],
    slots: &[usize],
    i: usize,
) -> Vec<&'a Brick> {
    (0..workcell.slots.len())
        .filter(|s| !slots[..=i].contains(s))
        .map(|s| &stored[s])
        .collect()
}

/// The tool tip's crossing height: [`CLEARANCE`] above the highest brick top on either plate.
fn clearance_height(workcell: &Workcell, plan: &Structure, stored: &[Brick]) -> f64 {
    let h = lego::catalogue::BRICK_HEIGHT;
    let top = |plate: &PlatePose, bricks: &mut dyn Iterator<Item = &Brick>| {
        plate.centre[2] + f64::from(bricks.map(|b| b.z).max().unwrap_or(0)) * h
    };
    top(&workcell.assembly, &mut plan.bricks.iter()).max(top(&workcell.storage, &mut stored.iter()))
        + CLEARANCE
}

#[cfg(test)]
mod tests {
    use lego::{BrickKind, Colour, Orientation, Plate};

    use super::*;
    use crate::dh::ToolFrame;
    use crate::kinematics::forward;
    use crate::storage::paper_workcell;

    /// Checks the assembly after inserting a move to step 1's press pose `drop` metres lower into
    /// step 2: before its pick (empty tool) or once it has crossed to the build plate (carrying).
    fn check_with_detour(drop: f64, carrying: bool) -> Result<(), RobotError> {
        let plan = Structure::new(
            Plate::STANDARD,
            vec![
                Brick::new(BrickKind::B2x4, Colour::Red, 20, 20, 1, Orientation::AlongX),
                Brick::new(BrickKind::B2x4, Colour::Red, 20, 30, 1, Orientation::AlongX),
            ],
        );
        let workcell = paper_workcell();
        let programs = build(&plan, &workcell, &Options::default()).unwrap();
        let mut waypoints = programs.assembly.waypoints.clone();
        let press = waypoints
            .iter()
            .rposition(|w| w.step == 1 && w.stage == Stage::Press)
            .unwrap();
        let mut pose = forward(&waypoints[press].q, ToolFrame::Tool);
        pose.translation.vector.z -= drop;
        let q = crate::ik::solve_nearest(&pose, ToolFrame::Tool, &waypoints[press].q).unwrap();
        let (at, stage) = if carrying {
            // After crossing to above step 2's target.
            let cross = waypoints
                .iter()
                .rposition(|w| w.step == 2 && w.stage == Stage::Cross);
            (cross.unwrap() + 1, Stage::Approach)
        } else {
            let first = waypoints.iter().position(|w| w.step == 2);
            (first.unwrap(), Stage::Cross)
        };
        waypoints.insert(
            at,
            Waypoint {
                step: 2,
                stage,
                q,
                motion: Motion::Joint,
            },
        );
        let blend = vec![false; waypoints.len()];
        let program = timed(waypoints, &blend, &Limits::scaled(0.5), 2).unwrap();
        let stored = stored_bricks(&workcell, &programs.plan, &programs.slots);
        check(
            &program,
            &Limits::scaled(0.5),
            &programs.plan,
            &workcell,
            &stored,
            &programs.slots,
        )
    }

    #[test]
    fn a_move_through_a_built_brick_is_refused() {
        // At step 1's press pose the tip only touches brick 1's top: fine with an empty tool, but a
        // carried brick hangs into brick 1.
        let err = check_with_detour(0.0, true).unwrap_err().to_string();
        assert!(
            err.contains("step 2") && err.contains("the carried brick enters the built"),
            "{err}"
        );
        // 3 mm lower the tool itself enters brick 1.
        let err = check_with_detour(0.003, false).unwrap_err().to_string();
        assert!(
            err.contains("the tool enters the built red 2x4 at (20, 20, 1)"),
            "{err}"
        );
    }
}
