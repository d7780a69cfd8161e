//! Stage 3: simulation verification. The twin renders the plan verified so far with a candidate
//! added, from the recording's calibration, under nominal light and without sensor noise; the
//! verifier network scores that render against the observed keyframe, patch against patch (the
//! patches vision's networks are trained on: [`vision::patch`], [`vision::dataset::twin_patch`]),
//! the observation rectified two ways ([`Observed`]).

use burn::tensor::{Tensor, TensorData};
use glam::DVec3;
use lego::catalogue::STUD_PITCH;
use lego::{Brick, Structure};
use twin::{Camera, RecordingInfo, Renderer, RgbdFrame};
use vision::patch::{PATCH_SIZE, PATCH_STUDS, PIXELS_PER_STUD, PlateView};
use vision::verify::relative_heights;
use vision::{Verifier, VerifierInput};

use crate::observe::Small;

/// An observed keyframe's window as the verifier reads it, rectified through two registrations
/// of the camera: the plate-wide one ([`vision::patch::register`], as the networks' training
/// data were) and the one refined on the window ([`TwinVerifier::plan_patch_registered`]). A
/// score is the mean of the network's over the two. Each alone loses trials the other learns:
/// the plate-wide one leaves a window nine layers up a third of a stud off (a turn of the
/// camera, its focal length), and the human's yellow hands there scored under 0.02 in every
/// colour (seed-0 trial 1335302730827994718); the refined one, matched on colour, can take a
/// tall tower's shaded side for its top, and a red 1x8 pressed onto a red tower, seen half a
/// stud off, scored 0.29 to a 1x6's 0.97 (seed-0 trial 1557079817353284272).
pub struct Observed {
    /// Through the plate-wide registration.
    pub plate: PlateView,
    /// Through the registration refined on the window: the one the depth and the top's colour
    /// are read through.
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
    renderer: Renderer,
}

impl TwinVerifier {
    /// A verifier for a recording described by `info`.
    pub fn new(net: Verifier, info: &RecordingInfo) -> TwinVerifier {
        TwinVerifier {
            net,
            camera: info.camera,
            renderer: Renderer::new(),
        }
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
        let (mut colour, mut height) = (Vec::new(), Vec::new());
        let (mut observed_colour, mut observed_height) = (Vec::new(), Vec::new());
        for view in views {
            for (twin, layer) in &twins {
                colour.extend_from_slice(&twin.colour);
                height.extend(relative_heights(&twin.height, *layer));
                observed_colour.extend_from_slice(&view.colour);
                observed_height.extend(relative_heights(&view.height, *layer));
            }
        }
        let batch = views.len() * n;
        let device = vision::device();
        let tensor = |values: Vec<f32>, channels: usize| {
            Tensor::from_data(
                TensorData::new(values, [batch, channels, PATCH_SIZE, PATCH_SIZE]),
                &device,
            )
        };
        let input = VerifierInput {
            observed_colour: tensor(observed_colour, 3),
            observed_depth: tensor(observed_height, 1),
            twin_colour: tensor(colour, 3),
            twin_depth: tensor(height, 1),
        };
        let s = self
            .net
            .similarity(input)
            .into_data()
            .try_into_vec::<f32>()
            .expect("f32 output");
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

    /// The twin's view of the window at `origin` of `plan`.
    pub fn plan_patch(&mut self, plan: &Structure, origin: [u32; 2]) -> PlateView {
        vision::dataset::twin_patch(plan, &self.camera, origin, &mut self.renderer)
    }

    /// The twin's view of the window at `origin` of `plan` and the camera the `observed` frame
    /// of that state is best unprojected through there: the calibration with its image moved
    /// to where the observation shows what the twin draws ([`vision::patch::register_image`],
    /// searched around where `guess` shows the window's middle), or `guess` itself where the
    /// images do not correlate well enough.
    pub fn plan_patch_registered(
        &mut self,
        plan: &Structure,
        origin: [u32; 2],
        observed: &RgbdFrame,
        guess: &Camera,
    ) -> (PlateView, Camera) {
        let (frame, crop) =
            vision::dataset::twin_crop(plan, &self.camera, origin, &mut self.renderer);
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
        let camera = shift.map_or(*guess, |shift| {
            vision::patch::shifted_image(&self.camera, shift)
        });
        (view, camera)
    }

    /// A thumbnail of the whole view of `plan` with `brick` added (an eighth of the size).
    pub fn view(&mut self, plan: &Structure, brick: &Brick) -> Small {
        let mut structure = plan.clone();
        structure.bricks.push(brick.clone());
        let k = self.camera.intrinsics;
        let small = Camera {
            intrinsics: k.scaled(k.width / 8, k.height / 8),
            pose: self.camera.pose,
        };
        Small::of(
            &vision::dataset::render_twin(&structure, &small, &mut self.renderer),
            1,
        )
    }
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
        let net = crate::candidates::Networks::initial(7).verifier;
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
}
