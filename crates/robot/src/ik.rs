//! Closed-form inverse kinematics for the spherical wrist.
//!
//! The wrist centre follows from the goal pose and the sixth DH row; joints 1 to 3 place it
//! (two shoulder and two elbow branches, a planar two-link problem in the arm plane); joints 4 to
//! 6 orient the tool (two wrist branches, `Rz(q4) Ry(−q5) Rz(q6)`). Every branch, and every
//! 2π-shifted J4/J6 that stays within the limits, is returned.

use std::f64::consts::{PI, TAU};

use nalgebra::{IsometryMatrix3, Matrix3, Vector3};

use crate::dh::{ARM_ROWS, ToolFrame};
use crate::kinematics::{Joints, LIMITS_DEG, row_transform, within_limits};

/// Below this |sin q5| the wrist is treated as singular (J4 and J6 turn about the same axis).
const WRIST_SINGULAR: f64 = 1e-9;

/// Every joint configuration within the limits that puts `tool` at `goal` (base frame).
///
/// `hint` settles the free J4/J6 split at a wrist singularity.
pub fn solve_all(goal: &IsometryMatrix3<f64>, tool: ToolFrame, hint: &Joints) -> Vec<Joints> {
    let last = tool.last_row();
    let rotation = goal.rotation.matrix();
    let x6 = rotation.column(0).into_owned();
    let z6 = rotation.column(2).into_owned();
    // The wrist centre (origin of frames 4 and 5) in the first DH frame.
    let wrist = goal.translation.vector + last.d * z6 - last.a * x6;
    let wrist = Vector3::new(wrist.x, wrist.y, wrist.z - crate::dh::BASE_HEIGHT);

    let [r1, r2, r3, r4, _] = ARM_ROWS;
    let (a1, a2) = (r1.a, r2.a);
    let link = r3.a.hypot(r4.d);
    let gamma = r4.d.atan2(r3.a);
    let radial = wrist.x.hypot(wrist.y);
    let heading = wrist.y.atan2(wrist.x);

    let mut out = Vec::new();
    for (q1, signed_radial) in [(heading, radial), (wrap(heading + PI), -radial)] {
        let (u, v) = (signed_radial - a1, -wrist.z);
        let cos_delta = (u * u + v * v - a2 * a2 - link * link) / (2.0 * a2 * link);
        if cos_delta.abs() > 1.0 {
            continue;
        }
        let delta = cos_delta.acos();
        for delta in [delta, -delta] {
            let phi2 = v.atan2(u) - (link * delta.sin()).atan2(a2 + link * delta.cos());
            let beta = phi2 + delta + gamma;
            let q2 = wrap(phi2 - r2.theta_offset);
            let q3 = wrap(phi2 - beta - r3.theta_offset);
            let arm = [wrap(q1 - r1.theta_offset), q2, q3];
            let r03 = ARM_ROWS[..3]
                .iter()
                .zip(arm)
                .fold(Matrix3::identity(), |r, (row, q)| {
                    r * row_transform(row, q).rotation.matrix()
                });
            let r_last = *row_transform(&last, 0.0).rotation.matrix();
            let m = r03.transpose() * rotation * r_last.transpose();
            wrist_solutions(&m, arm, hint, &mut out);
        }
    }
    out.retain(|q| within_limits(q, 1e-9));
    out
}

/// The solution of [`solve_all`] nearest `current` (least sum of squared joint differences).
pub fn solve_nearest(
    goal: &IsometryMatrix3<f64>,
    tool: ToolFrame,
    current: &Joints,
) -> Option<Joints> {
    solve_all(goal, tool, current)
        .into_iter()
        .min_by(|a, b| distance2(a, current).total_cmp(&distance2(b, current)))
}

/// Sum of squared joint differences.
pub fn distance2(a: &Joints, b: &Joints) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
}

/// Adds the wrist branches for `m = Rz(q4) Ry(−q5) Rz(q6)`, with every 2π shift of J4 and J6
/// inside the limits.
fn wrist_solutions(m: &Matrix3<f64>, arm: [f64; 3], hint: &Joints, out: &mut Vec<Joints>) {
    // J3's range is wider than a turn's half on one side: take its in-range 2π shift.
    let Some(q3) = shifts(arm[2], LIMITS_DEG[2]).next() else {
        return;
    };
    let c5 = m[(2, 2)].clamp(-1.0, 1.0);
    let s5 = (1.0 - c5 * c5).sqrt();
    let mut wrists = Vec::with_capacity(2);
    if s5 < WRIST_SINGULAR {
        // q5 = 0: only q4 + q6 is fixed; keep J4 where it is.
        let sum = m[(1, 0)].atan2(m[(0, 0)]);
        wrists.push((hint[3], 0.0, sum - hint[3]));
    } else {
        let q5 = c5.acos();
        for (q5, s) in [(q5, s5), (-q5, -s5)] {
            let q4 = (-m[(1, 2)] / s).atan2(-m[(0, 2)] / s);
            let q6 = (-m[(2, 1)] / s).atan2(m[(2, 0)] / s);
            wrists.push((q4, q5, q6));
        }
    }
    for (q4, q5, q6) in wrists {
        for q4 in shifts(q4, LIMITS_DEG[3]) {
            for q6 in shifts(q6, LIMITS_DEG[5]) {
                out.push([arm[0], arm[1], q3, q4, q5, q6]);
            }
        }
    }
}

/// `angle + 2πk` for every k that lands within `(lo, hi)` degrees.
fn shifts(angle: f64, (lo, hi): (f64, f64)) -> impl Iterator<Item = f64> {
    let (lo, hi) = (lo.to_radians(), hi.to_radians());
    let base = wrap(angle);
    (-2..=2)
        .map(move |k| base + f64::from(k) * TAU)
        .filter(move |a| *a >= lo - 1e-9 && *a <= hi + 1e-9)
}

/// The angle wrapped into (−π, π].
pub(crate) fn wrap(angle: f64) -> f64 {
    let a = angle.rem_euclid(TAU);
    if a > PI { a - TAU } else { a }
}

#[cfg(test)]
mod tests {
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::kinematics::forward;

    fn random_joints(rng: &mut ChaCha8Rng) -> Joints {
        let mut q = [0.0; 6];
        for (v, (lo, hi)) in q.iter_mut().zip(LIMITS_DEG) {
            *v = rng.random_range(lo.to_radians()..hi.to_radians());
        }
        q
    }

    #[test]
    fn fk_of_every_ik_solution_reaches_random_reachable_poses() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut solved = 0;
        for _ in 0..2000 {
            let q = random_joints(&mut rng);
            for tool in [ToolFrame::Tool, ToolFrame::Assemble, ToolFrame::Disassemble] {
                let goal = forward(&q, tool);
                let all = solve_all(&goal, tool, &q);
                assert!(
                    !all.is_empty(),
                    "no solution for a pose made by FK at {q:?}"
                );
                for s in &all {
                    let got = forward(s, tool);
                    let dp = (got.translation.vector - goal.translation.vector).norm();
                    let dr = (got.rotation.matrix() - goal.rotation.matrix()).norm();
                    assert!(
                        dp < 1e-6 && dr < 1e-6,
                        "{tool:?}: {dp} m, {dr} off at {s:?}"
                    );
                }
                let nearest = solve_nearest(&goal, tool, &q).unwrap();
                assert!(
                    distance2(&nearest, &q) < 1e-12,
                    "the nearest is not the source"
                );
                solved += all.len();
            }
        }
        assert!(solved > 6000);
    }

    #[test]
    fn a_pose_beyond_the_arm_has_no_solution() {
        let far = IsometryMatrix3::translation(1.5, 0.0, 0.2);
        assert!(solve_all(&far, ToolFrame::Tool, &[0.0; 6]).is_empty());
    }
}
