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
    let timing = serde_json::json!({
        "speed_scale": speed_scale,
        "assembly_seconds": programs.assembly.duration(),
        "disassembly_seconds": programs.disassembly.duration(),
        "assembly_seconds_per_step": programs.assembly.step_seconds,
        "disassembly_seconds_per_step": programs.disassembly.step_seconds,
        "assembly_max_path_error_mm_per_step": programs.assembly.path_errors.iter()
            .map(|e| e.mm).collect::<Vec<_>>(),
        "assembly_max_path_error_deg_per_step": programs.assembly.path_errors.iter()
            .map(|e| e.deg).collect::<Vec<_>>(),
        "disassembly_max_path_error_mm_per_step": programs.disassembly.path_errors.iter()
            .map(|e| e.mm).collect::<Vec<_>>(),
        "disassembly_max_path_error_deg_per_step": programs.disassembly.path_errors.iter()
            .map(|e| e.deg).collect::<Vec<_>>(),
        "press_side_per_step": programs.plan.bricks.iter()
            .map(|b| b.meta.press_side.map(|s| s.code())).collect::<Vec<_>>(),
        "brick_seq_per_step": programs.plan.bricks.iter()
            .map(|b| b.meta.brick_seq).collect::<Vec<_>>(),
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
        fanuc_ls::program(
            "ASSEMBLY",
            "salfd assembly",
            &programs.assembly.waypoints,
            percent,
        ),
        fanuc_ls::program(
            "DISASSEMBLY",
            "salfd disassembly",
            &programs.disassembly.waypoints,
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
