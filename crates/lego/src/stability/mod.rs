//! Stability: can every brick be held in force equilibrium under gravity by its stud joints, in
//! the finished structure and in every state of building it and taking it apart?
//!
//! The model is StableLego's (Liu et al., RA-L 2024), solved as a linear programme with the
//! open-source interior-point solver Clarabel.
//!
//! # Model
//! - **Bodies**: every brick is a rigid body of mass [`BrickKind::mass_kg`](crate::BrickKind)
//!   under gravity `m·g` (g = 9.8 m/s²) at its centre; the baseplate is fixed.
//! - **Stud joints**: where a brick's cell sits on a cell of the brick (or plate) one layer below,
//!   the stud presses on the upper brick's cavity at 3 contact points for 2xN bricks and 4 for
//!   1xN. Each point carries a vertical force: a **pull** (tension: the knob holding the bricks
//!   together) of at most the knob capacity **T = 0.98 N**, or a **push** (compression),
//!   unbounded — ABS in compression is far stronger than any load a hand-built structure puts on
//!   it. The knobs also carry a horizontal force between the two bodies, free in size and
//!   direction, acting at their interface.
//! - **Side contacts**: two bricks of one layer sharing a face can push on each other (not pull,
//!   no friction), anywhere over the face's height (pushes at its bottom and top edges).
//! - **Equilibrium**: per brick, forces along x, y and z and torques about the horizontal x and
//!   y axes through its centre balance — StableLego's 3 forces and 2 torques; the torque about
//!   the vertical is left out (gravity has none).
//!
//! # Contact geometry and calibration
//! Offsets from the stud centre, in stud pitches (8 mm): a 1xN brick is gripped at 4 points ¼
//! pitch away along ±x and ±y; a 2xN brick at a triangle with its apex ¼ pitch along the brick's
//! long axis toward the brick's nearer short end and its base corners ⅛ back toward the middle
//! and ⅛ to either side. This is the layout of StableLego's implementation (in its plate frame,
//! for a brick lying along +x with the stud in its lower half); turning the apex toward the
//! nearer end makes it mirror-symmetric. T is per contact point, as there. The paper's figures
//! leave both open and the published examples pin them: per stud (T shared by the points) the
//! 19-step staircase would fall, and with the triangle turned the other way the 20-step one
//! would stand. Nothing else is tuned; masses are the authors' library's.
//!
//! # Programme and scores
//! Forces are in units of T and lengths in stud pitches. The unknowns are a utilisation `s_b`
//! per brick, per stud joint a pull bound `σ` and the pushes below it at the corners of the
//! convex hull of its contact points (equivalent to a force per contact point: only the joint's
//! total force and moments enter the equilibrium), two horizontal knob forces per joint and two
//! pushes per side contact. Each joint is scored on the brick it holds from below — the upper
//! brick, like StableLego's "pull on the brick's knobs" — and also on a brick with no joint
//! underneath that hangs from it: `σ ≤ s_b`, `s_b ≥ 0`.
//!
//! The state **stands** when the programme with `s_b ≤ 1` is feasible; of those distributions
//! the one with the least total `Σ s_b` is reported (StableLego's objective), and a brick's
//! **score** is its `s_b`: 0 relaxed (its joints only push), 1 at capacity. When it is
//! infeasible the state **falls**, and a second programme minimises the peak `t ≥ s_b` (then,
//! with weight 10⁻⁴, the mean `s_b`): bricks whose `s_b` exceeds 1 **break**, and scores are
//! clipped to [0, 1].
//!
//! The verdict is exact either way (a distribution within capacity is its own proof). The
//! standing scores are StableLego's least-total distribution: where a structure offers two load
//! paths, it may load the cheaper one fully, so a brick can score higher than a more even
//! distribution would load it.
//!
//! Bricks that no chain of stud joints links to the plate are **floating**: the state falls and
//! they score 1, without a programme. (That includes a brick whose cells are all off the plate
//! or already filled by an earlier, colliding brick: the buildability check reports those.) The rest split into components (bricks joined by studs or
//! side contacts), each an independent programme. Along a plan, a component whose bricks are
//! unchanged from the previous step keeps its solution, so each step solves only the component
//! the new brick joins.
//!
//! The verdict of a plan needs only the first state that falls ([`first_fall`]): a step whose new
//! brick adds to a standing state a load path that stays within capacity stands without its
//! component being solved again (`load_path`), so the cost of a step grows with the bricks under
//! the new one that its weight must pass through by pulls, not with the structure.
//!
//! The published examples hold as tests (`tests/stability_examples.rs`): a 19-step 2x4
//! staircase stands, 20 steps fall, 20 with a 1x2 prop under the second step stand; a
//! cantilevered 1xN stick stands with two 1x4 end loads, falls with three, stands with three and
//! a prop.

mod colour;
mod load_path;
mod model;
mod physics;
mod report;
mod solve;

use std::collections::HashMap;

pub use colour::score_colour;
pub use physics::{KNOB_CAPACITY_N, STANDARD_GRAVITY};
pub use report::{Analysis, BrickStability, BrickStatus, SequenceAnalysis, Verdict};

use crate::{Brick, Occupancy, Structure};
use load_path::LoadPaths;
use model::Contacts;
use solve::{ComponentSolution, SolveFailure};

/// The solver found no answer for a group of bricks (it neither solved the programme nor proved
/// it infeasible). Not expected for any valid structure; reported rather than guessed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the force problem of the {} bricks of steps {} could not be solved: {status}", steps.len(), list(steps))]
pub struct StabilityError {
    /// The steps (1-based) of the bricks concerned.
    pub steps: Vec<usize>,
    /// What the solver reported.
    pub status: String,
}

fn list(steps: &[usize]) -> String {
    let shown: Vec<String> = steps.iter().take(8).map(usize::to_string).collect();
    let more = if steps.len() > 8 { ", …" } else { "" };
    format!("{}{more}", shown.join(", "))
}

/// The stability of the finished structure.
pub fn analyse(structure: &Structure) -> Result<Analysis, StabilityError> {
    let occupancy = Occupancy::of(structure);
    analyse_state(&structure.bricks, &occupancy, &mut HashMap::new())
}

/// The stability of every state of the plan: after each assembly step, and so (in reverse) after
/// each disassembly step.
pub fn analyse_sequence(structure: &Structure) -> Result<SequenceAnalysis, StabilityError> {
    analyse_sequence_with_progress(structure, |_| {})
}

/// [`analyse_sequence`], calling `progress(k)` after the state of the first `k` steps is done.
pub fn analyse_sequence_with_progress(
    structure: &Structure,
    mut progress: impl FnMut(usize),
) -> Result<SequenceAnalysis, StabilityError> {
    let mut occupancy = Occupancy::new(structure.plate);
    let mut solved = HashMap::new();
    let mut states = Vec::with_capacity(structure.len());
    for (k, brick) in structure.bricks.iter().enumerate() {
        occupancy.fill(k, brick);
        states.push(analyse_state(
            &structure.bricks[..=k],
            &occupancy,
            &mut solved,
        )?);
        progress(k + 1);
    }
    Ok(SequenceAnalysis { states })
}

/// The first state of building a plan that falls, with its analysis.
#[derive(Clone, Debug, PartialEq)]
pub struct FallingState {
    /// The assembly step (1-based) whose brick makes the structure fall.
    pub step: usize,
    /// The stability of the state after that step.
    pub analysis: Analysis,
}

/// The first state of building the plan that falls, `None` when every state stands (and so every
/// state of taking it apart in reverse): the verdict [`analyse_sequence`] gives, found faster.
///
/// A state whose new brick sits on earlier bricks that can carry its weight by pushes alone
/// stands when the state before it did (`load_path`); only the states that proof leaves open
/// solve their new brick's component. Calls `progress(k)` once the first `k` states are settled.
pub fn first_fall(
    structure: &Structure,
    mut progress: impl FnMut(usize),
) -> Result<Option<FallingState>, StabilityError> {
    let bricks = &structure.bricks;
    let mut occupancy = Occupancy::new(structure.plate);
    let mut paths = LoadPaths::new(bricks.len());
    let mut solved = HashMap::new();
    for (k, brick) in bricks.iter().enumerate() {
        occupancy.fill(k, brick);
        if !paths.carries(bricks, &occupancy, k) {
            let analysis = analyse_state(&bricks[..=k], &occupancy, &mut solved)?;
            if !analysis.stands() {
                return Ok(Some(FallingState {
                    step: k + 1,
                    analysis,
                }));
            }
            paths.solved(&analysis);
        }
        progress(k + 1);
    }
    Ok(None)
}

/// Analyses the state made of `bricks`, which `occupancy` indexes. `solved` holds the solutions
/// of components already solved, keyed by their bricks; on return it holds this state's.
fn analyse_state(
    bricks: &[Brick],
    occupancy: &Occupancy,
    solved: &mut HashMap<Vec<usize>, ComponentSolution>,
) -> Result<Analysis, StabilityError> {
    let contacts = Contacts::of(bricks, occupancy);
    let grounded = contacts.grounded(bricks.len());
    let components = contacts.components(&grounded);
    let per_component = split(&contacts, &components, bricks.len());
    let mut results = vec![BrickStability::FLOATING; bricks.len()];
    let mut peak: f64 = 0.0;
    let mut kept = HashMap::with_capacity(components.len());
    for (members, contacts) in components.into_iter().zip(per_component) {
        let solution = match solved.remove(&members) {
            Some(solution) => solution,
            None => solve::solve(bricks, &members, &contacts).map_err(|SolveFailure(status)| {
                StabilityError {
                    steps: members.iter().map(|i| i + 1).collect(),
                    status: format!("{status:?}"),
                }
            })?,
        };
        peak = peak.max(solution.peak);
        for (&i, &score) in members.iter().zip(&solution.scores) {
            results[i] = BrickStability::loaded(score);
        }
        kept.insert(members, solution);
    }
    *solved = kept;
    Ok(Analysis {
        bricks: results,
        peak_utilisation: peak,
    })
}

/// The contacts of each component (floating bricks' contacts dropped).
fn split(contacts: &Contacts, components: &[Vec<usize>], n: usize) -> Vec<Contacts> {
    let mut component_of = vec![usize::MAX; n];
    for (c, members) in components.iter().enumerate() {
        for &i in members {
            component_of[i] = c;
        }
    }
    // A joint's lower brick is in its upper brick's component: stud joints link both ways.
    let mut split = vec![Contacts::default(); components.len()];
    for joint in &contacts.joints {
        if let Some(part) = split.get_mut(component_of[joint.upper]) {
            part.joints.push(joint.clone());
        }
    }
    for side in &contacts.sides {
        let (a, b) = (component_of[side.low], component_of[side.high]);
        if a == b
            && let Some(part) = split.get_mut(a)
        {
            part.sides.push(*side);
        }
    }
    split
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BrickKind, Colour, Orientation, Plate};
    use model::Support;

    fn brick(kind: BrickKind, x: u32, y: u32, z: u32, ori: Orientation) -> Brick {
        Brick::new(kind, Colour::Red, x, y, z, ori)
    }

    fn structure(bricks: Vec<Brick>) -> Structure {
        Structure::new(Plate::STANDARD, bricks)
    }

    #[test]
    fn joints_stay_within_their_component() {
        let s = structure(vec![
            brick(BrickKind::B2x4, 0, 0, 1, Orientation::AlongX),
            brick(BrickKind::B2x4, 2, 0, 2, Orientation::AlongX),
            brick(BrickKind::B2x2, 20, 20, 1, Orientation::AlongY),
        ]);
        let contacts = Contacts::of(&s.bricks, &Occupancy::of(&s));
        let grounded = contacts.grounded(3);
        let components = contacts.components(&grounded);
        let parts = split(&contacts, &components, 3);
        for (members, part) in components.iter().zip(&parts) {
            for joint in &part.joints {
                assert!(members.contains(&joint.upper));
                if let Support::Brick(lower) = joint.lower {
                    assert!(members.contains(&lower));
                }
            }
        }
        assert_eq!(parts[0].joints.len(), 2);
        assert_eq!(parts[1].joints.len(), 1);
    }

    #[test]
    fn an_empty_structure_stands() {
        let a = analyse(&structure(Vec::new())).unwrap();
        assert!(a.stands());
        assert_eq!(a.weakest(), None);
    }
}
