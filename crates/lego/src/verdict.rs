//! Whether a plan is valid: it can be built as written, by one arm from above, and taken apart in
//! reverse ([`buildability`](crate::buildability)), and every state of doing so stands
//! ([`stability`](crate::stability)). `salfd validate` prints a [`Verdict`]; `salfd learn` and
//! the robot refuse a plan by one.
//!
//! Disassembly in reverse passes through the same states as assembly, so the stability of the
//! assembly states covers both.

use std::fmt;

use crate::Structure;
use crate::buildability::{self, Finding, Report};
use crate::stability::{self, FallingState, StabilityError};

/// The first state of building a plan that falls.
#[derive(Clone, Debug, PartialEq)]
pub struct Fall {
    /// The assembly step (1-based) whose brick makes the structure fall.
    pub step: usize,
    /// The weakest brick of that state, in words ([`stability::Analysis::weakest_words`]).
    pub weakest: String,
}

/// The buildability findings of a plan and the stability of every state of building it.
///
/// Its `Display` writes, one line each, the findings, the first state that falls (with its
/// weakest brick) and a summary — `buildable and stable in every state (5 bricks)` or
/// `not buildable (2 findings, unstable)`. When the stability analysis failed it writes only the
/// findings, and [`Verdict::stability`] holds the error.
#[derive(Clone, Debug)]
pub struct Verdict {
    buildability: Report,
    stability: Result<(), StabilityError>,
    fall: Option<Fall>,
    bricks: usize,
}

/// Checks the plan's buildability and analyses the stability of every state of building it.
pub fn validate(plan: &Structure) -> Verdict {
    validate_with_progress(plan, |_| {})
}

/// [`validate`], calling `progress(k)` once the stability of the first `k` states is settled
/// (the buildability check, linear in the bricks, comes first).
pub fn validate_with_progress(plan: &Structure, progress: impl FnMut(usize)) -> Verdict {
    let buildability = buildability::check(plan);
    let (stability, fall) = match stability::first_fall(plan, progress) {
        Ok(fall) => (Ok(()), fall.map(|state| fall_in_words(plan, state))),
        Err(error) => (Err(error), None),
    };
    Verdict {
        buildability,
        stability,
        fall,
        bricks: plan.len(),
    }
}

fn fall_in_words(plan: &Structure, state: FallingState) -> Fall {
    Fall {
        step: state.step,
        weakest: state.analysis.weakest_words(&plan.bricks),
    }
}

impl Verdict {
    /// Every reason the plan cannot be built as written, by check and then by step.
    pub fn findings(&self) -> &[Finding] {
        &self.buildability.findings
    }

    /// True when the plan can be built as written and taken apart in reverse.
    pub fn is_buildable(&self) -> bool {
        self.buildability.is_buildable()
    }

    /// Whether the stability of every state could be analysed, or why not.
    pub fn stability(&self) -> Result<(), &StabilityError> {
        self.stability.as_ref().map(|_| ())
    }

    /// The first state that falls; `None` when every state stands or the analysis failed.
    pub fn first_fall(&self) -> Option<&Fall> {
        self.fall.as_ref()
    }

    /// True when the analysis succeeded and every state stands.
    pub fn stands(&self) -> bool {
        self.stability.is_ok() && self.fall.is_none()
    }

    /// True when the plan is buildable and every state stands.
    pub fn is_ok(&self) -> bool {
        self.is_buildable() && self.stands()
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for finding in self.findings() {
            writeln!(f, "{finding}")?;
        }
        if self.stability.is_err() {
            return Ok(());
        }
        if let Some(Fall { step, weakest }) = &self.fall {
            writeln!(
                f,
                "step {step}: unstable: the structure falls once this brick is placed (weakest: {weakest})"
            )?;
        }
        if self.is_ok() {
            writeln!(
                f,
                "buildable and stable in every state ({} bricks)",
                self.bricks
            )
        } else {
            writeln!(
                f,
                "not buildable ({} findings{})",
                self.findings().len(),
                if self.fall.is_some() {
                    ", unstable"
                } else {
                    ""
                }
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Brick, BrickKind, Colour, Orientation, Plate};

    fn brick(x: u32, y: u32, z: u32) -> Brick {
        Brick::new(BrickKind::B2x4, Colour::Red, x, y, z, Orientation::AlongX)
    }

    #[test]
    fn a_stack_is_valid_and_says_so() {
        let plan = Structure::new(Plate::STANDARD, vec![brick(10, 10, 1), brick(10, 10, 2)]);
        let verdict = validate(&plan);
        assert!(verdict.is_ok() && verdict.stands() && verdict.is_buildable());
        assert_eq!(verdict.first_fall(), None);
        assert_eq!(
            verdict.to_string(),
            "buildable and stable in every state (2 bricks)\n"
        );
    }

    #[test]
    fn a_floating_brick_is_reported_with_its_fall() {
        let plan = Structure::new(Plate::STANDARD, vec![brick(10, 10, 1), brick(30, 30, 3)]);
        let verdict = validate(&plan);
        assert!(!verdict.is_buildable() && !verdict.stands() && !verdict.is_ok());
        assert_eq!(verdict.first_fall().map(|f| f.step), Some(2));
        let text = verdict.to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), verdict.findings().len() + 2, "{text}");
        assert!(
            lines[lines.len() - 2].starts_with(
                "step 2: unstable: the structure falls once this brick is placed (weakest: step 2 ("
            ),
            "{text}"
        );
        assert_eq!(
            lines[lines.len() - 1],
            format!(
                "not buildable ({} findings, unstable)",
                verdict.findings().len()
            )
        );
    }
}
