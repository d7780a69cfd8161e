//! The programs' figures over many plans, for `salfd bench robot`: seconds a brick, the slowest
//! step, how far the stream strays from its path on a brick, where the time goes, and which plans
//! are refused and why.

use std::collections::BTreeMap;

use lego::Structure;

use crate::program::{Options, Program};
use crate::storage::stock;
use crate::workcell::Workcell;
use crate::{Built, build_and_simulate};

/// One plan's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanFigures {
    /// The plan's name.
    pub name: String,
    /// Bricks in the plan.
    pub bricks: usize,
    /// Mean seconds a brick, assembly.
    pub assembly_per_brick: f64,
    /// Mean seconds a brick, disassembly.
    pub disassembly_per_brick: f64,
    /// The slowest step of either program, seconds.
    pub slowest_step: f64,
    /// The largest path error on a brick of either program, millimetres and degrees.
    pub path_error: (f64, f64),
    /// True when the written programs simulate to the plan and back to storage.
    pub simulated_right: bool,
}

/// What [`programs`] measured.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProgramsFigures {
    /// The plans built, in order.
    pub built: Vec<PlanFigures>,
    /// The plans refused, with the refusal.
    pub refused: Vec<(String, String)>,
    /// Seconds spent per stage over both programs of every built plan.
    pub stage_seconds: BTreeMap<&'static str, f64>,
}

impl ProgramsFigures {
    /// Adds `other`'s plans and seconds to these.
    pub fn merge(&mut self, other: ProgramsFigures) {
        self.built.extend(other.built);
        self.refused.extend(other.refused);
        for (stage, seconds) in other.stage_seconds {
            *self.stage_seconds.entry(stage).or_insert(0.0) += seconds;
        }
    }

    /// Mean seconds a brick over every built plan's bricks: (assembly, disassembly).
    pub fn per_brick(&self) -> (f64, f64) {
        let bricks: usize = self.built.iter().map(|p| p.bricks).sum();
        let sum = |f: fn(&PlanFigures) -> f64| {
            self.built
                .iter()
                .map(|p| f(p) * p.bricks as f64)
                .sum::<f64>()
                / bricks.max(1) as f64
        };
        (
            sum(|p| p.assembly_per_brick),
            sum(|p| p.disassembly_per_brick),
        )
    }
}

/// Builds and simulates every plan in a workcell of `base`'s plates stocked for it, at `options`.
pub fn programs(
    plans: &[(String, Structure)],
    base: &Workcell,
    options: &Options,
) -> ProgramsFigures {
    let mut figures = ProgramsFigures::default();
    for (name, plan) in plans {
        let Some(workcell) = stock(plan, base) else {
            figures
                .refused
                .push((name.clone(), "the storage cannot hold its bricks".into()));
            continue;
        };
        match build_and_simulate(plan, &workcell, options) {
            Ok(built) => {
                add_stage_seconds(&mut figures.stage_seconds, &built.programs.assembly);
                add_stage_seconds(&mut figures.stage_seconds, &built.programs.disassembly);
                figures.built.push(plan_figures(name, plan, &built));
            }
            Err(e) => figures.refused.push((name.clone(), e.to_string())),
        }
    }
    figures
}

fn plan_figures(name: &str, plan: &Structure, built: &Built) -> PlanFigures {
    let (assembly, disassembly) = (&built.programs.assembly, &built.programs.disassembly);
    let bricks = plan.bricks.len().max(1) as f64;
    let slowest = |p: &Program| p.step_seconds.iter().copied().fold(0.0, f64::max);
    let path = |p: &Program| {
        p.path_errors.iter().fold((0.0f64, 0.0f64), |(mm, deg), e| {
            (mm.max(e.mm), deg.max(e.deg))
        })
    };
    let (a, d) = (path(assembly), path(disassembly));
    PlanFigures {
        name: name.to_string(),
        bricks: plan.bricks.len(),
        assembly_per_brick: assembly.duration() / bricks,
        disassembly_per_brick: disassembly.duration() / bricks,
        slowest_step: slowest(assembly).max(slowest(disassembly)),
        path_error: (a.0.max(d.0), a.1.max(d.1)),
        simulated_right: built.simulated_right(),
    }
}

/// Adds the time from reaching each waypoint to reaching the next to the next one's stage.
fn add_stage_seconds(totals: &mut BTreeMap<&'static str, f64>, program: &Program) {
    let mut reached = 0.0;
    for (i, target) in program.waypoints.iter().enumerate().skip(1) {
        let arrival = program.arrival(i).expect("a waypoint of the program");
        *totals.entry(target.stage.name()).or_insert(0.0) += arrival - reached;
        reached = arrival;
    }
}
