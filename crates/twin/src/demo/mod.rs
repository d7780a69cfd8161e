//! Synthetic human demonstrations: a person builds a plan brick by brick under the recording
//! camera, seen through the sensor model.
//!
//! A [`Demonstration`] is fixed by the plan and [`DemoOptions`] (seed included): its timeline,
//! skin tone, the recording camera's calibration error, the room's light and the sensor noise.
//! Frames are made on demand — [`Demonstration::frames`] streams them in order with bounded
//! memory, [`Demonstration::frame`] makes any one — and the same seed gives the same frames.

mod colour_sensor;
mod hand;
mod script;

pub use hand::Hand;
pub use script::{Behaviour, Moment, Phase, Script};

use lego::Structure;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::render::{GBuffer, RenderOptions, Renderer};
use crate::scene::{BrickInstance, Scene, Surface};
use crate::sensor::capture::{ColourMap, blur_hand, expose, jpeg_round_trip};
use crate::sensor::{SensorModel, SensorProfile, SimToReal};
use crate::world::{Room, World};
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
    /// The world the set-up is drawn from (plate, table, light, camera placement, optics,
    /// people); where it places the camera, its placement replaces the calibration's pose.
    pub world: World,
}

impl DemoOptions {
    /// The defaults for a plan on `plate`: seed 0, 10 frames/s, the default L515 set-up at
    /// 640x480, the default profile, behaviour and world.
    pub fn new(plate: lego::Plate) -> DemoOptions {
        DemoOptions {
            seed: 0,
            fps: 10.0,
            calibration: Camera::default_for(plate),
            profile: SensorProfile::default(),
            behaviour: Behaviour::default(),
            world: World::default(),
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
    /// Whether any part of the operating hand or forearm is in view (a hand resting still
    /// beside the plate is not it).
    pub hand_visible: bool,
    /// Whether the operating hand or forearm or the brick it carries is in view.
    pub hand_or_brick_visible: bool,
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
    room: Room,
    real: SimToReal,
    /// When (fraction of the recording) the room knocks the camera, and the camera after.
    nudged: Option<(f64, Camera)>,
    colour_map: Option<ColourMap>,
    sensor: SensorModel,
    frames: usize,
}

impl Demonstration {
    /// The demonstration of `structure` built in plan order.
    pub fn new(structure: &Structure, mut options: DemoOptions) -> Demonstration {
        let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
        let room = options.world.draw(structure.plate, options.seed);
        if let Some(pose) = room.camera {
            options.calibration.pose = pose;
        }
        let script = Script::plan(structure, &options.behaviour, room.side, &mut rng);
        let tone: f32 = rng.random_range(0.0..1.0);
        let [light, dark] = room.skin_tone;
        let hand = Hand {
            glove: room.glove,
            sleeve: room.sleeve,
            scale: room.hand_scale,
            yaw: room.side.yaw() + room.yaw_jitter,
            ..Hand::with_tone(light + (dark - light) * tone)
        };
        let real = SimToReal::sample(
            &options.profile,
            &options.calibration,
            &room.lighting,
            options.seed,
        );
        let nudged = room.nudge.map(|n| {
            let pose = real.camera.pose.perturbed(n.offset, n.turn);
            (
                n.at,
                Camera {
                    pose,
                    ..real.camera
                },
            )
        });
        let colour_map = (!room.optics.is_identity())
            .then(|| ColourMap::new(&room.optics, &real.camera.intrinsics));
        let sensor = SensorModel::new(options.profile.clone(), options.seed);
        let frames = (script.duration() * options.fps).ceil().max(1.0) as usize;
        Demonstration {
            structure: structure.clone(),
            options,
            script,
            hand,
            room,
            real,
            nudged,
            colour_map,
            sensor,
            frames,
        }
    }

    /// The set-up drawn from the world.
    pub fn room(&self) -> &Room {
        &self.room
    }

    /// The camera that records frame `index` (the room's nudge included).
    pub fn camera_at(&self, index: usize) -> &Camera {
        match &self.nudged {
            Some((at, camera)) if self.fraction(index) >= *at => camera,
            _ => &self.real.camera,
        }
    }

    /// How far through the recording frame `index` is (0 to 1).
    fn fraction(&self, index: usize) -> f64 {
        index as f64 / self.frames.max(1) as f64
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
        let room = &self.room;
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
        room.dress(&mut scene);
        if let Some((pinch, half_width)) = moment.hand {
            scene.hand = self.hand.primitives(pinch, half_width);
        }
        if let Some(rest) = room.resting {
            let t = self.fraction(index);
            if (rest.from..rest.until).contains(&t) {
                let other = Hand {
                    yaw: self.hand.yaw + std::f32::consts::PI / 7.0,
                    ..self.hand
                };
                // Still, so not blurred with the operating hand's motion, and not the hand
                // whose presence makes a frame an operation's.
                scene.extras.extend(other.primitives(rest.pinch, 0.012));
            }
        }
        scene
    }

    /// The room's exposure at frame `index`: the product of the auto-exposure steps taken by
    /// then, each eased in over a tenth of a second.
    fn exposure_step(&self, index: usize) -> f32 {
        let t = self.time_of(index);
        let duration = self.frames as f64 / self.options.fps;
        self.room
            .exposure_steps
            .iter()
            .map(|&(at, factor)| {
                let eased = ((t - at * duration) / 0.1).clamp(0.0, 1.0) as f32;
                1.0 + (factor - 1.0) * eased
            })
            .product()
    }

    /// How far the hand moved in the image while the shutter was open before frame `index`,
    /// pixels, or zero without blur.
    fn hand_motion(&self, index: usize, camera: &Camera) -> [f32; 2] {
        let shutter = self.room.motion_blur_s;
        let t = self.time_of(index);
        let now = self.script.at(t).hand;
        let before = self.script.at(t - shutter).hand;
        let (Some((a, _)), Some((b, _)), true) = (before, now, shutter > 0.0) else {
            return [0.0; 2];
        };
        match (camera.project(a.as_dvec3()), camera.project(b.as_dvec3())) {
            (Some((u0, v0, _)), Some((u1, v1, _))) => [(u1 - u0) as f32, (v1 - v0) as f32],
            _ => [0.0; 2],
        }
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
        let camera = self.camera_at(index);
        renderer.render_into(&scene, camera, g, options);
        self.capture(index, camera, g);
        let mut rgbd = RgbdFrame::default();
        let time_s = self.time_of(index);
        self.sensor
            .apply(g, index as u64, time_s, &mut rgbd, options);
        if let Some(quality) = self.room.jpeg_quality {
            jpeg_round_trip(&mut rgbd, quality);
        }
        let moment = self.moment(index);
        let hand_code = Surface::Hand.code();
        let carried_code = moment
            .carried
            .map(|(step, _)| Surface::Brick(step as u32).code());
        let hand_visible = g.samples.iter().any(|s| s.surface == hand_code);
        DemoFrame {
            rgbd,
            label: FrameLabel {
                index,
                time_s,
                phase: moment.phase,
                step: moment.placed,
                carrying: moment.carried.map(|(step, _)| step),
                hand_visible,
                hand_or_brick_visible: hand_visible
                    || carried_code.is_some_and(|c| g.samples.iter().any(|s| s.surface == c)),
            },
        }
    }

    /// The colour camera's own effects on a render of frame `index`: exposure steps, the
    /// moving hand's blur, the lens and registration left in colour.
    fn capture(&self, index: usize, camera: &Camera, g: &mut GBuffer) {
        let mut scratch = self.expose_and_blur(index, camera, g);
        if let Some(map) = &self.colour_map {
            map.apply(g, &mut scratch);
        }
    }

    /// Exposure steps and the moving hand's blur on a render of frame `index` from `camera`;
    /// returns the scratch buffer used.
    fn expose_and_blur(&self, index: usize, camera: &Camera, g: &mut GBuffer) -> Vec<[f32; 3]> {
        let gain = self.exposure_step(index);
        if gain != 1.0 {
            expose(g, gain);
        }
        let mut scratch = Vec::new();
        if self.room.motion_blur_s > 0.0 {
            blur_hand(g, self.hand_motion(index, camera), &mut scratch);
        }
        scratch
    }
}
