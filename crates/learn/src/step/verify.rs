//! Stage 3: simulation verification. The twin renders the plan verified so far with a candidate
//! added, from the recording's calibration, under nominal light and without sensor noise; the
//! verifier network scores that render against the observed keyframe, patch against patch (the
//! patches vision's networks are trained on: [`vision::patch`]), the observation rectified two
//! ways ([`Observed`]). Candidates are verified in order, a batch at a time, until one passes
//! δ_s ([`in_order`]).

use glam::DVec3;
use lego::catalogue::STUD_PITCH;
use lego::{Brick, Structure};
use rgbd::{Camera, RecordingInfo, RgbdFrame};
use twin::Renderer;
use vision::patch::{Crop, PATCH_STUDS, PIXELS_PER_STUD, PlateView, Surroundings};
use vision::{Comparison, Verifier};

use super::context::StepContext;
use super::propose::fit_weight;
use super::room_light::RoomLight;
use crate::learned::CandidateRecord;
use crate::thumbnail::Thumbnail;

/// An observed keyframe's window as the verifier reads it, rectified through two registrations
/// of the camera: the plate-wide one ([`vision::patch::register`], as the networks' training
/// data were) and the one refined on the window ([`TwinVerifier::plan_patch_registered`]). A
/// score is the mean of the network's over the two, because each alone fails where the other
/// holds: the plate-wide one leaves a window nine layers up a third of a stud off (a turn of
/// the camera, its focal length), and a brick there scores near 0 in every colour; the refined
/// one, matched on colour, can take a tall tower's shaded side for its top, and a brick pressed
/// onto a tower of its colour, seen half a stud off, scores below a shorter one inside it.
pub struct Observed {
    /// Through the plate-wide registration.
    pub plate: PlateView,
    /// Through the registration refined on the window: the one the depth is read through (the
    /// top's colour is read from the image, through the same camera: [`super::top_pixels`]).
    pub window: PlateView,
}

impl Observed {
    /// The plate cell at the window's minimum corner.
    pub fn origin(&self) -> [u32; 2] {
        self.window.origin
    }
}

/// The twin and the verifier network, ready to score candidates.
pub struct TwinVerifier {
    net: Verifier,
    camera: Camera,
    surroundings: Surroundings,
    light: RoomLight,
    renderer: Renderer,
}

impl TwinVerifier {
    /// A verifier for a recording described by `info`.
    pub fn new(net: Verifier, info: &RecordingInfo) -> TwinVerifier {
        TwinVerifier {
            net,
            camera: info.camera,
            surroundings: Surroundings::default(),
            light: RoomLight::default(),
            renderer: Renderer::new(),
        }
    }

    /// Draws the twin's plate as `surroundings` have it from now on (the colour the recording's
    /// first keyframe shows).
    pub fn set_surroundings(&mut self, surroundings: Surroundings) {
        self.light.set_plate(surroundings.plate_albedo);
        self.surroundings = surroundings;
    }

    /// The room's light, to record a brick read.
    pub(crate) fn light_mut(&mut self) -> &mut RoomLight {
        &mut self.light
    }

    /// The camera the twin renders through (the plate-wide registration).
    pub(crate) fn camera(&self) -> &Camera {
        &self.camera
    }

    /// The similarity s in [0, 1] to the `observed` view of `plan` with each of `candidates`
    /// added (one batch through the network).
    pub fn scores(
        &mut self,
        plan: &Structure,
        candidates: &[&Brick],
        observed: &Observed,
    ) -> Vec<f32> {
        let twins = candidates
            .iter()
            .map(|candidate| (self.patch(plan, candidate, observed.origin()), candidate.z))
            .collect();
        self.similarities(twins, observed)
    }

    /// The similarity s in [0, 1] to the `observed` view of `plan` itself, nothing added, its
    /// heights taken relative to `layer` as a brick's there would be: how well the observation
    /// is explained without a new brick.
    pub fn unchanged_score(&mut self, plan: &Structure, layer: u32, observed: &Observed) -> f32 {
        let twin = self.plan_patch(plan, observed.origin());
        self.similarities(vec![(twin, layer)], observed)[0]
    }

    /// The network's similarity of each twin view to `observed`, its heights taken relative to
    /// the layer beside it: the mean over the observation's two views (one batch of both).
    fn similarities(&mut self, twins: Vec<(PlateView, u32)>, observed: &Observed) -> Vec<f32> {
        let n = twins.len();
        let views = [&observed.window, &observed.plate];
        let comparisons: Vec<Comparison> = views
            .iter()
            .flat_map(|view| {
                twins.iter().map(|(twin, layer)| Comparison {
                    observed: view,
                    twin,
                    layer: *layer,
                })
            })
            .collect();
        let s = self.net.score(&comparisons);
        let per_view = views.len() as f32;
        (0..n)
            .map(|i| s.iter().skip(i).step_by(n).sum::<f32>() / per_view)
            .collect()
    }

    /// The twin's view of the window at `origin` of `plan` with `brick` added.
    pub fn patch(&mut self, plan: &Structure, brick: &Brick, origin: [u32; 2]) -> PlateView {
        let mut structure = plan.clone();
        structure.bricks.push(brick.clone());
        self.plan_patch(&structure, origin)
    }

    /// The twin's render of `plan` with `brick` added, of the part of the image that sees the
    /// window at `origin`, and where that part lies.
    pub fn crop(&mut self, plan: &Structure, brick: &Brick, origin: [u32; 2]) -> (RgbdFrame, Crop) {
        let mut structure = plan.clone();
        structure.bricks.push(brick.clone());
        vision::patch::twin_crop(
            &structure,
            &self.camera,
            &self.surroundings,
            origin,
            &mut self.renderer,
        )
    }

    /// The twin's view of the window at `origin` of `plan`.
    pub fn plan_patch(&mut self, plan: &Structure, origin: [u32; 2]) -> PlateView {
        vision::patch::twin_patch(
            plan,
            &self.camera,
            &self.surroundings,
            origin,
            &mut self.renderer,
        )
    }

    /// The twin's view of the window at `origin` of `plan` and the camera the `observed` frame
    /// of that state is best unprojected through there: the calibration with its image moved
    /// to where the observation shows what the twin draws ([`vision::patch::register_image`],
    /// searched around where `guess` shows the window's middle), or `None` where the images do
    /// not correlate well enough (`guess` stands).
    pub fn plan_patch_registered(
        &mut self,
        plan: &Structure,
        origin: [u32; 2],
        observed: &RgbdFrame,
        guess: &Camera,
    ) -> (PlateView, Option<Camera>) {
        let (frame, crop) = vision::patch::twin_crop(
            plan,
            &self.camera,
            &self.surroundings,
            origin,
            &mut self.renderer,
        );
        let view = PlateView::of_crop(
            &frame,
            crop,
            &self.camera,
            origin,
            PATCH_STUDS,
            PIXELS_PER_STUD,
        );
        let middle = |o: u32| (f64::from(o) + PATCH_STUDS as f64 / 2.0) * STUD_PITCH;
        let centre = DVec3::new(middle(origin[0]), middle(origin[1]), 0.0);
        let shift = guess
            .project(centre)
            .zip(self.camera.project(centre))
            .and_then(|((gu, gv, _), (tu, tv, _))| {
                vision::patch::register_image(observed, &frame, crop, [gu - tu, gv - tv])
            });
        let camera = shift.map(|shift| vision::patch::shifted_image(&self.camera, shift));
        (view, camera)
    }

    /// A thumbnail of the whole view of `plan` with `brick` added (an eighth of the size).
    pub fn view(&mut self, plan: &Structure, brick: &Brick) -> Thumbnail {
        let mut structure = plan.clone();
        structure.bricks.push(brick.clone());
        let k = self.camera.intrinsics;
        let small = Camera {
            intrinsics: k.scaled(k.width / 8, k.height / 8),
            pose: self.camera.pose,
        };
        Thumbnail::of(
            &vision::patch::render_twin(&structure, &small, &self.surroundings, &mut self.renderer),
            1,
        )
    }
}

/// `brick`'s index among `candidates` (added, like candidate `like` otherwise) and its
/// verification score (verified now if it was not).
pub(crate) fn scored(
    verifier: &mut TwinVerifier,
    candidates: &mut Vec<CandidateRecord>,
    brick: Brick,
    like: usize,
    context: &StepContext,
    observed: &Observed,
) -> Scored {
    let index = match candidates.iter().position(|c| c.brick == brick) {
        Some(i) => i,
        None => {
            candidates.push(CandidateRecord {
                brick,
                skipped: None,
                score: None,
                ..candidates[like].clone()
            });
            candidates.len() - 1
        }
    };
    let candidate = &mut candidates[index];
    candidate.skipped = None;
    if candidate.score.is_none() {
        candidate.score = Some(verifier.scores(context.plan, &[&candidate.brick], observed)[0]);
    }
    (index, candidate.score.expect("verified"))
}

/// Candidates verified together (the network runs on a batch; the paper's rule, the first above
/// δ_s in ranking order, is kept by scanning each batch in order).
pub(crate) const VERIFY_BATCH: usize = 6;
/// A candidate above δ_s gives way to a later one above δ_s that explains where the depth rose
/// by more than this much better ([`super::rise::Rise::fit`]): a brick covering part of the one placed (a
/// 1x2 where a 2x2 went) can look like it to the verifier, and the heads may prefer it; and
/// to one verified with it that explains it about as well (within this much) and scores higher.
pub(crate) const FIT_MARGIN: f32 = 0.1;

/// A candidate's index and its verification score.
pub(crate) type Scored = (usize, f32);

/// Whether a candidate above δ_s with fit and score `new` is taken over the one above δ_s so
/// far, `old`: it explains the rise better by more than [`FIT_MARGIN`], or about as well and
/// scores higher.
fn preferred(new: (f32, f32), old: (f32, f32)) -> bool {
    let ((new_fit, new_score), (old_fit, old_score)) = (new, old);
    new_fit > old_fit + FIT_MARGIN || (new_fit >= old_fit - FIT_MARGIN && new_score > old_score)
}

/// Verifies the placeable `candidates` in order, a batch at a time, until one scores above δ_s,
/// then only those that explain the rise better than it by [`FIT_MARGIN`]. Returns the one
/// taken above δ_s, if any (of those above, the one that explains the rise best, then scores
/// best: [`FIT_MARGIN`]), and the one taken otherwise: the best score weighted by how well the
/// candidate explains the rise ([`fit_weight`]). The score alone lets a 1x2 scoring 0.89 beat
/// the 2x2 placed at 0.87, which explains the rise twice as well; weighting by the whole
/// confidence instead (the heads' class confidences too) decides colour worse: the verifier
/// tells colours apart better than the heads do.
pub(crate) fn in_order(
    verifier: &mut TwinVerifier,
    candidates: &mut [CandidateRecord],
    context: &StepContext,
    observed: &Observed,
) -> (Option<Scored>, Option<Scored>) {
    let fit = |c: &CandidateRecord| c.fit.unwrap_or(0.0);
    let mut queue: Vec<usize> = (0..candidates.len())
        .filter(|&i| candidates[i].skipped.is_none())
        .collect();
    let mut accepted: Option<Scored> = None;
    let mut best: Option<(Scored, f32)> = None;
    while !queue.is_empty() {
        let chunk: Vec<usize> = queue.drain(..queue.len().min(VERIFY_BATCH)).collect();
        let bricks: Vec<&Brick> = chunk.iter().map(|&i| &candidates[i].brick).collect();
        let scores = verifier.scores(context.plan, &bricks, observed);
        for (&i, s) in chunk.iter().zip(scores) {
            candidates[i].score = Some(s);
            let weighted = s * fit_weight(&candidates[i]);
            if best.is_none_or(|(_, w)| weighted > w) {
                best = Some(((i, s), weighted));
            }
            let over = |(a, score): Scored| {
                preferred((fit(&candidates[i]), s), (fit(&candidates[a]), score))
            };
            if s > context.options.delta_s && accepted.is_none_or(over) {
                accepted = Some((i, s));
            }
        }
        if let Some((a, _)) = accepted {
            let bar = fit(&candidates[a]) + FIT_MARGIN;
            queue.retain(|&i| fit(&candidates[i]) > bar);
        }
    }
    (accepted, best.map(|(scored, _)| scored))
}

#[cfg(test)]
mod tests {
    use super::*;
    use lego::{BrickKind, Colour, Orientation, Plate};

    #[test]
    fn a_score_is_the_mean_over_the_observations_two_views() {
        let plate = Plate::STANDARD;
        let camera = Camera::default_for(plate);
        let info = RecordingInfo::new(camera, 30.0, 1, plate);
        let net = vision::Networks::initial(7).verifier;
        let mut verifier = TwinVerifier::new(net, &info);
        let plan = Structure::new(plate, Vec::new());
        let origin = [16, 16];
        let placed = Brick::new(BrickKind::B2x4, Colour::Red, 20, 20, 1, Orientation::AlongY);
        let other = Brick::new(
            BrickKind::B1x2,
            Colour::Blue,
            18,
            22,
            1,
            Orientation::AlongX,
        );
        // Two views unlike each other: the plan with the brick and the plan with another.
        let (a, b) = (
            verifier.patch(&plan, &placed, origin),
            verifier.patch(&plan, &other, origin),
        );
        let mut score = |plate: &PlateView, window: &PlateView| {
            let observed = Observed {
                plate: plate.clone(),
                window: window.clone(),
            };
            verifier.scores(&plan, &[&placed, &other], &observed)
        };
        let (both_a, both_b, mixed) = (score(&a, &a), score(&b, &b), score(&a, &b));
        assert_ne!(both_a, both_b);
        for k in 0..2 {
            assert!((mixed[k] - (both_a[k] + both_b[k]) / 2.0).abs() < 1e-5);
        }
        // Each candidate keeps its own score in the batch.
        let alone = verifier.scores(
            &plan,
            &[&other],
            &Observed {
                plate: a.clone(),
                window: b,
            },
        );
        assert!((alone[0] - mixed[1]).abs() < 1e-5);
    }

    #[test]
    fn above_delta_s_the_brick_that_explains_the_rise_wins_then_the_better_score() {
        // The pyramid's 2x4 (fit 0.875) after the 1x4 covering half of it (0.57, scored 0.98).
        assert!(preferred((0.875, 0.96), (0.57, 0.98)));
        assert!(!preferred((0.57, 0.98), (0.875, 0.96)));
        // The human's 1x8 and the 1x6 inside it, explaining the rise as well: the score decides.
        assert!(preferred((0.75, 0.968), (0.75, 0.961)));
        assert!(!preferred((0.75, 0.961), (0.75, 0.968)));
        assert!(preferred((0.70, 0.99), (0.75, 0.96)));
    }
}
