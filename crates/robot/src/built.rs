//! A plan built by the robot in memory: both programs planned and checked, their files made, and
//! the written programs run in the simulated workcell — what `salfd robot --simulate` and
//! `salfd learn --robot` report and write.

use lego::{Brick, Structure};

use crate::error::RobotError;
use crate::export::{fanuc_ls, files};
use crate::program::{Options, Programs, build};
use crate::simulate::{Report, verify};
use crate::storage::stored_bricks;
use crate::workcell::Workcell;

/// The programs of a plan, their files and what running them in the simulated workcell gave.
#[derive(Debug)]
pub struct Built {
    /// Both programs, checked sample by sample.
    pub programs: Programs,
    /// The brick in every storage slot before the assembly starts.
    pub stored: Vec<Brick>,
    /// Every program file's name and contents ([`crate::export::files`]).
    pub files: Vec<(String, String)>,
    /// The simulated run of the `.LS` programs as written (their joint angles as the files
    /// round them), or why it stopped.
    pub simulation: Result<Report, RobotError>,
}

impl Built {
    /// True when the simulated assembly built the plan and the disassembly restored the storage.
    pub fn simulated_right(&self) -> bool {
        self.simulation
            .as_ref()
            .is_ok_and(|report| report.built_matches_plan && report.storage_restored)
    }
}

/// Plans and checks the assembly and disassembly of `plan` in `workcell`, makes their files and
/// runs the written `.LS` programs in the simulated workcell; refuses the plan, with the step and
/// the reason, when [`build`] does.
pub fn build_and_simulate(
    plan: &Structure,
    workcell: &Workcell,
    options: &Options,
) -> Result<Built, RobotError> {
    let programs = build(plan, workcell, options)?;
    let stored = stored_bricks(workcell, &programs.plan, &programs.slots);
    let files = files(&programs, options.speed_scale);
    let simulation = simulate_written(&files, plan, workcell, &stored);
    Ok(Built {
        programs,
        stored,
        files,
        simulation,
    })
}

/// Runs the assembly and disassembly `.LS` programs among `files` on a world that starts with
/// `stored` in storage, and compares the outcome with `plan`.
fn simulate_written(
    files: &[(String, String)],
    plan: &Structure,
    workcell: &Workcell,
    stored: &[Brick],
) -> Result<Report, RobotError> {
    let read = |name: &str| {
        let text = files
            .iter()
            .find(|(file, _)| file == name)
            .map_or("", |(_, text)| text.as_str());
        fanuc_ls::parse(text, name)
    };
    verify(
        &read("ASSEMBLY.LS")?,
        &read("DISASSEMBLY.LS")?,
        plan,
        workcell,
        stored,
    )
}

#[cfg(test)]
mod tests {
    use lego::{BrickKind, Colour, Orientation, Plate};

    use super::*;
    use crate::export::FILE_NAMES;
    use crate::storage::paper_workcell;

    fn plan(bricks: &[(u32, u32, u32)]) -> Structure {
        let brick = |&(x, y, z): &(u32, u32, u32)| {
            Brick::new(BrickKind::B2x4, Colour::Red, x, y, z, Orientation::AlongX)
        };
        Structure::new(Plate::STANDARD, bricks.iter().map(brick).collect())
    }

    #[test]
    fn a_stack_is_built_written_and_simulated_back() {
        let built = build_and_simulate(
            &plan(&[(20, 20, 1), (20, 21, 2)]),
            &paper_workcell(),
            &Options::default(),
        )
        .unwrap();
        let names: Vec<&str> = built.files.iter().map(|(name, _)| name.as_str()).collect();
        assert_eq!(names, FILE_NAMES);
        assert!(built.simulated_right(), "{:?}", built.simulation);
        assert_eq!(built.simulation.unwrap().built.len(), 2);
    }

    #[test]
    fn a_plan_that_cannot_be_built_is_refused() {
        let err = build_and_simulate(
            &plan(&[(20, 20, 2)]),
            &paper_workcell(),
            &Options::default(),
        )
        .unwrap_err();
        assert!(
            matches!(err, RobotError::NotBuildable { step: 1, .. }),
            "{err}"
        );
    }
}
