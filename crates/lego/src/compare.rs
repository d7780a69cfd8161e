//! Step-by-step comparison of a learned plan with the truth, and the plan loss L(Bᵗ, B).
//!
//! The loss is the paper's construction-plan loss, split into its terms and summed over steps
//! (a step missing from one plan counts as wrong in every term):
//! - position: the L1 distance `|Δx| + |Δy| + |Δz|` in studs and layers,
//! - type: 1 when the brick types differ,
//! - orientation: 1 when the orientations differ (ignored for square bricks),
//!
//! and, beyond the paper (which keeps colour in its brick id), colour: 1 when the colours differ.
//! Two plans are identical when every term is zero; then L = 0.

use crate::{Brick, Structure};

/// How one step of two plans differs.
#[derive(Clone, Debug, PartialEq)]
pub struct StepDifference {
    /// Step number, 1-based.
    pub step: usize,
    /// The learned brick, if the learned plan has this step.
    pub learned: Option<Brick>,
    /// The true brick, if the truth has this step.
    pub truth: Option<Brick>,
    /// The terms of the loss at this step.
    pub loss: Loss,
}

/// The terms of the plan loss L(Bᵗ, B).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loss {
    /// Sum of L1 position errors, in studs and layers.
    pub position: f64,
    /// Number of steps with the wrong brick type.
    pub kind: f64,
    /// Number of steps with the wrong orientation (non-square bricks).
    pub orientation: f64,
    /// Number of steps with the wrong colour.
    pub colour: f64,
}

impl Loss {
    /// The paper's L: position + type + orientation.
    pub fn total(&self) -> f64 {
        self.position + self.kind + self.orientation
    }

    /// True when no term is off (colour included).
    pub fn is_zero(&self) -> bool {
        self.total() == 0.0 && self.colour == 0.0
    }

    fn add(&mut self, other: &Loss) {
        self.position += other.position;
        self.kind += other.kind;
        self.orientation += other.orientation;
        self.colour += other.colour;
    }

    /// The loss of one step: the learned brick against the true one.
    pub fn of_step(learned: &Brick, truth: &Brick) -> Loss {
        let d = |a: u32, b: u32| f64::from(a.abs_diff(b));
        Loss {
            position: d(learned.x, truth.x) + d(learned.y, truth.y) + d(learned.z, truth.z),
            kind: f64::from(u8::from(learned.kind != truth.kind)),
            orientation: f64::from(u8::from(
                !(learned.kind.is_square() && truth.kind.is_square()) && learned.ori != truth.ori,
            )),
            colour: f64::from(u8::from(learned.colour != truth.colour)),
        }
    }

    /// The loss of a step present in one plan only: every term counts as wrong, the position by
    /// the brick's distance from the plate origin.
    fn of_missing(brick: &Brick) -> Loss {
        Loss {
            position: f64::from(brick.x + brick.y + brick.z),
            kind: 1.0,
            orientation: 1.0,
            colour: 1.0,
        }
    }
}

/// The comparison of two plans.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Comparison {
    /// The steps that differ, in order.
    pub differences: Vec<StepDifference>,
    /// The loss summed over all steps.
    pub loss: Loss,
}

impl Comparison {
    /// True when the plans agree at every step.
    pub fn identical(&self) -> bool {
        self.differences.is_empty()
    }
}

/// Compares a learned plan with the truth, step by step.
pub fn compare(learned: &Structure, truth: &Structure) -> Comparison {
    let steps = learned.len().max(truth.len());
    let mut comparison = Comparison::default();
    for i in 0..steps {
        let (l, t) = (learned.bricks.get(i), truth.bricks.get(i));
        let loss = match (l, t) {
            (Some(l), Some(t)) => Loss::of_step(l, t),
            (Some(b), None) | (None, Some(b)) => Loss::of_missing(b),
            (None, None) => unreachable!("i < max(len)"),
        };
        comparison.loss.add(&loss);
        if !loss.is_zero() {
            comparison.differences.push(StepDifference {
                step: i + 1,
                learned: l.cloned(),
                truth: t.cloned(),
                loss,
            });
        }
    }
    comparison
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BrickKind, Colour, Orientation, Plate};

    fn plan(bricks: Vec<Brick>) -> Structure {
        Structure::new(Plate::STANDARD, bricks)
    }

    #[test]
    fn identical_plans_have_zero_loss_and_square_orientation_is_ignored() {
        let a = Brick::new(BrickKind::B2x2, Colour::Red, 3, 4, 1, Orientation::AlongY);
        let b = Brick {
            ori: Orientation::AlongX,
            ..a.clone()
        };
        let c = compare(&plan(vec![a]), &plan(vec![b]));
        assert!(c.identical());
        assert_eq!(c.loss.total(), 0.0);
    }

    #[test]
    fn terms_split_position_type_orientation_and_colour() {
        let truth = Brick::new(BrickKind::B2x4, Colour::Red, 3, 4, 1, Orientation::AlongY);
        let learned = Brick::new(BrickKind::B2x6, Colour::Blue, 4, 2, 2, Orientation::AlongX);
        let c = compare(&plan(vec![learned]), &plan(vec![truth.clone(), truth]));
        assert_eq!(c.differences.len(), 2);
        assert_eq!(c.differences[0].loss.position, 4.0);
        assert_eq!(c.differences[0].loss.kind, 1.0);
        assert_eq!(c.differences[0].loss.orientation, 1.0);
        assert_eq!(c.differences[0].loss.colour, 1.0);
        assert!(c.differences[1].learned.is_none());
        assert_eq!(c.loss.kind, 2.0);
    }
}
