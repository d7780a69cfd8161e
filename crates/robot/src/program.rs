//! The assembly and disassembly programs of a plan: storage allocation, press sides, waypoints,
//! timed trajectories, each checked sample by sample ([`crate::check`]).

use lego::{Brick, PressSide, Structure};

use crate::check::check;
use crate::error::RobotError;
use crate::layout::{LaidOut, Layout};
use crate::motion::Waypoint;
use crate::storage::{allocate, stored_bricks, with_brick_seq};
use crate::timed::{blendable, timed};
use crate::trajectory::{Limits, Segment};
use crate::workcell::{PlatePose, Workcell};

pub use crate::timed::Program;

/// How many press sides a program may drop, one step at a time, for motions the check refuses.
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
    let plan = with_brick_seq(plan, workcell, &slots);
    let stored: Vec<Brick> = stored_bricks(workcell, &plan, &slots);
    let clearance_z = clearance_height(workcell, &plan, &stored);
    let limits = Limits::scaled(options.speed_scale);

    let checked = Checked {
        limits: &limits,
        workcell,
        stored: &stored,
        slots: &slots,
    };

    // Assembly: each step's press side and its waypoints.
    let assembling = Layout {
        plan: &plan,
        workcell,
        stored: &stored,
        slots: &slots,
        clearance_z,
        limits: &limits,
    };
    let mut free_sides = Vec::new();
    let (assembly, pressed) = checked.with_drops(true, |dropped| {
        let (laid_out, free) = assembling.assembly(dropped)?;
        free_sides = free;
        Ok(laid_out)
    })?;

    // Disassembly: the same steps in reverse, each brick back to its slot, pressing where its
    // transfer is quickest among the sides free in assembly; failing that, on the assembly's
    // sides. The check places the carried brick by the side each step presses, so it is given
    // the plan as the disassembly presses it.
    let sides: Vec<PressSide> = pressed
        .bricks
        .iter()
        .map(|b| b.meta.press_side.expect("pressed"))
        .collect();
    let layout = Layout {
        plan: &pressed,
        ..assembling
    };
    let taken_apart = |free: Option<&[Vec<PressSide>]>| {
        checked.with_drops(free.is_some(), |dropped| {
            layout.disassembly(&sides, free, dropped)
        })
    };
    let disassembly = match taken_apart(Some(&free_sides)) {
        Ok((program, _)) => program,
        Err(_) => taken_apart(None)?.0,
    };
    Ok(Programs {
        plan: pressed,
        slots,
        assembly,
        disassembly,
    })
}

/// What a program is checked against.
struct Checked<'a> {
    limits: &'a Limits,
    workcell: &'a Workcell,
    stored: &'a [Brick],
    slots: &'a [usize],
}

impl Checked<'_> {
    /// The program `lay_out` gives (its waypoints and the plan as it presses), checked: where
    /// `may_drop`, a press side whose motion the check refuses (a carried or levered brick swung
    /// into a neighbour) is dropped for its step and the program laid out again, up to
    /// [`MAX_DROPPED`] times.
    fn with_drops(
        &self,
        may_drop: bool,
        mut lay_out: impl FnMut(&[(usize, PressSide)]) -> Result<LaidOut, RobotError>,
    ) -> Result<(Program, Structure), RobotError> {
        let mut dropped: Vec<(usize, PressSide)> = Vec::new();
        loop {
            let LaidOut {
                waypoints,
                segments,
                pressed,
            } = lay_out(&dropped)?;
            let refused = match self.program(waypoints, segments, &pressed) {
                Ok(program) => return Ok((program, pressed)),
                Err(e) => e,
            };
            let RobotError::UnsafeSample { step, .. } = refused else {
                return Err(refused);
            };
            let side = pressed.bricks[step - 1].meta.press_side.expect("pressed");
            if !may_drop || dropped.len() >= MAX_DROPPED || dropped.contains(&(step, side)) {
                return Err(refused);
            }
            dropped.push((step, side));
        }
    }

    /// The program through `waypoints`, timed and checked against `plan` (pressed as it says),
    /// blended where the check allows: a step whose blended motion the check refuses stops at its
    /// waypoints instead.
    fn program(
        &self,
        waypoints: Vec<Waypoint>,
        segments: Vec<Segment>,
        plan: &Structure,
    ) -> Result<Program, RobotError> {
        let mut blend = blendable(&waypoints);
        loop {
            let program = timed(
                waypoints.clone(),
                segments.clone(),
                &blend,
                self.limits,
                plan.bricks.len(),
            );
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
    use crate::motion::{Motion, Stage};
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
        let limits = Limits::scaled(0.5);
        let segments = waypoints
            .windows(2)
            .map(|w| Segment::new(w[0].q, w[1].q, &limits))
            .collect();
        let program = timed(waypoints, segments, &blend, &limits, 2);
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
