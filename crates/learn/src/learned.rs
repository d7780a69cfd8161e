//! What learning produced: the plan, and for every step the keyframes, the candidates considered
//! and why each was taken or skipped — what the report shows.

use std::fmt;

use lego::{Brick, Structure};

use crate::error::LearnError;
use crate::options::Method;
use crate::thumbnail::Thumbnail;

/// A keyframe as remembered for the report.
#[derive(Clone, Debug)]
pub struct KeyframeRecord {
    /// The frame chosen.
    pub frame: usize,
    /// The still stretch it represents.
    pub stretch: std::ops::Range<usize>,
    /// The judge's confidence that it is still.
    pub confidence: f32,
    /// A thumbnail (an eighth of the size).
    pub thumbnail: Thumbnail,
}

/// One candidate as considered for a step.
#[derive(Clone, Debug, PartialEq)]
pub struct CandidateRecord {
    /// The candidate brick.
    pub brick: Brick,
    /// Its confidence before verification, which orders the candidates: the ranking's
    /// (Gaussian times class confidences), or where the depth rose, the fit's weight times the
    /// class confidences (the step's proposals).
    pub confidence: f32,
    /// How well it explains where the depth rose (the step's rise), when the
    /// depth rose.
    pub fit: Option<f32>,
    /// Its verification score, when it was verified.
    pub score: Option<f32>,
    /// Why it was skipped, if it was.
    pub skipped: Option<Skip>,
}

/// Why a candidate was not verified.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Skip {
    /// It would overlap a brick already placed.
    Collides,
    /// Nothing would hold it up.
    Floats,
    /// A brick already lies above its footprint: it could not be pressed down.
    UnderABrick,
    /// The camera saw past where its top would be.
    SeenThrough,
    /// It explains where the depth rose much less well than the best candidate.
    ExplainsLess,
    /// It ranked after the candidates a step verifies at most.
    RankedAfter,
    /// Only the depth changed, and its footprint did not rise.
    DidNotRise,
    /// Only the depth changed, and its footprint rose to no height its top would read.
    DidNotRiseToTop,
}

impl Skip {
    /// The reason in words, as the report gives it.
    pub const fn reason(self) -> &'static str {
        match self {
            Skip::Collides => "collides",
            Skip::Floats => "floats",
            Skip::UnderABrick => "under a brick",
            Skip::SeenThrough => "the camera saw past its top",
            Skip::ExplainsLess => "explains less of where the depth rose",
            Skip::RankedAfter => "ranked after the verified ones",
            Skip::DidNotRise => "its footprint did not rise",
            Skip::DidNotRiseToTop => "its footprint did not rise to its top",
        }
    }
}

impl fmt::Display for Skip {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.reason())
    }
}

/// One learned step.
#[derive(Clone, Debug)]
pub struct StepRecord {
    /// The brick placed.
    pub brick: Brick,
    /// The keyframes before and after (indices into [`Learned::keyframes`]).
    pub keyframes: (usize, usize),
    /// The candidates considered, best ranked first (empty for the baseline).
    pub candidates: Vec<CandidateRecord>,
    /// The verification score of the chosen candidate (SaLfD only).
    pub score: Option<f32>,
    /// No candidate exceeded δ_s: the best-scoring one was taken.
    pub unsure: bool,
    /// The observation after the step and the twin's render of the plan so far (thumbnails), for
    /// the report.
    pub views: Option<(Thumbnail, Thumbnail)>,
}

/// What learning produced.
#[derive(Clone, Debug)]
pub struct Learned {
    /// The method used.
    pub method: Method,
    /// The plan learned.
    pub structure: Structure,
    /// Its steps with what led to them.
    pub steps: Vec<StepRecord>,
    /// Every keyframe.
    pub keyframes: Vec<KeyframeRecord>,
    /// Frames read.
    pub frames: usize,
    /// Operations seen but not learned, in words (keyframe pair and reason).
    pub unlearned: Vec<String>,
}

impl Learned {
    /// The plan, when every operation seen was learned.
    pub fn plan(&self) -> Result<&Structure, LearnError> {
        if self.unlearned.is_empty() {
            Ok(&self.structure)
        } else {
            Err(LearnError::Unlearned(self.unlearned.clone()))
        }
    }
}
