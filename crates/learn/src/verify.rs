//! Stage 3: simulation verification. The twin renders the plan verified so far with a candidate
//! added, from the recording's calibration, under nominal light and without sensor noise; the
//! verifier network scores that render against the observed keyframe, patch against patch.

use burn::tensor::{Tensor, TensorData};
use lego::{Brick, Structure};
use twin::{Camera, GBuffer, RecordingInfo, RenderOptions, Renderer, RgbdFrame, Scene};
use vision::patch::PATCH_SIZE;
use vision::{Verifier, VerifierInput};

use crate::observe::Small;
use crate::patch::{Patch, window};

/// The twin and the verifier network, ready to score candidates.
pub struct TwinVerifier {
    net: Verifier,
    camera: Camera,
    renderer: Renderer,
    g: GBuffer,
    frame: RgbdFrame,
}

impl TwinVerifier {
    /// A verifier for a recording described by `info`.
    pub fn new(net: Verifier, info: &RecordingInfo) -> TwinVerifier {
        TwinVerifier {
            net,
            camera: info.camera,
            renderer: Renderer::new(),
            g: GBuffer::default(),
            frame: RgbdFrame::default(),
        }
    }

    /// Renders `structure` through `camera` into the verifier's frame, noise-free.
    fn render(&mut self, structure: &Structure, camera: &Camera) {
        let scene = Scene::of_structure(structure);
        self.renderer.render_clean(
            &scene,
            camera,
            &mut self.g,
            &mut self.frame,
            RenderOptions::default(),
        );
    }

    /// The twin's patch of `plan` with `candidate` added, at `origin`: only the part of the image
    /// that sees the patch is rendered.
    pub fn twin_patch(&mut self, plan: &Structure, candidate: &Brick, origin: [u32; 2]) -> Patch {
        let mut structure = plan.clone();
        structure.bricks.push(candidate.clone());
        let [u0, v0, u1, v1] = window(&self.camera, origin);
        let crop = Camera {
            intrinsics: self
                .camera
                .intrinsics
                .cropped(u0, v0, (u1 - u0).max(1), (v1 - v0).max(1)),
            pose: self.camera.pose,
        };
        self.render(&structure, &crop);
        Patch::cut(&self.frame, [u0, v0], &self.camera, origin)
    }

    /// The similarity s in [0, 1] of `plan` with `candidate` added to the `observed` patch.
    pub fn score(&mut self, plan: &Structure, candidate: &Brick, observed: &Patch) -> f32 {
        let twin = self.twin_patch(plan, candidate, observed.origin);
        let device = vision::device();
        let tensor = |values: &[f32], channels: usize| {
            Tensor::from_data(
                TensorData::new(values.to_vec(), [1, channels, PATCH_SIZE, PATCH_SIZE]),
                &device,
            )
        };
        let input = VerifierInput {
            observed_colour: tensor(observed.colour(), 3),
            observed_depth: tensor(observed.height(), 1),
            twin_colour: tensor(twin.colour(), 3),
            twin_depth: tensor(twin.height(), 1),
        };
        let s: Vec<f32> = self
            .net
            .similarity(input)
            .into_data()
            .try_into_vec::<f32>()
            .expect("f32 output");
        s[0]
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
        self.render(&structure, &small);
        Small::of(&self.frame, 1)
    }
}
