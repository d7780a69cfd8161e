//! Forward kinematics and the joint limits of the LR Mate 200iD/7L.
//!
//! Joint angles are the DH joint variables in radians (the angle added to each row's θ offset).
//! FANUC's controller measures J3 from the horizontal, so its J3 is `q3 − q2` (see
//! [`to_controller_degrees`]); the authors' home pose is written that way.

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3};

use crate::dh::{BASE_HEIGHT, DhRow, ToolFrame};

/// Six joint angles, radians, DH convention.
pub type Joints = [f64; 6];

/// Joint limits in degrees, from the robot's data sheet (J1 to J6).
pub const LIMITS_DEG: [(f64, f64); 6] = [
    (-170.0, 170.0),
    (-100.0, 145.0),
    (-70.0, 213.0),
    (-190.0, 190.0),
    (-125.0, 125.0),
    (-360.0, 360.0),
];

/// Maximum joint speeds in degrees per second (J1 to J6).
pub const MAX_SPEED_DEG: [f64; 6] = [370.0, 310.0, 410.0, 550.0, 545.0, 1000.0];

/// The authors' home pose (their `home_q`, degrees, DH convention).
pub const HOME_DEG: [f64; 6] = [0.445, 27.224, -44.181 + 27.224, 2.789, -49.112, -4.930];

/// The home pose in radians.
pub fn home() -> Joints {
    HOME_DEG.map(f64::to_radians)
}

/// True when every joint is within its limit (with `slack` radians of tolerance).
pub fn within_limits(q: &Joints, slack: f64) -> bool {
    q.iter()
        .zip(LIMITS_DEG)
        .all(|(v, (lo, hi))| *v >= lo.to_radians() - slack && *v <= hi.to_radians() + slack)
}

/// The first joint outside its limit, as `(joint index 0..6, angle in degrees)`.
pub fn limit_violation(q: &Joints) -> Option<(usize, f64)> {
    q.iter()
        .zip(LIMITS_DEG)
        .enumerate()
        .find_map(|(i, (v, (lo, hi)))| {
            let deg = v.to_degrees();
            (deg < lo - 1e-9 || deg > hi + 1e-9).then_some((i, deg))
        })
}

/// The joint angles as FANUC's controller shows them, degrees (J3 measured from the horizontal).
pub fn to_controller_degrees(q: &Joints) -> [f64; 6] {
    let mut deg = q.map(f64::to_degrees);
    deg[2] -= deg[1];
    deg
}

/// The angle between two rotations, radians: from ‖Ra − Rb‖_F = 2√2·sin(θ/2), which stays
/// accurate near zero where the acos of the trace does not.
pub fn angle_between(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    let chord = (a.matrix() - b.matrix()).norm() / (2.0 * std::f64::consts::SQRT_2);
    2.0 * chord.min(1.0).asin()
}

/// The homogeneous transform of one DH row at joint angle `q`.
pub fn row_transform(row: &DhRow, q: f64) -> IsometryMatrix3<f64> {
    let (st, ct) = (row.theta_offset + q).sin_cos();
    let (sa, ca) = row.alpha.sin_cos();
    let rotation = Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca);
    IsometryMatrix3::from_parts(
        Translation3::new(row.a * ct, row.a * st, row.d),
        Rotation3::from_matrix_unchecked(rotation),
    )
}

/// The robot's first DH frame in its mounting (base) frame.
pub fn base_transform() -> IsometryMatrix3<f64> {
    IsometryMatrix3::from_parts(
        Translation3::new(0.0, 0.0, BASE_HEIGHT),
        Rotation3::identity(),
    )
}

/// The pose of `tool` in the robot base frame at joint angles `q`.
pub fn forward(q: &Joints, tool: ToolFrame) -> IsometryMatrix3<f64> {
    tool.table()
        .iter()
        .zip(q)
        .fold(base_transform(), |t, (row, qi)| t * row_transform(row, *qi))
}

/// The origins of the base, each joint frame and the tool, in the base frame: the arm drawn as
/// links (eight points).
pub fn link_points(q: &Joints, tool: ToolFrame) -> [Vector3<f64>; 8] {
    let mut points = [Vector3::zeros(); 8];
    let mut t = base_transform();
    points[1] = t.translation.vector;
    for (i, (row, qi)) in tool.table().iter().zip(q).enumerate() {
        t *= row_transform(row, *qi);
        points[i + 2] = t.translation.vector;
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At q = 0 the DH table puts the upper arm straight up (0.33 + 0.44 + 0.035 = 0.805 m) and
    /// the forearm forward (0.05 + 0.42 = 0.47 m); the tool row then adds its length along the
    /// forearm: frame 5's z axis points back (−x), and α6 = π turns the tool's z to +x.
    #[test]
    fn fk_at_the_zero_pose_matches_the_hand_computation() {
        let q = [0.0; 6];
        let expect = |tool: ToolFrame, p: [f64; 3]| {
            let t = forward(&q, tool);
            let got = t.translation.vector;
            assert!((got - Vector3::from(p)).norm() < 1e-12, "{tool:?}: {got:?}");
            let r = Matrix3::new(0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 1.0, 0.0, 0.0);
            assert!((t.rotation.matrix() - r).norm() < 1e-12, "{tool:?}");
        };
        expect(ToolFrame::Flange, [0.47 + 0.08, 0.0, 0.805]);
        expect(ToolFrame::Tool, [0.47 + 0.1942, 0.0, 0.805]);
        expect(ToolFrame::Disassemble, [0.47 + 0.2038, 0.0, 0.805]);
        // The assembly pivot sits 7.8 mm along the tool's x axis, which points up here.
        expect(ToolFrame::Assemble, [0.47 + 0.1942, 0.0, 0.805 + 0.0078]);
        let points = link_points(&q, ToolFrame::Tool);
        assert!(
            (points[3] - Vector3::new(0.05, 0.0, 0.77)).norm() < 1e-12,
            "the elbow"
        );
    }

    #[test]
    fn the_home_pose_is_within_the_limits_and_above_the_build_plate() {
        let q = home();
        assert!(within_limits(&q, 0.0));
        let tip = forward(&q, ToolFrame::Tool).translation.vector;
        assert!(tip.z > 0.2 && (tip.x - 0.5395).abs() < 0.05, "{tip:?}");
        assert_eq!(to_controller_degrees(&q)[2], -44.181 + 27.224 - 27.224);
    }
}
