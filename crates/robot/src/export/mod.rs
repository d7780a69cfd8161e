//! Program files for a controller: the plan with the `brick_seq` and `press_side` the robot chose
//! (task JSON), the trajectory_msgs/JointTrajectory stream as JSON, the waypoints as CSV, FANUC
//! `.LS` programs and the timing; written all together or not at all.

pub mod csv;
pub mod fanuc_ls;
pub mod joint_trajectory;

use std::path::Path;

use lego::atomic::StagedDir;

use crate::error::RobotError;
use crate::program::Programs;

/// The files [`files`] makes, by name.
pub const FILE_NAMES: [&str; 7] = [
    "plan.json",
    "assembly.json",
    "disassembly.json",
    "waypoints.csv",
    "ASSEMBLY.LS",
    "DISASSEMBLY.LS",
    "timing.json",
];

/// Every output file's name and contents.
pub fn files(programs: &Programs, speed_scale: f64) -> Vec<(String, String)> {
    let percent = (speed_scale * 100.0).round().clamp(1.0, 100.0) as u32;
    let (assembly, disassembly) = (&programs.assembly, &programs.disassembly);
    let program_step = |program: &crate::program::Program, i: usize| {
        let error = program.path_errors.get(i).copied().unwrap_or_default();
        serde_json::json!({
            "seconds": program.step_seconds.get(i).copied().unwrap_or(0.0),
            "max_path_error_mm": error.mm,
            "max_path_error_deg": error.deg,
        })
    };
    let steps: Vec<serde_json::Value> = programs
        .plan
        .bricks
        .iter()
        .enumerate()
        .map(|(i, brick)| {
            serde_json::json!({
                "step": i + 1,
                "press_side": brick.meta.press_side.map(|s| s.code()),
                "brick_seq": brick.meta.brick_seq,
                "assembly": program_step(assembly, i),
                "disassembly": program_step(disassembly, i),
            })
        })
        .collect();
    let timing = serde_json::json!({
        "speed_scale": speed_scale,
        "assembly_seconds": assembly.duration(),
        "disassembly_seconds": disassembly.duration(),
        "steps": steps,
    });
    let plan = lego::formats::write_string(
        &programs.plan,
        lego::formats::Format::TaskJson,
        &lego::formats::WriteOptions::default(),
    );
    let contents = [
        plan,
        joint_trajectory::to_json(&programs.assembly.samples),
        joint_trajectory::to_json(&programs.disassembly.samples),
        csv::waypoints(&[
            ("assembly", &programs.assembly.waypoints),
            ("disassembly", &programs.disassembly.waypoints),
        ]),
        fanuc_ls::program("ASSEMBLY", "salfd assembly", &programs.assembly, percent),
        fanuc_ls::program(
            "DISASSEMBLY",
            "salfd disassembly",
            &programs.disassembly,
            percent,
        ),
        serde_json::to_string_pretty(&timing).expect("plain JSON") + "\n",
    ];
    FILE_NAMES
        .iter()
        .map(|n| n.to_string())
        .zip(contents)
        .collect()
}

/// Writes `files` into `dir` (created if missing): all are first written to a temporary folder
/// beside it, then renamed into place, so a failure leaves no half-written output.
pub fn write_all(dir: &Path, files: &[(String, String)]) -> Result<(), RobotError> {
    // Errors name the user's paths, never the staging folder's.
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |error| RobotError::Io { path, error }
    };
    let staged = StagedDir::beside(dir).map_err(io(dir))?;
    for (file, text) in files {
        std::fs::write(staged.path().join(file), text).map_err(io(&dir.join(file)))?;
    }
    staged.commit().map_err(io(dir))
}
