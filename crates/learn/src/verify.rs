//! Stage 3: simulation verification. The twin renders the plan verified so far with a candidate
//! added, from the recording's calibration, under nominal light and without sensor noise; the
//! verifier network scores that render against the observed keyframe, patch against patch (the
//! patches vision's networks are trained on: [`vision::patch`], [`vision::dataset::twin_patch`]).

use burn::tensor::{Tensor, TensorData};
use lego::{Brick, Structure};
use twin::{Camera, RecordingInfo, Renderer};
use vision::patch::{PATCH_SIZE, PlateView};
use vision::verify::relative_heights;
use vision::{Verifier, VerifierInput};

use crate::observe::Small;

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
        observed: &PlateView,
    ) -> Vec<f32> {
        let n = candidates.len();
        let (mut colour, mut height, mut observed_height) = (Vec::new(), Vec::new(), Vec::new());
        for candidate in candidates {
            let twin = self.patch(plan, candidate, observed.origin);
            colour.extend_from_slice(&twin.colour);
            height.extend(relative_heights(&twin.height, candidate.z));
            observed_height.extend(relative_heights(&observed.height, candidate.z));
        }
        let device = vision::device();
        let tensor = |values: Vec<f32>, channels: usize| {
            Tensor::from_data(
                TensorData::new(values, [n, channels, PATCH_SIZE, PATCH_SIZE]),
                &device,
            )
        };
        let input = VerifierInput {
            observed_colour: tensor(observed.colour.repeat(n), 3),
            observed_depth: tensor(observed_height, 1),
            twin_colour: tensor(colour, 3),
            twin_depth: tensor(height, 1),
        };
        self.net
            .similarity(input)
            .into_data()
            .try_into_vec::<f32>()
            .expect("f32 output")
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
