//! Benchmarks of the hot paths, for `salfd bench` (run them in a release build).

use std::hint::black_box;
use std::time::Instant;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::dh::ToolFrame;
use crate::ik::{solve_all, solve_nearest};
use crate::kinematics::{Joints, LIMITS_DEG, forward};

/// What [`ik`] measured.
#[derive(Clone, Debug, PartialEq)]
pub struct IkFigures {
    /// Poses solved.
    pub poses: usize,
    /// Mean time of one [`solve_nearest`] call, microseconds.
    pub mean_us: f64,
    /// The slowest of the per-batch means (batches of 1000), microseconds.
    pub worst_batch_us: f64,
    /// Mean number of solutions within the limits per pose.
    pub mean_solutions: f64,
    /// Largest distance between the goal and FK of the chosen solution, metres.
    pub max_position_error: f64,
}

/// Solves `poses` random reachable tool poses (FK of seeded random joint angles within the
/// limits) with the closed-form IK and times it.
pub fn ik(poses: usize, seed: u64) -> IkFigures {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let goals: Vec<_> = (0..poses)
        .map(|_| {
            let mut q: Joints = [0.0; 6];
            for (v, (lo, hi)) in q.iter_mut().zip(LIMITS_DEG) {
                *v = rng.random_range(lo.to_radians()..hi.to_radians());
            }
            let mut near = q;
            near[0] += 0.05;
            (forward(&q, ToolFrame::Tool), near)
        })
        .collect();
    let mut batch_means = Vec::new();
    let start = Instant::now();
    for batch in goals.chunks(1000) {
        let t = Instant::now();
        for (goal, near) in batch {
            black_box(solve_nearest(black_box(goal), ToolFrame::Tool, near));
        }
        batch_means.push(t.elapsed().as_secs_f64() * 1e6 / batch.len() as f64);
    }
    let mean_us = start.elapsed().as_secs_f64() * 1e6 / poses.max(1) as f64;
    let mut solutions = 0;
    let mut max_position_error: f64 = 0.0;
    for (goal, near) in &goals {
        solutions += solve_all(goal, ToolFrame::Tool, near).len();
        if let Some(q) = solve_nearest(goal, ToolFrame::Tool, near) {
            let got = forward(&q, ToolFrame::Tool).translation.vector;
            max_position_error = max_position_error.max((got - goal.translation.vector).norm());
        }
    }
    IkFigures {
        poses,
        mean_us,
        worst_batch_us: batch_means.iter().cloned().fold(0.0, f64::max),
        mean_solutions: solutions as f64 / poses.max(1) as f64,
        max_position_error,
    }
}
