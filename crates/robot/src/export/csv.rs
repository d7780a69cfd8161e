//! The waypoints as CSV: one row per joint target with the program, the plan step, the stage and
//! the six joint angles in degrees (DH convention, J3 from the upper arm).

use crate::motion::Waypoint;

/// The CSV header.
pub const HEADER: &str = "program,index,step,stage,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg";

/// Every program's waypoints as CSV rows.
pub fn waypoints(programs: &[(&str, &[Waypoint])]) -> String {
    let mut out = String::from(HEADER);
    out.push('\n');
    for (name, waypoints) in programs {
        for (i, w) in waypoints.iter().enumerate() {
            out += &format!(
                "{name},{},{},{}",
                i + 1,
                w.step,
                w.stage.name().to_lowercase()
            );
            for q in w.q {
                out += &format!(",{:.6}", q.to_degrees());
            }
            out.push('\n');
        }
    }
    out
}
