//! What a step is told and what it finds: the interface between the learner, which turns
//! frames into pairs of keyframes, and the methods that read the brick placed between two.

use lego::{Brick, Occupancy, Structure};
use rgbd::RecordingInfo;

use crate::change::Change;
use crate::keyframes::Keyframe;
use crate::learned::CandidateRecord;
use crate::options::LearnOptions;
use crate::thumbnail::Thumbnail;

/// What a step extractor is told.
pub struct StepContext<'a> {
    /// The recording's calibration and plate.
    pub info: &'a RecordingInfo,
    /// The plan verified so far.
    pub plan: &'a Structure,
    /// Its occupancy.
    pub occupancy: &'a Occupancy,
    /// The change in the colour image between the keyframes, if it changed.
    pub change: Option<&'a Change>,
    /// The options.
    pub options: &'a LearnOptions,
}

/// What a step extractor found.
pub struct StepFinding {
    /// The brick, or why none could be taken.
    pub brick: Result<Brick, String>,
    /// The candidates considered.
    pub candidates: Vec<CandidateRecord>,
    /// The chosen candidate's verification score.
    pub score: Option<f32>,
    /// Whether no candidate passed δ_s.
    pub unsure: bool,
    /// The twin's render of the plan with the brick, when one was made.
    pub twin_view: Option<Thumbnail>,
}

impl StepFinding {
    /// A finding of no brick, for `reason`.
    pub fn none(reason: &str) -> StepFinding {
        StepFinding {
            brick: Err(reason.to_string()),
            candidates: Vec::new(),
            score: None,
            unsure: true,
            twin_view: None,
        }
    }
}

/// Something that reads the brick placed between two keyframes.
pub trait StepExtractor {
    /// Sees the recording's first keyframe, showing `plan` (before any step is read).
    fn first_keyframe(&mut self, _keyframe: &Keyframe, _info: &RecordingInfo, _plan: &Structure) {}

    /// The brick placed between `before` and `after`, or `None` when they show the same state
    /// (nothing was placed: the hand passed over, or the person paused).
    fn extract(
        &mut self,
        before: &Keyframe,
        after: &Keyframe,
        context: &StepContext,
    ) -> Option<StepFinding>;
}
