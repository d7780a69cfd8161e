//! One component's force problem as a linear programme, solved with Clarabel.
//!
//! Unknowns (forces in units of the knob capacity T, lengths in stud pitches):
//! - `t`, the peak utilisation, and `s_b ≥ 0` per brick, its own utilisation;
//! - `u_k` per contact point of every stud joint, the vertical force there: positive is pull
//!   (the joint holds the upper brick down and the lower one up), negative is push;
//! - `(f_x, f_y)` per pair of bodies joined by studs, the horizontal force the knobs carry
//!   between them, free in sign and size, acting at their interface;
//! - `p_bottom, p_top ≥ 0` per side contact, pushes at the bottom and top edges of the shared face.
//!
//! Constraints: per brick, the three forces and the two tilting torques (about x and y through
//! its centre) balance its weight; `u_k ≤ s_b` for the brick `b` the point is scored on;
//! `s_b ≤ t`. Objective: `t + ε/n · Σ s_b` — the smallest peak first, then the least total
//! utilisation, so that bricks off the critical path get their own (lower) score. The peak found
//! is within a factor `1 + ε` of the true min–max.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};

use super::model::{BRICK_HEIGHT_PITCHES, Contacts, Support, contact_points, footprint_centre};
use super::{KNOB_CAPACITY_N, STANDARD_GRAVITY};
use crate::Brick;

/// Weight of the total utilisation against the peak in the objective.
const TOTAL_WEIGHT: f64 = 1e-4;

/// Equations per brick: forces along x, y, z and torques about x and y.
const EQUATIONS: usize = 5;

/// The solved force distribution of one component.
#[derive(Clone, Debug)]
pub(crate) struct ComponentSolution {
    /// The least achievable peak utilisation over the component's contact points.
    pub peak: f64,
    /// Per member brick, in member order, its utilisation (≥ 0, may exceed 1).
    pub scores: Vec<f64>,
}

/// Why a component's programme has no answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct SolveFailure(pub SolverStatus);

/// A sparse system being assembled row by row: `A x (=|≤) b`.
#[derive(Default)]
struct Rows {
    row: Vec<usize>,
    col: Vec<usize>,
    value: Vec<f64>,
    rhs: Vec<f64>,
}

impl Rows {
    fn entry(&mut self, row: usize, col: usize, value: f64) {
        if value != 0.0 {
            self.row.push(row);
            self.col.push(col);
            self.value.push(value);
        }
    }

    /// Adds the row `Σ value·x[col] ≤ rhs` (or `= rhs` within the equality block).
    fn push(&mut self, terms: &[(usize, f64)], rhs: f64) {
        let row = self.rhs.len();
        for &(col, value) in terms {
            self.entry(row, col, value);
        }
        self.rhs.push(rhs);
    }
}

/// Solves the force problem of `members` (sorted indices into `bricks`), given their `contacts`
/// (those whose bodies are all members or the plate).
pub(crate) fn solve(
    bricks: &[Brick],
    members: &[usize],
    contacts: &Contacts,
) -> Result<ComponentSolution, SolveFailure> {
    let local = |global: usize| {
        members
            .binary_search(&global)
            .expect("contacts join members only")
    };
    let n = members.len();
    let centres: Vec<[f64; 2]> = members
        .iter()
        .map(|&g| footprint_centre(&bricks[g]))
        .collect();
    let mut has_bottom = vec![false; n];
    for joint in &contacts.studs {
        has_bottom[local(joint.upper)] = true;
    }

    // Unknown columns: t, s_b, then appended as the contacts are visited.
    let peak_col = 0;
    let score_col = |b: usize| 1 + b;
    let mut columns = 1 + n;
    let mut equalities = Rows {
        rhs: vec![0.0; EQUATIONS * n],
        ..Rows::default()
    };
    for (b, &g) in members.iter().enumerate() {
        equalities.rhs[EQUATIONS * b + 2] =
            bricks[g].kind.mass_kg() * STANDARD_GRAVITY / KNOB_CAPACITY_N;
    }
    let mut bounds = Rows::default();
    let half_height = BRICK_HEIGHT_PITCHES / 2.0;
    let (fx, fy, fz, tx, ty) = (0, 1, 2, 3, 4);
    let eq = |b: usize, which: usize| EQUATIONS * b + which;

    // Vertical forces at the contact points of every stud joint.
    let mut interfaces: Vec<(usize, Support)> = Vec::new();
    for joint in &contacts.studs {
        let upper = local(joint.upper);
        let lower = match joint.lower {
            Support::Plate => None,
            Support::Brick(g) => Some(local(g)),
        };
        if interfaces.last() != Some(&(upper, joint.lower)) {
            interfaces.push((upper, joint.lower));
        }
        for [px, py] in contact_points(&bricks[joint.upper], joint.cell) {
            let u = columns;
            columns += 1;
            let [cx, cy] = centres[upper];
            equalities.entry(eq(upper, fz), u, -1.0);
            equalities.entry(eq(upper, tx), u, -(py - cy));
            equalities.entry(eq(upper, ty), u, px - cx);
            bounds.push(&[(u, 1.0), (score_col(upper), -1.0)], 0.0);
            if let Some(lower) = lower {
                let [cx, cy] = centres[lower];
                equalities.entry(eq(lower, fz), u, 1.0);
                equalities.entry(eq(lower, tx), u, py - cy);
                equalities.entry(eq(lower, ty), u, -(px - cx));
                if !has_bottom[lower] {
                    bounds.push(&[(u, 1.0), (score_col(lower), -1.0)], 0.0);
                }
            }
        }
    }
    interfaces.sort_unstable_by_key(|&(upper, lower)| (upper, lower_key(lower)));
    interfaces.dedup();

    // Horizontal knob forces between joined bodies, acting at their interface: on the upper
    // brick at its bottom (z = −h/2), the reaction on the lower brick at its top (z = +h/2).
    for &(upper, lower) in &interfaces {
        let (sx, sy) = (columns, columns + 1);
        columns += 2;
        equalities.entry(eq(upper, fx), sx, 1.0);
        equalities.entry(eq(upper, fy), sy, 1.0);
        equalities.entry(eq(upper, ty), sx, -half_height);
        equalities.entry(eq(upper, tx), sy, half_height);
        if let Support::Brick(g) = lower {
            let lower = local(g);
            equalities.entry(eq(lower, fx), sx, -1.0);
            equalities.entry(eq(lower, fy), sy, -1.0);
            equalities.entry(eq(lower, ty), sx, -half_height);
            equalities.entry(eq(lower, tx), sy, half_height);
        }
    }

    // Side pushes at the bottom and top edges of each shared face, on `high` along +axis.
    for side in &contacts.sides {
        let (low, high) = (local(side.low), local(side.high));
        for z in [-half_height, half_height] {
            let p = columns;
            columns += 1;
            bounds.push(&[(p, -1.0)], 0.0);
            match side.axis {
                super::model::Axis::X => {
                    equalities.entry(eq(high, fx), p, 1.0);
                    equalities.entry(eq(high, ty), p, z);
                    equalities.entry(eq(low, fx), p, -1.0);
                    equalities.entry(eq(low, ty), p, -z);
                }
                super::model::Axis::Y => {
                    equalities.entry(eq(high, fy), p, 1.0);
                    equalities.entry(eq(high, tx), p, -z);
                    equalities.entry(eq(low, fy), p, -1.0);
                    equalities.entry(eq(low, tx), p, z);
                }
            }
        }
    }

    for b in 0..n {
        bounds.push(&[(score_col(b), 1.0), (peak_col, -1.0)], 0.0);
        bounds.push(&[(score_col(b), -1.0)], 0.0);
    }

    // Stack the equalities over the bounds.
    let offset = equalities.rhs.len();
    let rows = offset + bounds.rhs.len();
    let mut row = equalities.row;
    row.extend(bounds.row.iter().map(|r| r + offset));
    let mut col = equalities.col;
    col.extend(bounds.col);
    let mut value = equalities.value;
    value.extend(bounds.value);
    let mut rhs = equalities.rhs;
    rhs.extend(bounds.rhs);

    let a = CscMatrix::new_from_triplets(rows, columns, row, col, value);
    let p = CscMatrix::zeros((columns, columns));
    let mut q = vec![0.0; columns];
    q[peak_col] = 1.0;
    for b in 0..n {
        q[score_col(b)] = TOTAL_WEIGHT / n as f64;
    }
    let cones = [ZeroConeT(offset), NonnegativeConeT(rows - offset)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .expect("valid solver settings");
    let mut solver = DefaultSolver::new(&p, &q, &a, &rhs, &cones, settings)
        .expect("the programme's dimensions agree");
    solver.solve();
    let solution = &solver.solution;
    match solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(ComponentSolution {
            peak: solution.x[peak_col],
            scores: (0..n).map(|b| solution.x[score_col(b)].max(0.0)).collect(),
        }),
        status => Err(SolveFailure(status)),
    }
}

/// An ordering key for the body under a joint: the plate first.
fn lower_key(lower: Support) -> usize {
    match lower {
        Support::Plate => 0,
        Support::Brick(g) => g + 1,
    }
}
