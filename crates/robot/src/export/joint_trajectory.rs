//! The 125 Hz stream in the fields of ROS's trajectory_msgs/JointTrajectory: `joint_names`, and
//! `points` with `positions` (rad), `velocities` (rad/s), `accelerations` (rad/s²) and
//! `time_from_start` as `{secs, nsecs}`. Joint angles are the DH joint variables (J3 measured
//! from the upper arm, as ROS-Industrial's FANUC models have it).

use serde_json::{Value, json};

use crate::trajectory::Sample;

/// The joint names of ROS-Industrial's FANUC models.
pub const JOINT_NAMES: [&str; 6] = [
    "joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6",
];

/// The samples as JointTrajectory JSON.
pub fn to_json(samples: &[Sample]) -> String {
    let points: Vec<Value> = samples
        .iter()
        .map(|s| {
            let secs = s.time.floor();
            let nsecs = ((s.time - secs) * 1e9).round().min(999_999_999.0);
            json!({
                "positions": s.positions,
                "velocities": s.velocities,
                "accelerations": s.accelerations,
                "time_from_start": { "secs": secs as u64, "nsecs": nsecs as u64 },
            })
        })
        .collect();
    let mut text = serde_json::to_string(&json!({
        "joint_names": JOINT_NAMES,
        "points": points,
    }))
    .expect("plain JSON");
    text.push('\n');
    text
}
