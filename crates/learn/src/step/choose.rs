//! How the networks' methods choose a step's brick: the stages in order, each a call — where
//! the scene changed, what the camera and the heads read there, the proposals, and for SaLfD
//! verification in the twin, the duels in shape and the colour from the top.

use lego::Brick;
use rgbd::{Camera, RecordingInfo};
use vision::patch::{PATCH_STUDS, PIXELS_PER_STUD, PlateView};
use vision::ranking::RankingConfig;
use vision::{HeadOutputs, Networks};

use super::colour;
use super::context::{StepContext, StepExtractor, StepFinding};
use super::depth_only;
use super::propose;
use super::rise::{ROSE, Rise, saw_past};
use super::rivals;
use super::top_pixels::Sight;
use super::track::{CameraTrack, carried};
use super::verify::{Observed, Scored, TwinVerifier, in_order};
use crate::keyframes::Keyframe;
use crate::learned::CandidateRecord;
use crate::options::Method;

/// Why a step found a change and took no brick: every candidate was skipped.
const NONE_PLACEABLE: &str = "every candidate collides, floats or goes under a brick";

/// Why a step whose colour image changed took no brick: no stud cell changed.
const UNPLACED: &str =
    "the colour image changed, but no stud cell on the plate changed by half a layer or a colour";

/// Where a step's window lies, or why it has none.
enum Window {
    /// The window's minimum corner cell.
    At([u32; 2]),
    /// Nothing changed that the method trusts: no step.
    Unchanged,
    /// The colour image changed and no stud cell did: a step that is not learned.
    Unplaced,
}

/// The networks' steps: extraction and ranking, then the top valid candidate (LfD) or the first
/// verified one (SaLfD).
///
/// Observed keyframes are rectified through the calibration refined against the twin
/// ([`vision::patch::register`]), as the networks' training data is: on each keyframe, against
/// the first keyframe's state ([`CameraTrack`]: a camera knocked during the recording is
/// followed).
pub struct NetworkSteps {
    nets: Networks,
    ranking: RankingConfig,
    verifier: Option<TwinVerifier>,
    /// The keyframes' cameras, from the first keyframe on.
    track: Option<CameraTrack>,
}

/// What the camera and the extractor showed of one step, around where it changed.
struct Seen {
    /// The extractor's heads on the keyframes' patches.
    heads: HeadOutputs,
    /// The twin's view of the plan so far there (SaLfD): what each cell's top is, without the
    /// sensor's offsets (a rise is measured against it too, and the duels predict from it).
    plan_view: Option<PlateView>,
    /// The cameras the keyframes before and after are read through for depth: the calibration
    /// registered against the twin on this window (SaLfD), which the plate-wide registration
    /// leaves up to a third of a stud off (a turn of the camera, its focal length).
    observing: [Camera; 2],
    /// The keyframe before, through `observing`.
    before: PlateView,
    /// The keyframe after, through both registrations.
    observed: Observed,
    /// Where the depth rose.
    rise: Rise,
}

impl NetworkSteps {
    /// Steps read by `nets` for a recording described by `info`, verified for SaLfD.
    pub fn new(nets: Networks, info: &RecordingInfo, method: Method) -> NetworkSteps {
        let verifier =
            (method == Method::Salfd).then(|| TwinVerifier::new(nets.verifier.clone(), info));
        NetworkSteps {
            nets,
            ranking: RankingConfig {
                radius_z: 2,
                top_k: usize::MAX,
                ..RankingConfig::default()
            },
            verifier,
            track: None,
        }
    }

    /// The cameras `before` and `after` are read through, registered plate-wide (the
    /// calibration itself before the first keyframe is seen).
    fn cameras(
        &mut self,
        before: &Keyframe,
        after: &Keyframe,
        info: &RecordingInfo,
    ) -> [Camera; 2] {
        match self.track.as_mut() {
            Some(track) => [track.camera(before), track.camera(after)],
            None => [info.camera; 2],
        }
    }

    /// Where the window around what changed between the keyframes lies, if anything changed
    /// that the method trusts.
    fn locate(
        &self,
        (before, after): (&Keyframe, &Keyframe),
        [camera_before, camera_after]: &[Camera; 2],
        context: &StepContext,
    ) -> Window {
        if self.verifier.is_none() && context.change.is_none() {
            // Without verification only a change in colour is trusted to be a brick.
            return Window::Unchanged;
        }
        let (frames, cameras) = ((&before.rgbd, &after.rgbd), [camera_before, camera_after]);
        let plate = context.info.plate;
        let changed =
            vision::patch::changed_cells(frames.0, frames.1, cameras, plate).or_else(|| {
                // The colour image changed and no cell by half a layer: a brick pressed onto one
                // of its colour that reads low on one that read high rose by less.
                context.change?;
                vision::patch::risen_cells(frames.0, frames.1, cameras, plate, ROSE)
            });
        match (changed, context.change) {
            (Some(cells), _) => Window::At(cells.origin),
            (None, Some(_)) => Window::Unplaced,
            (None, None) => Window::Unchanged,
        }
    }

    /// What the keyframes show in the window at `origin`: the networks read them as they were
    /// trained to, through the plate-wide registration; the depth is read through the window's.
    fn see(
        &mut self,
        origin: [u32; 2],
        (before, after): (&Keyframe, &Keyframe),
        [camera_before, camera_after]: [Camera; 2],
        context: &StepContext,
    ) -> Seen {
        let view =
            |frame, camera| PlateView::of(frame, camera, origin, PATCH_STUDS, PIXELS_PER_STUD);
        let (patch_before, patch_after) = (
            view(&before.rgbd, &camera_before),
            view(&after.rgbd, &camera_after),
        );
        let heads = self.nets.extractor.read(&patch_before, &patch_after);
        let (plan_view, window_before) = match self.verifier.as_mut() {
            Some(verifier) => {
                let (view, registered) = verifier.plan_patch_registered(
                    context.plan,
                    origin,
                    &before.rgbd,
                    &camera_before,
                );
                let rules = &context.options.rules;
                (Some(view), registered.filter(|_| rules.window_registration))
            }
            None => (None, None),
        };
        let window_before = window_before.unwrap_or(camera_before);
        let window_after = carried(&window_before, &camera_before, &camera_after);
        let (depth_before, depth_after) = (
            view(&before.rgbd, &window_before),
            view(&after.rgbd, &window_after),
        );
        let rise = Rise::measure(&depth_before, &depth_after, plan_view.as_ref(), |p| {
            saw_past(&after.rgbd, &window_after, p)
        });
        Seen {
            heads,
            plan_view,
            observing: [window_before, window_after],
            before: depth_before,
            observed: Observed {
                plate: patch_after,
                window: depth_after,
            },
            rise,
        }
    }
}

impl StepExtractor for NetworkSteps {
    fn first_keyframe(
        &mut self,
        keyframe: &Keyframe,
        info: &RecordingInfo,
        plan: &lego::Structure,
    ) {
        let mut track = CameraTrack::start(keyframe, info, plan);
        if let Some(verifier) = self.verifier.as_mut() {
            verifier.set_surroundings(track.surroundings(keyframe));
        }
        self.track = Some(track);
    }

    fn extract(
        &mut self,
        before: &Keyframe,
        after: &Keyframe,
        context: &StepContext,
    ) -> Option<StepFinding> {
        let cameras = self.cameras(before, after, context.info);
        let origin = match self.locate((before, after), &cameras, context) {
            Window::At(origin) => origin,
            Window::Unchanged => return None,
            Window::Unplaced => return Some(StepFinding::none(UNPLACED)),
        };
        let seen = self.see(origin, (before, after), cameras, context);
        let ranked = self.ranking.rank(&seen.heads, origin, context.info.plate);
        let mut candidates = propose::from_extractor(&seen.heads, ranked, context);
        if context.change.is_none() && seen.rise.is_empty() {
            // Only the depth changed, and no cell the camera saw in both keyframes rose: depth
            // noise beside a tall structure, not a brick.
            return None;
        }
        if context.options.rules.depth_candidates {
            propose::from_depth(&mut candidates, &seen.heads, &seen.rise, context);
        }
        match self.verifier.as_mut() {
            None => Some(first_placeable(candidates)),
            Some(verifier) => verified(verifier, candidates, &seen, (before, after), context),
        }
    }
}

/// LfD's choice: the first candidate that can be placed.
fn first_placeable(candidates: Vec<CandidateRecord>) -> StepFinding {
    let brick = candidates
        .iter()
        .find(|c| c.skipped.is_none())
        .map(|c| c.brick.clone())
        .ok_or_else(|| NONE_PLACEABLE.to_string());
    StepFinding {
        brick,
        candidates,
        score: None,
        unsure: false,
        twin_view: None,
    }
}

/// SaLfD's choice: the candidates verified in order ([`in_order`]); a change in the depth alone
/// taken only when the twin confirms it ([`depth_only`]); the one taken duels its rivals in
/// shape on the observed depth ([`rivals::won`]: the verifier tells shapes that cover one
/// another apart poorly, a 2x2 where a 1x2 went can score 0.97) and takes the colour its top
/// shows ([`colour::recoloured`]). `None` when no brick was placed after all.
fn verified(
    verifier: &mut TwinVerifier,
    mut candidates: Vec<CandidateRecord>,
    seen: &Seen,
    (before, after): (&Keyframe, &Keyframe),
    context: &StepContext,
) -> Option<StepFinding> {
    let depth_only = context.change.is_none();
    if depth_only {
        depth_only::skip_unrisen(
            &mut candidates,
            (&seen.before, &seen.observed.window),
            seen.plan_view.as_ref(),
        );
    }
    let observed = &seen.observed;
    let (accepted, best) = in_order(verifier, &mut candidates, context, observed);
    let taken = accepted.or(best);
    if depth_only && !depth_only::confirmed(verifier, taken, &candidates, context, observed) {
        return None;
    }
    let Some(mut chosen) = taken else {
        return Some(StepFinding {
            brick: Err(NONE_PLACEABLE.into()),
            candidates,
            score: None,
            unsure: true,
            twin_view: None,
        });
    };
    let mut unsure = accepted.is_none();
    let unsure_of = |(_, score): Scored| score <= context.options.delta_s;
    let duelled = seen
        .plan_view
        .as_ref()
        .filter(|_| context.options.rules.duels && !seen.rise.is_empty())
        .and_then(|plan_view| {
            rivals::won(
                verifier,
                &mut candidates,
                chosen.0,
                (context, &seen.rise),
                (observed, plan_view),
                ((&before.rgbd, &after.rgbd), &seen.observing),
            )
        });
    if let Some(won) = duelled {
        (chosen, unsure) = (won, unsure_of(won));
    }
    let recoloured = context
        .options
        .rules
        .colour_from_top
        .then(|| {
            let seen = Sight::whole(&after.rgbd, &seen.observing[1]);
            colour::recoloured(
                verifier,
                &mut candidates,
                chosen.0,
                context,
                (observed, &seen),
            )
        })
        .flatten();
    if let Some(recoloured) = recoloured {
        (chosen, unsure) = (recoloured, unsure_of(recoloured));
    }
    Some(taken_finding(verifier, candidates, chosen, unsure, context))
}

/// The finding of candidate `chosen` taken, with the twin's render of the plan with it.
fn taken_finding(
    verifier: &mut TwinVerifier,
    candidates: Vec<CandidateRecord>,
    (chosen, score): Scored,
    unsure: bool,
    context: &StepContext,
) -> StepFinding {
    let brick: Brick = candidates[chosen].brick.clone();
    let twin_view = Some(verifier.view(context.plan, &brick));
    StepFinding {
        brick: Ok(brick),
        candidates,
        score: Some(score),
        unsure,
        twin_view,
    }
}
