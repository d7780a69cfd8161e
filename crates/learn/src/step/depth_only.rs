//! A step seen in the depth alone: a brick pressed onto one of its own colour barely changes
//! the colour image, but depth noise (dropouts, flying pixels at edges) also moves a few stud
//! cells between still keyframes. Such a change is a brick only where a candidate's footprint
//! rose ([`skip_unrisen`]) and the twin confirms it: the render of the plan with it matches the
//! observation well, and far better than the plan without it ([`confirmed`]).

use vision::patch::PlateView;

use super::context::StepContext;
use super::rise::rose;
use super::verify::{Observed, Scored, TwinVerifier};
use crate::learned::{CandidateRecord, Skip};

/// A change seen in the depth alone is a brick only where a candidate's footprint rose by at
/// least this many layers (median) between the keyframes: a brick's top is a layer or
/// more above what it covers, while depth noise moves a few scattered stud cells. Less than a
/// layer because a dark brick's top loses depth pixels (a dark 2x4 pressed onto two others can
/// rise half a layer); or by more than a little to over half a layer above the twin's render
/// of the plan so far ([`rose`]).
const MIN_RISE: f32 = 0.4;
/// ... and only when the twin's render of it scores above this (such a dark 2x4 scores about
/// 0.75) and the plan without it scores under [`UNCHANGED_HALF`] of that ...
const DEPTH_ONLY_SCORE: f32 = 0.7;
/// ... or above this while the twin's render of the plan without it scores under
/// [`UNCHANGED_FRACTION`] of its score: the brick explains the observation and nothing else
/// does. A dark grey 2x4 pressed onto dark grey can score as little as 0.29, against 0.000002
/// without it; phantoms in a slot between two tall bricks, cells the camera did not see, score
/// as the plan itself does.
const DEPTH_ONLY_FLOOR: f32 = 0.2;
/// See [`DEPTH_ONLY_FLOOR`].
const UNCHANGED_FRACTION: f32 = 0.01;
/// A brick scoring above [`DEPTH_ONLY_SCORE`] is taken only while the plan without it scores
/// under this fraction of its score: between two keyframes of the same state (a hand passing
/// over between them) a phantom in a deep slot scores over 0.9, and so does the plan without
/// it, while bricks pressed onto their own colour score over 0.9 against under 0.0001 for the
/// plan without them.
const UNCHANGED_HALF: f32 = 0.5;

/// Skips the placeable candidates whose footprint did not rise between the keyframes' views
/// `(before, after)` ([`MIN_RISE`]; `plan` the twin's view of the plan so far), or rose to no
/// height their top would read: only candidates whose footprint rose are verified, so noise is
/// turned down without rendering.
pub(crate) fn skip_unrisen(
    candidates: &mut [CandidateRecord],
    (before, after): (&PlateView, &PlateView),
    plan: Option<&PlateView>,
) {
    for candidate in candidates.iter_mut().filter(|c| c.skipped.is_none()) {
        let height = |view: &PlateView| view.footprint_height(&candidate.brick);
        // Over the plan only a footprint of more than one cell ([`super::rise::Rise::measure`]).
        let planned = plan
            .filter(|_| candidate.brick.cells().nth(1).is_some())
            .and_then(height);
        let risen = height(after)
            .zip(height(before))
            .is_some_and(|(after, before)| rose(before, after, planned, MIN_RISE));
        if !risen {
            candidate.skipped = Some(Skip::DidNotRise);
        } else if candidate.fit.is_some_and(|fit| fit <= 0.0) {
            // Its footprint rose, but to no height its top would read: the plate deep in the
            // slot between two tall bricks, seen past one of them in one keyframe and not the
            // other.
            candidate.skipped = Some(Skip::DidNotRiseToTop);
        }
    }
}

/// Whether the candidate `taken` (if any) is confirmed as a brick: the twin's render of it
/// matches well and twice as well as the plan's without it, or far better than that.
pub(crate) fn confirmed(
    verifier: &mut TwinVerifier,
    taken: Option<Scored>,
    candidates: &[CandidateRecord],
    context: &StepContext,
    observed: &Observed,
) -> bool {
    taken.is_some_and(|(i, score)| {
        score > DEPTH_ONLY_FLOOR && {
            let unchanged = verifier.unchanged_score(context.plan, candidates[i].brick.z, observed);
            unchanged < UNCHANGED_FRACTION * score
                || score > DEPTH_ONLY_SCORE && unchanged < UNCHANGED_HALF * score
        }
    })
}
