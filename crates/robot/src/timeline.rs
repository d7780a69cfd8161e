//! A program replayed in time: at any moment, the arm's joints (from the timed trajectory), the
//! bricks on both plates and the brick in the tool (from the simulated run's picks and places,
//! [`crate::simulate::run`]).
//!
//! A picked brick moves with the tool from the press that engages it (its pick twist levers it
//! off its studs about its own bottom edge); a placed brick stays on its plate from the press
//! that sets it down.

use crate::error::RobotError;
use crate::motion::Stage;
use crate::scene::Arm;
use crate::simulate::{Event, World, run};
use crate::timed::Program;
use crate::trajectory::Cursor;
use crate::workcell::Workcell;

/// The workcell at one moment.
#[derive(Clone, Debug, PartialEq)]
pub struct Moment {
    /// Seconds from the program's start.
    pub time: f64,
    /// The arm and what it holds.
    pub arm: Arm,
    /// The bricks on both plates.
    pub world: World,
}

/// A program with its simulated picks and places.
#[derive(Clone, Debug)]
pub struct Timeline<'a> {
    program: &'a Program,
    start: World,
    events: Vec<Event>,
    /// The time each waypoint is reached, seconds.
    arrivals: Vec<f64>,
}

impl<'a> Timeline<'a> {
    /// Runs `program` from `start` in the simulated workcell; the simulation's refusal when it
    /// goes wrong.
    pub fn new(
        program: &'a Program,
        workcell: &Workcell,
        start: World,
    ) -> Result<Timeline<'a>, RobotError> {
        let events = run(&program.waypoints, workcell, &mut start.clone())?;
        let arrivals = (0..program.waypoints.len())
            .map(|i| program.arrival(i).expect("a waypoint of the program"))
            .collect();
        Ok(Timeline {
            program,
            start,
            events,
            arrivals,
        })
    }

    /// The program's duration, seconds.
    pub fn duration(&self) -> f64 {
        self.program.duration()
    }

    /// When waypoint `index` is reached, seconds.
    pub fn arrival(&self, index: usize) -> Option<f64> {
        self.arrivals.get(index).copied()
    }

    /// The picks and places in order.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// The index of the press waypoint where `step` (1-based) engages its brick to pick it
    /// (`pick`) or to place it: that of the step's first or second event.
    pub fn press(&self, step: usize, pick: bool) -> Option<usize> {
        let mut of_step = self
            .events
            .iter()
            .filter(|e| self.program.waypoints[e.press].step == step);
        let event = if pick { of_step.next() } else { of_step.nth(1) };
        event.map(|e| e.press)
    }

    /// The index of the first waypoint of `stage` after waypoint `after`.
    pub fn next(&self, after: usize, stage: Stage) -> Option<usize> {
        (after + 1..self.program.waypoints.len())
            .find(|&i| self.program.waypoints[i].stage == stage)
    }

    /// The workcell at `time` seconds from the start (clamped to the program).
    pub fn at(&self, time: f64) -> Moment {
        let time = time.clamp(0.0, self.duration());
        let waypoints = &self.program.waypoints;
        // The last waypoint reached by `time`.
        let reached = self
            .arrivals
            .partition_point(|&t| t <= time)
            .saturating_sub(1);
        let q = if self.program.segments.is_empty() {
            waypoints[reached].q
        } else {
            Cursor::new(&self.program.segments, &self.program.starts)
                .at(time)
                .positions
        };
        let (world, held) = match self.events.iter().rev().find(|e| e.press <= reached) {
            Some(e) => (e.world.clone(), e.holding),
            None => (self.start.clone(), None),
        };
        Moment {
            time,
            arm: Arm { q, held },
            world,
        }
    }
}

#[cfg(test)]
mod tests {
    use lego::{BrickKind, Colour};

    use super::*;
    use crate::dh::ToolFrame;
    use crate::kinematics::forward;
    use crate::program::{Options, build};
    use crate::storage::{paper_workcell, stored_bricks};

    #[test]
    fn a_picked_brick_leaves_storage_and_moves_with_the_tool_until_placed() {
        let plan = crate::fixtures::one_brick();
        let workcell = paper_workcell();
        let programs = build(&plan, &workcell, &Options::default()).unwrap();
        let stored = stored_bricks(&workcell, &programs.plan, &programs.slots);
        let start = World {
            built: Vec::new(),
            stored: stored.clone(),
        };
        let timeline = Timeline::new(&programs.assembly, &workcell, start).unwrap();
        let pick = timeline.press(1, true).unwrap();
        let place = timeline.press(1, false).unwrap();
        assert!(pick < place);

        let before = timeline.at(timeline.arrival(pick).unwrap() - 0.01);
        assert_eq!(before.world.stored.len(), stored.len());
        assert!(before.arm.held.is_none());

        let carrying =
            timeline.at((timeline.arrival(pick).unwrap() + timeline.arrival(place).unwrap()) / 2.0);
        let held = carrying.arm.held.expect("the brick is in the tool");
        assert_eq!((held.kind, held.colour), (BrickKind::B2x4, Colour::Red));
        assert_eq!(carrying.world.stored.len(), stored.len() - 1);
        assert!(carrying.world.built.is_empty());

        // Set down where the plan says, exactly where the held brick was at the press.
        let at_press = timeline.arrival(place).unwrap();
        let just_before = timeline.at(at_press - 1e-9);
        let frame = held.brick_frame(&forward(&just_before.arm.q, ToolFrame::Tool));
        let expected = workcell.assembly.brick_frame(&plan.bricks[0]);
        assert!((frame.translation.vector - expected.translation.vector).norm() < 5e-4);
        let after = timeline.at(at_press);
        assert!(after.arm.held.is_none());
        assert!(after.world.built[0].same_placement(&plan.bricks[0]));
        assert_eq!(timeline.at(f64::INFINITY).world.built.len(), 1);
    }
}
