//! What the analysis reports: a score and a status per brick, the verdict for a state, and the
//! verdicts for every state of building and taking apart a plan.

use serde::Serialize;

use crate::Brick;

/// How far above the capacity a utilisation may come out and still count as within it: the
/// solver's accuracy, not a safety margin.
pub(crate) const TOLERANCE: f64 = 1e-6;

/// Whether a state can stand.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Some force distribution within the knob capacities balances every brick.
    Stands,
    /// None does: a brick breaks off or is not held at all.
    Falls,
}

/// What happens to one brick.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BrickStatus {
    /// Its joints carry their load within capacity.
    Holds,
    /// Its joints would have to pull harder than the knobs can: it breaks off.
    Breaks,
    /// No chain of stud joints links it to the plate.
    Floating,
}

/// One brick's result.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BrickStability {
    /// 0 relaxed (no joint in tension) to 1 at the knob capacity or beyond (it breaks); 1 for a
    /// floating brick.
    pub score: f64,
    /// Whether it holds.
    pub status: BrickStatus,
}

impl BrickStability {
    /// The result for a brick whose joints pull at `utilisation` times the capacity.
    pub(crate) fn loaded(utilisation: f64) -> Self {
        BrickStability {
            score: utilisation.clamp(0.0, 1.0),
            status: if utilisation > 1.0 + TOLERANCE {
                BrickStatus::Breaks
            } else {
                BrickStatus::Holds
            },
        }
    }

    /// The result for a brick held by nothing.
    pub(crate) const FLOATING: BrickStability = BrickStability {
        score: 1.0,
        status: BrickStatus::Floating,
    };
}

/// The stability of one state: the bricks placed so far.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Analysis {
    /// Per brick, in plan order.
    pub bricks: Vec<BrickStability>,
    /// The largest utilisation (pull over knob capacity) in the force distribution found, over
    /// the bricks linked to the plate: when the state stands, that of the distribution within
    /// capacity with the least total utilisation (so at most 1); when it falls, the least peak
    /// any balancing distribution achieves (above 1).
    pub peak_utilisation: f64,
}

impl Analysis {
    /// Whether the state stands.
    pub fn verdict(&self) -> Verdict {
        let held = self.bricks.iter().all(|b| b.status == BrickStatus::Holds);
        if held && self.peak_utilisation <= 1.0 + TOLERANCE {
            Verdict::Stands
        } else {
            Verdict::Falls
        }
    }

    /// True when the state stands.
    pub fn stands(&self) -> bool {
        self.verdict() == Verdict::Stands
    }

    /// The index of the brick closest to failing: a floating brick first, then the highest
    /// score (the earliest of equals); `None` for an empty state.
    pub fn weakest(&self) -> Option<usize> {
        let rank = |b: &BrickStability| (b.status == BrickStatus::Floating, b.score);
        self.bricks
            .iter()
            .enumerate()
            .rev()
            .max_by(|(_, a), (_, b)| rank(a).partial_cmp(&rank(b)).expect("scores are finite"))
            .map(|(i, _)| i)
    }

    /// The weakest brick in words, `step 7 (red 2x4 at (3, 4, 2) ori 0) score 0.820, breaks`, or
    /// `no bricks` for an empty state. `bricks` are the state's bricks in plan order (the whole
    /// plan's will do: the state holds its first ones).
    pub fn weakest_words(&self, bricks: &[Brick]) -> String {
        let Some(i) = self.weakest() else {
            return "no bricks".to_string();
        };
        let brick = &self.bricks[i];
        let status = match brick.status {
            BrickStatus::Holds => "",
            BrickStatus::Breaks => ", breaks",
            BrickStatus::Floating => ", floating",
        };
        format!(
            "step {} ({}) score {:.3}{status}",
            i + 1,
            bricks[i],
            brick.score
        )
    }
}

/// The stability of every state a plan passes through.
///
/// Disassembly takes the plan's steps in reverse, so after removing the last `k` bricks the
/// state is the assembly state after `n − k` steps: both sequences visit the same states, and
/// each is analysed once.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SequenceAnalysis {
    /// `states[k]`: the state after assembly step `k + 1` (the first `k + 1` bricks).
    pub states: Vec<Analysis>,
}

impl SequenceAnalysis {
    /// The state after assembly step `step` (1-based), if the plan has that many steps.
    pub fn after_step(&self, step: usize) -> Option<&Analysis> {
        step.checked_sub(1).and_then(|k| self.states.get(k))
    }

    /// The state after disassembly has removed the last `removed` bricks (0: the finished
    /// structure), while bricks remain.
    pub fn after_removing(&self, removed: usize) -> Option<&Analysis> {
        self.states
            .len()
            .checked_sub(removed + 1)
            .and_then(|k| self.states.get(k))
    }

    /// The first assembly step (1-based) after which the state falls.
    pub fn first_assembly_fall(&self) -> Option<usize> {
        self.states.iter().position(|s| !s.stands()).map(|k| k + 1)
    }

    /// The fewest bricks disassembly removes before the state falls (0: the finished structure
    /// falls).
    pub fn first_disassembly_fall(&self) -> Option<usize> {
        self.states
            .iter()
            .rposition(|s| !s.stands())
            .map(|k| self.states.len() - 1 - k)
    }

    /// True when every state stands.
    pub fn all_stand(&self) -> bool {
        self.states.iter().all(Analysis::stands)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(scores: &[f64]) -> Analysis {
        Analysis {
            bricks: scores.iter().map(|&s| BrickStability::loaded(s)).collect(),
            peak_utilisation: scores.iter().copied().fold(0.0, f64::max),
        }
    }

    #[test]
    fn scores_clamp_and_overload_breaks() {
        let a = state(&[0.2, 1.7, 0.9]);
        assert_eq!(a.bricks[1].score, 1.0);
        assert_eq!(a.bricks[1].status, BrickStatus::Breaks);
        assert_eq!(a.verdict(), Verdict::Falls);
        assert_eq!(a.weakest(), Some(1));
        assert!(state(&[0.2, 1.0, 0.9]).stands());
    }

    #[test]
    fn floating_bricks_are_weakest_and_fall() {
        let mut a = state(&[0.9, 0.1]);
        a.bricks[1] = BrickStability::FLOATING;
        assert_eq!(a.weakest(), Some(1));
        assert_eq!(a.verdict(), Verdict::Falls);
    }

    #[test]
    fn disassembly_visits_the_assembly_states_in_reverse() {
        let seq = SequenceAnalysis {
            states: vec![state(&[0.1]), state(&[0.1, 1.5]), state(&[0.1, 0.5, 0.2])],
        };
        assert_eq!(seq.first_assembly_fall(), Some(2));
        assert_eq!(seq.first_disassembly_fall(), Some(1));
        assert_eq!(seq.after_removing(0), seq.after_step(3));
        assert_eq!(seq.after_removing(2), seq.after_step(1));
        assert_eq!(seq.after_removing(3), None);
        assert!(!seq.all_stand());
    }
}
