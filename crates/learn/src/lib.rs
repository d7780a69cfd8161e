//! Learning a construction plan from a demonstration: the SaLfD pipeline (keyframes →
//! candidates → simulation verification → plan), its LfD ablation without verification, the
//! authors' earlier rule-based baseline, and the evaluation that produces the paper's tables.
//!
//! Everything streams: frames go into a [`Learner`] one at a time in recording order and only the
//! last few frames, the keyframes of the current step and small thumbnails are kept, so a live
//! camera could feed it.

pub mod baseline;
pub mod candidates;
pub mod change;
pub mod duel;
pub mod error;
pub mod eval;
pub mod explain;
pub mod keyframes;
pub mod observe;
pub mod pipeline;
pub mod report;
mod rivals;
pub mod top_colour;
pub mod verify;

pub use error::LearnError;
pub use pipeline::{Learned, Learner, Method, StepRecord};
