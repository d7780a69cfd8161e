//! Synthetic human demonstrations: a person builds a plan brick by brick under the recording
//! camera, seen through the sensor model.
//!
//! A [`Demonstration`] is fixed by the plan and [`DemoOptions`] (seed included): its timeline,
//! skin tone, the recording camera's calibration error, the room's light and the sensor noise.
//! Frames are made on demand — [`Demonstration::frames`] streams them in order with bounded
//! memory, [`Demonstration::frame`] makes any one — and the same seed gives the same frames.

mod hand;
mod script;

pub use hand::Hand;
pub use script::{Behaviour, Moment, Phase, Script};

use lego::Structure;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::render::{GBuffer, RenderOptions, Renderer};
use crate::scene::{BrickInstance, Lighting, Scene, Surface};
use crate::sensor::{SensorModel, SensorProfile, SimToReal};
use rgbd::camera::Camera;
use rgbd::frame::RgbdFrame;

/// Everything that shapes a demonstration besides the plan.
#[derive(Clone, Debug, PartialEq)]
pub struct DemoOptions {
    /// Seed of every random choice.
    pub seed: u64,
    /// Frames per second.
    pub fps: f64,
    /// The calibrated camera (its intrinsics set the image size).
    pub calibration: Camera,
    /// The sensor and room profile.
    pub profile: SensorProfile,
    /// How the person moves.
    pub behaviour: Behaviour,
}

impl DemoOptions {
    /// The defaults for a plan on `plate`: seed 0, 10 frames/s, the default L515 set-up at
    /// 640x480, the default profile and behaviour.
    pub fn new(plate: lego::Plate) -> DemoOptions {
        DemoOptions {
            seed: 0,
            fps: 10.0,
            calibration: Camera::default_for(plate),
            profile: SensorProfile::default(),
            behaviour: Behaviour::default(),
        }
    }
}

/// The truth about one frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameLabel {
    /// Frame number.
    pub index: usize,
    /// Time since the recording started, seconds.
    pub time_s: f64,
    /// What the person is doing.
    pub phase: Phase,
    /// Bricks on the plate: the frame shows the first `step` steps of the plan built.
    pub step: usize,
    /// The step whose brick is in the hand, if any.
    pub carrying: Option<usize>,
    /// Whether any part of the hand or forearm is in view.
    pub hand_visible: bool,
}

/// One recorded frame with its truth.
#[derive(Clone, Debug, PartialEq)]
pub struct DemoFrame {
    /// What the camera delivered.
    pub rgbd: RgbdFrame,
    /// The truth.
    pub label: FrameLabel,
}

/// A person building a plan, ready to be filmed.
#[derive(Clone, Debug)]
pub struct Demonstration {
    structure: Structure,
    options: DemoOptions,
    script: Script,
    hand: Hand,
    real: SimToReal,
    sensor: SensorModel,
    frames: usize,
}

impl Demonstration {
    /// The demonstration of `structure` built in plan order.
    pub fn new(structure: &Structure, options: DemoOptions) -> Demonstration {
        let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
        let script = Script::plan(structure, &options.behaviour, &mut rng);
        let hand = Hand::with_tone(rng.random_range(0.0..1.0));
        let real = SimToReal::sample(
            &options.profile,
            &options.calibration,
            &Lighting::nominal(),
            options.seed,
        );
        let sensor = SensorModel::new(options.profile.clone(), options.seed);
        let frames = (script.duration() * options.fps).ceil().max(1.0) as usize;
        Demonstration {
            structure: structure.clone(),
            options,
            script,
            hand,
            real,
            sensor,
            frames,
        }
    }

    /// The plan being demonstrated.
    pub fn structure(&self) -> &Structure {
        &self.structure
    }

    /// The options it was made with.
    pub fn options(&self) -> &DemoOptions {
        &self.options
    }

    /// The camera as calibrated (what a recording states and what the twin renders with).
    pub fn calibration(&self) -> &Camera {
        &self.options.calibration
    }

    /// The camera and light that actually record (calibration error and room light included).
    pub fn real(&self) -> &SimToReal {
        &self.real
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.frames
    }

    /// True when there are no frames (never: a demonstration has at least one).
    pub fn is_empty(&self) -> bool {
        self.frames == 0
    }

    /// Time of frame `index`, seconds.
    pub fn time_of(&self, index: usize) -> f64 {
        index as f64 / self.options.fps
    }

    /// The timeline state at frame `index`.
    pub fn moment(&self, index: usize) -> Moment {
        self.script.at(self.time_of(index))
    }

    /// The real scene at frame `index`: the placed bricks, the hand and the brick it carries,
    /// under the room's light.
    pub fn scene(&self, index: usize) -> Scene {
        let moment = self.moment(index);
        let mut scene = Scene::of_structure(&self.structure.prefix(moment.placed));
        scene.lighting = self.real.lighting;
        if let Some((step, corner)) = moment.carried {
            let b = &self.structure.bricks[step];
            scene.bricks.push(BrickInstance::at_cell_corner(
                b.kind,
                b.ori,
                b.colour,
                corner,
                step as u32,
            ));
        }
        if let Some((pinch, half_width)) = moment.hand {
            scene.hand = self.hand.primitives(pinch, half_width);
        }
        scene
    }

    /// Renders frame `index` (with a fresh renderer: for many frames use
    /// [`Demonstration::frames`], or [`Demonstration::frame_with`] with one renderer per thread).
    pub fn frame(&self, index: usize) -> DemoFrame {
        let mut renderer = Renderer::new();
        let mut g = GBuffer::default();
        self.frame_with(index, &mut renderer, &mut g, RenderOptions::default())
    }

    /// Every frame in order, rendered one at a time.
    pub fn frames(&self) -> impl Iterator<Item = DemoFrame> + '_ {
        let mut renderer = Renderer::new();
        let mut g = GBuffer::default();
        (0..self.frames)
            .map(move |i| self.frame_with(i, &mut renderer, &mut g, RenderOptions::default()))
    }

    /// Renders frame `index` reusing `renderer` (which keeps the fixed camera's ground between
    /// frames) and the buffer `g`; with `options.parallel` off, the calling thread does all the
    /// work, for callers that make frames in parallel.
    pub fn frame_with(
        &self,
        index: usize,
        renderer: &mut Renderer,
        g: &mut GBuffer,
        options: RenderOptions,
    ) -> DemoFrame {
        let scene = self.scene(index);
        renderer.render_into(&scene, &self.real.camera, g, options);
        let mut rgbd = RgbdFrame::default();
        let time_s = self.time_of(index);
        self.sensor
            .apply(g, index as u64, time_s, &mut rgbd, options);
        let moment = self.moment(index);
        let hand_code = Surface::Hand.code();
        DemoFrame {
            rgbd,
            label: FrameLabel {
                index,
                time_s,
                phase: moment.phase,
                step: moment.placed,
                carrying: moment.carried.map(|(step, _)| step),
                hand_visible: g.samples.iter().any(|s| s.surface == hand_code),
            },
        }
    }
}
