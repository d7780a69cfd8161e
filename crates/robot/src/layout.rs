//! Laying out a program: per plan step the press side and the waypoints of its transfer, for the
//! assembly (storage to build plate, in the plan's order) and the disassembly (back, in reverse).
//!
//! A step presses the plan's own side where it is free and reachable; else, of the sides whose
//! tool footprint is free ([`crate::tool::obstruction`]), the one whose transfer takes least time
//! ([`quickest`]).

use lego::{Brick, PressSide, Structure};

use crate::error::RobotError;
use crate::kinematics::{Joints, home};
use crate::motion::{Motion, Move, Site, Stage, Waypoint, transfer};
use crate::tool::{PREFERENCE, obstruction};
use crate::trajectory::{Limits, Segment};
use crate::workcell::Workcell;

/// A program laid out: its waypoints, the moves between them and the plan with the side each
/// step presses.
pub(crate) struct LaidOut {
    /// The waypoints, from home to home.
    pub(crate) waypoints: Vec<Waypoint>,
    /// The moves between consecutive waypoints, timed rest to rest.
    pub(crate) segments: Vec<Segment>,
    /// The plan, each step's `press_side` as the program presses it.
    pub(crate) pressed: Structure,
}

/// What a program is laid out in.
pub(crate) struct Layout<'a> {
    /// The plan, with each step's `brick_seq` (and, for the disassembly, its `press_side`).
    pub(crate) plan: &'a Structure,
    /// The workcell.
    pub(crate) workcell: &'a Workcell,
    /// The brick of every workcell slot.
    pub(crate) stored: &'a [Brick],
    /// The slot of each plan step.
    pub(crate) slots: &'a [usize],
    /// The tool tip's crossing height (base frame), metres.
    pub(crate) clearance_z: f64,
    /// The joints' limits the moves are timed within.
    pub(crate) limits: &'a Limits,
}

impl Layout<'_> {
    /// The assembly's waypoints: each step's brick from its slot to the build plate, pressed on
    /// the plan's own side where it is free and reachable, else on the quickest free side, but
    /// never on a side `dropped` for its step; the plan pressed as chosen, and each step's free
    /// sides. The step and the reason when no side is free or reachable.
    pub(crate) fn assembly(
        &self,
        dropped: &[(usize, PressSide)],
    ) -> Result<(LaidOut, Vec<Vec<PressSide>>), RobotError> {
        let (plan, workcell) = (self.plan, self.workcell);
        let mut pressed = plan.clone();
        let mut waypoints = vec![Waypoint {
            step: 1,
            stage: Stage::Home,
            q: home(),
            motion: Motion::Joint,
        }];
        let mut segments = Vec::new();
        let mut free_sides = Vec::with_capacity(plan.bricks.len());
        for i in 0..plan.bricks.len() {
            let step = i + 1;
            let target = &plan.bricks[i];
            let slot_brick = &self.stored[self.slots[i]];
            let (free, blocked) = self.free_sides(i);
            let q = waypoints.last().expect("starts at home").q;
            let from = Site {
                plate: &workcell.storage,
                brick: slot_brick,
            };
            let to = Site {
                plate: &workcell.assembly,
                brick: target,
            };
            let allowed: Vec<PressSide> = free
                .iter()
                .copied()
                .filter(|&s| !dropped.contains(&(step, s)))
                .collect();
            let mut unreachable = Vec::new();
            let given = target.meta.press_side;
            let found = quickest(&allowed, given, &q, self.limits, &mut unreachable, |side| {
                transfer(step, from, to, side, self.clearance_z, &q)
            });
            free_sides.push(free);
            let Some((side, w, moves)) = found else {
                let slot = &workcell.slots[self.slots[i]].name;
                return Err(if unreachable.is_empty() {
                    RobotError::Blocked {
                        step,
                        reason: format!(
                            "no press side leaves the tool room: {}",
                            blocked.join("; ")
                        ),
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
            pressed.bricks[i].meta.press_side = Some(side);
            waypoints.extend(w);
            segments.extend(moves);
        }
        let last = waypoints.last().expect("starts at home").q;
        segments.push(Segment::new(last, home(), self.limits));
        waypoints.push(Waypoint {
            step: plan.bricks.len().max(1),
            stage: Stage::Home,
            q: home(),
            motion: Motion::Joint,
        });
        let laid_out = LaidOut {
            waypoints,
            segments,
            pressed,
        };
        Ok((laid_out, free_sides))
    }

    /// Step `i`'s (0-based) press sides whose tool footprint is free, on the build plate (of the
    /// bricks before it) and in storage (of the bricks still there), the plan's own first; and
    /// why each other side is blocked.
    fn free_sides(&self, i: usize) -> (Vec<PressSide>, Vec<String>) {
        let target = &self.plan.bricks[i];
        let slot_brick = &self.stored[self.slots[i]];
        let in_storage = present_in_storage(self.workcell, self.stored, self.slots, i);
        let given = target.meta.press_side;
        let candidates = given
            .into_iter()
            .chain(PREFERENCE.into_iter().filter(|s| Some(*s) != given));
        let (mut free, mut blocked) = (Vec::new(), Vec::new());
        for side in candidates {
            if let Some(b) = obstruction(target, side, &self.plan.bricks[..i]) {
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
        (free, blocked)
    }

    /// The disassembly's waypoints: the plan's steps in reverse, each brick back to its slot,
    /// pressed on the assembly's side or, given each step's free sides, on the quickest among
    /// them but those `dropped` for its step; and the plan with the sides it presses.
    pub(crate) fn disassembly(
        &self,
        sides: &[PressSide],
        free_sides: Option<&[Vec<PressSide>]>,
        dropped: &[(usize, PressSide)],
    ) -> Result<LaidOut, RobotError> {
        let (plan, workcell) = (self.plan, self.workcell);
        let mut pressed = plan.clone();
        let start = home();
        let mut back = vec![Waypoint {
            step: plan.bricks.len().max(1),
            stage: Stage::Home,
            q: start,
            motion: Motion::Joint,
        }];
        let mut segments = Vec::new();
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
            let found = quickest(&order, None, &q, self.limits, &mut unreachable, |side| {
                transfer(i + 1, from, to, side, self.clearance_z, &q)
            });
            let Some((side, w, moves)) = found else {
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
            segments.extend(moves);
        }
        let last = back.last().expect("starts at home").q;
        segments.push(Segment::new(last, start, self.limits));
        back.push(Waypoint {
            step: 1,
            stage: Stage::Home,
            q: start,
            motion: Motion::Joint,
        });
        Ok(LaidOut {
            waypoints: back,
            segments,
            pressed,
        })
    }
}

/// Of the `sides`, `given` where it is among them and reachable (the plan's own choice), else
/// the one whose transfer from `start` takes least time, with its waypoints and the moves to
/// them; `None` when none is reachable, with each reason in `unreachable`. The moves on a brick
/// follow their straight paths on every side, so the time tells the sides apart: near the wrist
/// singularity J4 and J6 turn far for a little tool motion, and that side is slow.
fn quickest(
    sides: &[PressSide],
    given: Option<PressSide>,
    start: &Joints,
    limits: &Limits,
    unreachable: &mut Vec<String>,
    mut transfer_by: impl FnMut(PressSide) -> Result<Vec<Move>, String>,
) -> Option<(PressSide, Vec<Waypoint>, Vec<Segment>)> {
    let mut best: Option<(PressSide, Vec<Waypoint>, Vec<Segment>, f64)> = None;
    for &side in sides {
        match transfer_by(side) {
            Ok(moves) => {
                let (waypoints, segments) = timed_rest_to_rest(start, moves, limits);
                if Some(side) == given {
                    return Some((side, waypoints, segments));
                }
                let seconds: f64 = segments.iter().map(Segment::duration).sum();
                if best.as_ref().is_none_or(|(.., least)| seconds < *least) {
                    best = Some((side, waypoints, segments, seconds));
                }
            }
            Err(what) => unreachable.push(format!("side {}: {what}", side.code())),
        }
    }
    best.map(|(side, waypoints, segments, _)| (side, waypoints, segments))
}

/// The waypoints of `moves` from `start`, and the move to each timed from rest to rest.
fn timed_rest_to_rest(
    start: &Joints,
    moves: Vec<Move>,
    limits: &Limits,
) -> (Vec<Waypoint>, Vec<Segment>) {
    let mut from = *start;
    moves
        .into_iter()
        .map(|Move { waypoint, path }| {
            let segment = match path {
                Some(path) => Segment::along(from, path, limits),
                None => Segment::new(from, waypoint.q, limits),
            };
            from = waypoint.q;
            (waypoint, segment)
        })
        .unzip()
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
