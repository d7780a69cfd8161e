//! Learning a construction plan from a demonstration: the SaLfD pipeline (keyframes →
//! candidates → simulation verification → plan), its LfD ablation without verification, the
//! authors' earlier rule-based baseline, and the evaluation that produces the paper's tables.
//!
//! Everything streams: frames go into a [`Learner`] one at a time in recording order and only the
//! last few frames, the keyframes of the current step and small thumbnails are kept, so a live
//! camera could feed it.
//!
//! The crate's layout follows the data: [`Learner`] turns frames into keyframes (`keyframes`)
//! and pairs of keyframes into steps; a step is read by the baseline (`baseline`) or, for the
//! networks' methods, in stages (`step`: propose, rise, verify, duel, colour, choose); what came
//! out is a [`Learned`], which [`report`] draws and [`eval`] scores.

mod baseline;
mod change;
mod error;
pub mod eval;
mod keyframes;
mod learned;
mod learner;
mod options;
pub mod report;
mod step;
mod thumbnail;

pub use change::ChangeOptions;
pub use error::LearnError;
pub use learned::{CandidateRecord, KeyframeRecord, Learned, Skip, StepRecord};
pub use learner::{DepthFill, Learner, learn_recording};
pub use options::{DELTA_S, KeyframeJudge, LearnOptions, Method, Rules};
pub use thumbnail::Thumbnail;
