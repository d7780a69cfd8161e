//! One component's force problem as a linear programme, solved with Clarabel.
//!
//! Unknowns (forces in units of the knob capacity T, lengths in stud pitches):
//! - `s_b ≥ 0` per brick, its utilisation: the most any contact point it is scored on pulls;
//! - per stud joint, the forces `u_k = σ − w_k`, `w_k ≥ 0`, at its contact points (pull
//!   positive, push negative), under the pull bound `σ`: the upper brick's `s_b`, or a bound of
//!   its own under the `s_b` of both bricks where the lower one hangs from the joint. Only the
//!   joint's total force and its moments enter the equilibrium, and the `w_k` of points inside
//!   the convex hull of the joint's contact points add nothing the hull's corners cannot, so
//!   only the corners get a column;
//! - `(f_x, f_y)` per joint, the horizontal force the knobs carry, free, at the interface;
//! - `p_bottom, p_top ≥ 0` per side contact, pushes at the bottom and top edges of the shared face.
//!
//! Constraints: per brick, the three forces and the two tilting torques (about x and y through
//! its centre) balance its weight.
//!
//! Two programmes share these constraints:
//! 1. **within capacity**: `s_b ≤ 1`, minimise `Σ s_b` (StableLego's objective, the least total
//!    pull). A solution is a force distribution within capacity: the state stands, and its `s_b`
//!    are the scores.
//! 2. **least peak**, only when (1) is infeasible (or undecided): `s_b ≤ t`, minimise
//!    `t + ε·mean(s_b)`. The peak `t` found is within a factor `1 + ε` of the least achievable
//!    (above 1: the state falls), and the small second term gives bricks off the critical path
//!    their own score.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};

use super::model::{
    Axis, BRICK_HEIGHT_PITCHES, Contacts, Support, convex_hull, footprint_centre, joint_points,
};
use super::physics::{KNOB_CAPACITY_N, STANDARD_GRAVITY};
use crate::Brick;

/// Weight of the mean utilisation against the peak in the least-peak objective.
const SCORE_WEIGHT: f64 = 1e-4;

/// Equations per brick: forces along x, y, z and torques about x and y.
const EQUATIONS: usize = 5;

/// The solved force distribution of one component.
#[derive(Clone, Debug)]
pub(crate) struct ComponentSolution {
    /// The largest utilisation in the distribution found: within capacity, the largest score;
    /// otherwise the least achievable peak (above 1).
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

/// The force problem of one component, assembled once for either programme.
struct ForceSystem {
    /// Bricks in the component.
    bricks: usize,
    /// Per brick, the most its utilisation may be in the within-capacity programme.
    capacity: Vec<f64>,
    /// Unknowns other than the peak.
    columns: usize,
    /// Equilibrium rows (equalities).
    equalities: Rows,
    /// Sign and joint bounds (`≤` rows).
    bounds: Rows,
}

/// Which programme to solve.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Objective {
    /// Every brick within capacity, least total utilisation.
    WithinCapacity,
    /// The least peak utilisation, whatever it is.
    LeastPeak,
}

/// Solves the force problem of `members` (sorted indices into `bricks`), given their `contacts`
/// (those whose bodies are all members or the plate).
pub(crate) fn solve(
    bricks: &[Brick],
    members: &[usize],
    contacts: &Contacts,
) -> Result<ComponentSolution, SolveFailure> {
    let system = ForceSystem::new(bricks, members, contacts);
    // Infeasible within capacity — or undecided, as can happen right at the capacity — is
    // settled by the least-peak programme, which always has a solution.
    system
        .solve(Objective::WithinCapacity)
        .or_else(|_| system.solve(Objective::LeastPeak))
}

/// Loads on a brick from outside its component's programme, in units of the knob capacity and
/// stud pitches: the downward force and its torques about x and y through the brick's centre,
/// as they enter the equilibrium rows (`Σ F·(y − c_y)` and `−Σ F·(x − c_x)`).
pub(crate) type OuterLoad = [f64; 3];

/// The distribution to add to that of a standing state so that it also balances `loads` (per
/// member, in place of the members' weights): the least total utilisation within what each
/// member has left of its capacity (`slack`, per member). The added utilisations, per member; a
/// failure when no such distribution exists (the state may still stand with the whole
/// distribution solved anew).
///
/// Adding pushes at contact points and raising a brick's pull bound by `δs` keeps every contact
/// point of the earlier distribution within its bound, so the sum is a distribution within
/// capacity when each `δs ≤ slack`. `contacts` must hold every joint under each member (the
/// members are closed downward).
pub(crate) fn solve_increment(
    bricks: &[Brick],
    members: &[usize],
    contacts: &Contacts,
    loads: &[OuterLoad],
    slack: &[f64],
) -> Result<Vec<f64>, SolveFailure> {
    let mut system = ForceSystem::new(bricks, members, contacts);
    for (b, load) in loads.iter().enumerate() {
        system.equalities.rhs[EQUATIONS * b + 2..EQUATIONS * b + 5].copy_from_slice(load);
    }
    system.capacity = slack.to_vec();
    system
        .solve(Objective::WithinCapacity)
        .map(|solution| solution.scores)
}

/// The column of brick `b`'s utilisation `s_b`.
const fn score_col(b: usize) -> usize {
    b
}

impl ForceSystem {
    fn new(bricks: &[Brick], members: &[usize], contacts: &Contacts) -> Self {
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
        for joint in &contacts.joints {
            has_bottom[local(joint.upper)] = true;
        }
        let mut columns = n;
        let mut equalities = Rows {
            rhs: vec![0.0; EQUATIONS * n],
            ..Rows::default()
        };
        for (b, &g) in members.iter().enumerate() {
            equalities.rhs[EQUATIONS * b + 2] =
                bricks[g].kind.mass_kg() * STANDARD_GRAVITY / KNOB_CAPACITY_N;
        }
        let mut bounds = Rows::default();
        for b in 0..n {
            bounds.push(&[(score_col(b), -1.0)], 0.0);
        }
        let half_height = BRICK_HEIGHT_PITCHES / 2.0;
        let (fx, fy, fz, tx, ty) = (0, 1, 2, 3, 4);
        let eq = |b: usize, which: usize| EQUATIONS * b + which;

        for joint in &contacts.joints {
            let upper = local(joint.upper);
            let lower = match joint.lower {
                Support::Plate => None,
                Support::Brick(g) => Some(local(g)),
            };
            // A column whose unit value puts vertical force `f` (pull positive) through the joint,
            // with first moments `mx = Σ u·y`, `my = Σ u·x` about the plate origin.
            let mut vertical = |col: usize, f: f64, mx: f64, my: f64| {
                let [cx, cy] = centres[upper];
                equalities.entry(eq(upper, fz), col, -f);
                equalities.entry(eq(upper, tx), col, -(mx - cy * f));
                equalities.entry(eq(upper, ty), col, my - cx * f);
                if let Some(lower) = lower {
                    let [cx, cy] = centres[lower];
                    equalities.entry(eq(lower, fz), col, f);
                    equalities.entry(eq(lower, tx), col, mx - cy * f);
                    equalities.entry(eq(lower, ty), col, -(my - cx * f));
                }
            };
            // Every contact point pulls at most σ: u_k = σ − w_k, w_k ≥ 0. Summed over the joint,
            // σ counts once per point, and the w_k span the cone over the points' convex hull, so
            // only its corners need a column. σ is the upper brick's own s_b (a smaller σ adds
            // nothing: the joint's σ-term lies in that cone), unless the lower brick hangs from
            // the joint and is scored on it too.
            let bound = match lower.filter(|&l| !has_bottom[l]) {
                None => score_col(upper),
                Some(hanging) => {
                    let sigma = columns;
                    columns += 1;
                    bounds.push(&[(sigma, 1.0), (score_col(upper), -1.0)], 0.0);
                    bounds.push(&[(sigma, 1.0), (score_col(hanging), -1.0)], 0.0);
                    sigma
                }
            };
            let points = joint_points(&bricks[joint.upper], &joint.cells);
            let count = points.len() as f64;
            let (sum_x, sum_y) = points
                .iter()
                .fold((0.0, 0.0), |(sx, sy), p| (sx + p[0], sy + p[1]));
            vertical(bound, count, sum_y, sum_x);
            for [px, py] in convex_hull(&points) {
                let w = columns;
                columns += 1;
                vertical(w, -1.0, -py, -px);
                bounds.push(&[(w, -1.0)], 0.0);
            }

            // Horizontal knob forces between the bodies, acting at their interface: on the upper
            // brick at its bottom (z = −h/2), the reaction on the lower brick at its top (z = +h/2).
            let (sx, sy) = (columns, columns + 1);
            columns += 2;
            equalities.entry(eq(upper, fx), sx, 1.0);
            equalities.entry(eq(upper, fy), sy, 1.0);
            equalities.entry(eq(upper, ty), sx, -half_height);
            equalities.entry(eq(upper, tx), sy, half_height);
            if let Some(lower) = lower {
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
                    Axis::X => {
                        equalities.entry(eq(high, fx), p, 1.0);
                        equalities.entry(eq(high, ty), p, z);
                        equalities.entry(eq(low, fx), p, -1.0);
                        equalities.entry(eq(low, ty), p, -z);
                    }
                    Axis::Y => {
                        equalities.entry(eq(high, fy), p, 1.0);
                        equalities.entry(eq(high, tx), p, -z);
                        equalities.entry(eq(low, fy), p, -1.0);
                        equalities.entry(eq(low, tx), p, z);
                    }
                }
            }
        }

        ForceSystem {
            bricks: n,
            capacity: vec![1.0; n],
            columns,
            equalities,
            bounds,
        }
    }

    /// Solves one programme; for [`Objective::WithinCapacity`] an infeasible programme is the
    /// failure `PrimalInfeasible`. The least-peak programme is always feasible for grounded
    /// bricks (every brick's studs can balance any load when the pulls are unbounded).
    fn solve(&self, objective: Objective) -> Result<ComponentSolution, SolveFailure> {
        let n = self.bricks;
        let mut bounds = Rows::default();
        let mut columns = self.columns;
        let mut q = vec![0.0; columns];
        let peak_col = match objective {
            Objective::WithinCapacity => {
                for b in 0..n {
                    bounds.push(&[(score_col(b), 1.0)], self.capacity[b]);
                    q[score_col(b)] = 1.0;
                }
                None
            }
            Objective::LeastPeak => {
                let t = columns;
                columns += 1;
                q.push(1.0);
                for b in 0..n {
                    bounds.push(&[(score_col(b), 1.0), (t, -1.0)], 0.0);
                    q[score_col(b)] = SCORE_WEIGHT / n as f64;
                }
                Some(t)
            }
        };

        // Stack the equalities over the shared bounds over this programme's bounds.
        let blocks = [&self.equalities, &self.bounds, &bounds];
        let entries: usize = blocks.iter().map(|b| b.value.len()).sum();
        let (mut row, mut col, mut value) = (
            Vec::with_capacity(entries),
            Vec::with_capacity(entries),
            Vec::with_capacity(entries),
        );
        let mut rhs = Vec::new();
        for block in blocks {
            let offset = rhs.len();
            row.extend(block.row.iter().map(|r| r + offset));
            col.extend_from_slice(&block.col);
            value.extend_from_slice(&block.value);
            rhs.extend_from_slice(&block.rhs);
        }
        let equalities = self.equalities.rhs.len();
        let rows = rhs.len();
        let a = CscMatrix::new_from_triplets(rows, columns, row, col, value);
        let p = CscMatrix::zeros((columns, columns));
        let cones = [ZeroConeT(equalities), NonnegativeConeT(rows - equalities)];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .build()
            .expect("valid solver settings");
        let mut solver = DefaultSolver::new(&p, &q, &a, &rhs, &cones, settings)
            .expect("the programme's dimensions agree");
        solver.solve();
        let solution = &solver.solution;
        match solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                let scores: Vec<f64> = (0..n).map(|b| solution.x[score_col(b)].max(0.0)).collect();
                let peak = match peak_col {
                    Some(t) => solution.x[t],
                    None => scores.iter().copied().fold(0.0, f64::max),
                };
                Ok(ComponentSolution { peak, scores })
            }
            status => Err(SolveFailure(status)),
        }
    }
}
