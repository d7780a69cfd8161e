//! Training data made with the digital twin.
//!
//! Everything is drawn from one seed: random buildable structures near the plate's middle,
//! camera set-ups around the default (a few centimetres and degrees off), and for each
//! recording the twin's sim-to-real gap under the sensor profile (calibration error, room light,
//! depth noise, per-brick bias, dropouts, drift).
//!
//! - [`DataConfig::demonstration`]: whole synthetic demonstrations (hands of random skin tone
//!   placing bricks and passing over without placing), whose frames are the keyframe network's
//!   data ([`crate::training::keyframe_data`]).
//! - [`pair_samples`]: for a step of a structure, the noisy keyframes before and after, cut into
//!   patches around the detected change ([`crate::patch`]) through the calibration registered
//!   against the twin on the empty plate (as the pipeline does), labelled with the placed brick;
//!   and for the verifier, the twin's clean rendering of the true brick (positive) and of four
//!   hard negatives beside the observed patch: two at neighbouring positions (a stud or two
//!   off, or a layer off), one of another shape (the other orientation or another type) and one
//!   of another colour.
//!
//! Samples are made in parallel, each from its own seed drawn from the configuration's seed and
//! its index: the same seed gives the same data on any number of threads.

use glam::DVec3;
use lego::{Brick, BrickKind, Colour, Occupancy, Orientation, Plate, Structure};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rgbd::{Camera, RgbdFrame};
use twin::render::{GBuffer, RenderOptions, Renderer};
use twin::{
    DemoOptions, Demonstration, Room, Scene, SensorModel, SensorProfile, SimToReal, TrainingWorld,
    World,
};

use rayon::prelude::*;

use crate::patch::{
    self, PATCH_STUDS, PIXELS_PER_STUD, PlateView, Surroundings, render_twin, twin_patch,
};
use crate::training::samples::{ExtractSample, VerifySample};
use crate::verify::relative_heights;

/// What the generated data covers.
#[derive(Debug, Clone, PartialEq)]
pub struct DataConfig {
    /// Seed of every draw.
    pub seed: u64,
    /// The sensor and room profile.
    pub profile: SensorProfile,
    /// The worlds each sample's set-up is drawn from (never an evaluation-only world): with
    /// several, each demonstration or step draws one of them first.
    pub worlds: Vec<TrainingWorld>,
    /// The plate.
    pub plate: Plate,
    /// Largest side of the square region (studs, near the plate's middle) a random structure
    /// is built in; each structure draws its own side from [`DataConfig::min_region`] up to
    /// this (small regions stack high, as the examples do).
    pub region: u32,
    /// Smallest side of a structure's region.
    pub min_region: u32,
    /// Most bricks in a random structure.
    pub max_bricks: usize,
    /// Width of the rendered frames (height is 3/4 of it).
    pub width: u32,
}

impl Default for DataConfig {
    /// Seed 0, the default profile, the standard plate, structures of up to 20 bricks within
    /// 4x4 to 24x24 studs of the middle, frames 640x480 (the recording size).
    fn default() -> Self {
        DataConfig {
            seed: 0,
            profile: SensorProfile::default(),
            worlds: vec![TrainingWorld::default()],
            plate: Plate::STANDARD,
            region: 24,
            min_region: 4,
            max_bricks: 20,
            width: 640,
        }
    }
}

impl DataConfig {
    /// A calibrated camera: the default set-up at the configured size, moved by up to 3 cm and
    /// turned by up to 3° (the physical mounts vary; the calibration is what the pipeline
    /// knows).
    pub fn camera(&self, rng: &mut ChaCha8Rng) -> Camera {
        let mut camera = Camera::overhead(self.plate, self.width, self.width * 3 / 4);
        let mut uniform = |max: f64| rng.random_range(-max..=max);
        let offset = DVec3::new(uniform(0.03), uniform(0.03), uniform(0.03));
        let turn = DVec3::new(uniform(0.05), uniform(0.05), uniform(0.05));
        camera.pose = camera.pose.perturbed(offset, turn);
        camera
    }

    /// The world of the next draw: one of the worlds, drawn only when there are several (so a
    /// configuration of one world draws what it always drew).
    fn world(&self, rng: &mut ChaCha8Rng) -> &TrainingWorld {
        match self.worlds.len() {
            0 => unreachable!("a data configuration has a world"),
            1 => &self.worlds[0],
            n => &self.worlds[rng.random_range(0..n)],
        }
    }

    /// A synthetic demonstration of a random structure through a random calibrated camera, with
    /// its own seed, in one of the worlds; three times in ten the hand passes over without
    /// placing.
    pub fn demonstration(&self, rng: &mut ChaCha8Rng) -> Demonstration {
        let (structure, mut options) = self.demo_setup(rng);
        options.world = self.world(rng).world().clone();
        Demonstration::new(&structure, options)
    }

    /// [`DataConfig::demonstration`] in `world`, which may be one training never draws from
    /// (for measuring).
    pub fn demonstration_in(&self, rng: &mut ChaCha8Rng, world: &World) -> Demonstration {
        let (structure, mut options) = self.demo_setup(rng);
        options.world = world.clone();
        Demonstration::new(&structure, options)
    }

    /// A demonstration's structure and options but its world.
    fn demo_setup(&self, rng: &mut ChaCha8Rng) -> (Structure, DemoOptions) {
        let structure = self.structure(rng);
        let mut options = DemoOptions::new(self.plate);
        options.seed = rng.random();
        options.calibration = self.camera(rng);
        options.profile = self.profile.clone();
        options.behaviour.pass_over_probability = 0.3;
        (structure, options)
    }

    /// A random buildable structure of 1 to `max_bricks` bricks: a region of random side
    /// within the middle `region` studs and a palette of kinds and colours (three times in four
    /// one to three of each, as people build: the examples repeat one brick in one colour),
    /// then each brick of a random kind, colour and orientation from the palette at a random
    /// cell of the region or (two times in three) following the last brick: beside it
    /// (touching), across its top, or the same brick again right on top of it (a stack: three
    /// times in ten, seven in ten in one structure of three, towers), resting on the highest
    /// brick under its footprint (or the plate).
    pub fn structure(&self, rng: &mut ChaCha8Rng) -> Structure {
        let n = rng.random_range(1..=self.max_bricks.max(1));
        let outer = (self
            .plate
            .width
            .min(self.plate.depth)
            .saturating_sub(self.region))
            / 2;
        let side = rng.random_range(self.min_region.min(self.region)..=self.region);
        let low = outer + rng.random_range(0..=self.region - side);
        let region = side;
        let kinds = palette(&BrickKind::ALL, rng);
        let colours = palette(&Colour::ALL, rng);
        let mut structure = Structure::new(self.plate, Vec::new());
        let mut occupancy = Occupancy::new(self.plate);
        // One structure in three is mostly towers: people stack one brick on itself.
        let stacking = if rng.random_bool(1.0 / 3.0) { 0.7 } else { 0.3 };
        while structure.len() < n {
            let kind = kinds[rng.random_range(0..kinds.len())];
            let colour = colours[rng.random_range(0..colours.len())];
            let ori = if kind.is_square() || rng.random_bool(0.5) {
                Orientation::AlongY
            } else {
                Orientation::AlongX
            };
            let mut brick = Brick::new(kind, colour, 0, 0, 1, ori);
            // A cell of the region, moved in where a long brick would stick out of the middle.
            let cell = |extent: u32, rng: &mut ChaCha8Rng| {
                let start = low + rng.random_range(0..region.saturating_sub(extent).max(1));
                start.min(outer + self.region - extent)
            };
            brick.x = cell(brick.extent_x(), rng);
            brick.y = cell(brick.extent_y(), rng);
            if let Some(last) = structure.bricks.last().filter(|_| rng.random_bool(0.67)) {
                if rng.random_bool(stacking) {
                    // The same brick again (its colour two times in three), on top of it.
                    let colour = if rng.random_bool(0.67) {
                        last.colour
                    } else {
                        colour
                    };
                    brick = Brick {
                        colour,
                        ..last.clone()
                    };
                } else {
                    // Beside the last brick (touching it) or across its top.
                    let (x, y) = (i64::from(last.x), i64::from(last.y));
                    let (w, d) = (i64::from(last.extent_x()), i64::from(last.extent_y()));
                    let (bw, bd) = (i64::from(brick.extent_x()), i64::from(brick.extent_y()));
                    let slide = |span: i64, own: i64, rng: &mut ChaCha8Rng| {
                        rng.random_range(-(own - 1)..=span - 1)
                    };
                    let (nx, ny) = match rng.random_range(0..5) {
                        0 => (x + w, y + slide(d, bd, rng)),
                        1 => (x - bw, y + slide(d, bd, rng)),
                        2 => (x + slide(w, bw, rng), y + d),
                        3 => (x + slide(w, bw, rng), y - bd),
                        _ => (x + slide(w, bw, rng), y + slide(d, bd, rng)),
                    };
                    brick.x = nx.max(0) as u32;
                    brick.y = ny.max(0) as u32;
                }
            }
            brick.z = occupancy.resting_layer(&brick);
            let inside =
                |start: u32, extent: u32| start >= outer && start + extent <= outer + self.region;
            if !inside(brick.x, brick.extent_x()) || !inside(brick.y, brick.extent_y()) {
                continue;
            }
            occupancy.fill(structure.len(), &brick);
            structure.bricks.push(brick);
        }
        structure
    }
}

/// A structure's palette drawn from `all`: one time in four all of them, else one to three.
fn palette<T: Copy>(all: &[T], rng: &mut ChaCha8Rng) -> Vec<T> {
    let mut items = all.to_vec();
    if rng.random_bool(0.25) {
        return items;
    }
    let n = rng.random_range(1..=3).min(items.len());
    for i in 0..n {
        let j = rng.random_range(i..items.len());
        items.swap(i, j);
    }
    items.truncate(n);
    items
}

/// The generator of sample `index` of the stream `stream` drawn from `seed`.
pub(crate) fn sample_rng(seed: u64, stream: u64, index: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ stream);
    rng.set_stream(index as u64);
    rng
}

/// One step's training material for the extractor and the verifier.
#[derive(Debug, Clone, PartialEq)]
pub struct PairSamples {
    /// The extractor's sample.
    pub extract: ExtractSample,
    /// The verifier's positive (the true brick) first, then its hard negatives.
    pub verify: Vec<VerifySample>,
}

/// When a frame is recorded: its index in the recording (which draws its noise) and its time
/// (which sets the exposure and white-balance drift).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Moment {
    /// Frame number.
    pub index: u64,
    /// Seconds since the recording started.
    pub time_s: f64,
}

impl Moment {
    /// A moment anywhere in the first ten minutes of a 10 fps recording.
    fn random(rng: &mut ChaCha8Rng) -> Moment {
        let index = rng.random_range(0..6000u64);
        Moment {
            index,
            time_s: index as f64 / 10.0,
        }
    }

    /// The moment `seconds` later.
    fn later(self, seconds: f64) -> Moment {
        Moment {
            index: self.index + (seconds * 10.0).round() as u64,
            time_s: self.time_s + seconds,
        }
    }
}

/// Renders `structure` in `room` as `real` records it at `moment`: the real camera and light,
/// then the sensor model.
pub(crate) fn observe(
    structure: &Structure,
    room: &Room,
    real: &SimToReal,
    sensor: &SensorModel,
    moment: Moment,
    renderer: &mut Renderer,
    g: &mut GBuffer,
) -> RgbdFrame {
    let mut scene = Scene::of_structure(structure);
    scene.lighting = real.lighting;
    room.dress(&mut scene);
    let serial = RenderOptions { parallel: false };
    renderer.render_into(&scene, &real.camera, g, serial);
    let mut frame = RgbdFrame::default();
    sensor.apply(g, moment.index, moment.time_s, &mut frame, serial);
    frame
}

/// What a hard negative changes about the true brick.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Negative {
    /// A stud or two off along x or y.
    Position,
    /// The other orientation or another type.
    Shape,
    /// Another colour.
    Colour,
}

impl Negative {
    /// Every kind.
    pub const ALL: [Negative; 3] = [Negative::Position, Negative::Shape, Negative::Colour];

    /// The negatives [`pair_samples`] makes for each step, in order: two at other positions
    /// (a near miss along a stack of the same bricks is the verifier's hardest case), one of
    /// another shape, one of another colour.
    pub const PER_STEP: [Negative; 4] = [
        Negative::Position,
        Negative::Position,
        Negative::Shape,
        Negative::Colour,
    ];
}

/// A hard negative of kind `negative` for `truth`, resting where it would come to rest on
/// `occupancy` (the state before the step: the pipeline verifies only bricks that could be
/// placed there), drawn until one differs from the truth and stays on the plate.
pub fn hard_negative(
    truth: &Brick,
    negative: Negative,
    occupancy: &Occupancy,
    rng: &mut ChaCha8Rng,
) -> Brick {
    loop {
        let mut b = truth.clone();
        match negative {
            Negative::Position => {
                let d: i64 = rng.random_range(1..=2) * if rng.random_bool(0.5) { 1 } else { -1 };
                let shift = |v: u32, d: i64| (i64::from(v) + d).max(0) as u32;
                if rng.random_bool(0.5) {
                    b.x = shift(b.x, d);
                } else {
                    b.y = shift(b.y, d);
                }
            }
            Negative::Shape => {
                if !b.kind.is_square() && rng.random_bool(0.4) {
                    b.ori = b.ori.flipped();
                } else {
                    b.kind = BrickKind::ALL[rng.random_range(0..BrickKind::ALL.len())];
                    if b.kind.is_square() {
                        b.ori = Orientation::AlongY;
                    }
                }
            }
            Negative::Colour => b.colour = Colour::ALL[rng.random_range(0..Colour::ALL.len())],
        }
        b.z = occupancy.resting_layer(&b);
        if !b.same_placement(truth) && occupancy.plate().contains(&b) {
            return b;
        }
    }
}

/// The calibration refined against the twin on the empty plate, and the plate's colour seen
/// there, as the pipeline finds them at a recording's first keyframe.
fn registered(
    room: &Room,
    real: &SimToReal,
    sensor: &SensorModel,
    calibration: &Camera,
    plate: Plate,
    renderer: &mut Renderer,
    g: &mut GBuffer,
) -> (Camera, Surroundings) {
    let empty = Structure::new(plate, Vec::new());
    let start = Moment {
        index: 0,
        time_s: 0.0,
    };
    let observed = observe(&empty, room, real, sensor, start, renderer, g);
    let twin = render_twin(&empty, calibration, &Surroundings::default(), renderer);
    let camera = patch::register(&observed, &twin, calibration, plate, None).corrected(calibration);
    let surroundings = Surroundings::seen(&observed, &twin, &camera, plate);
    (camera, surroundings)
}

/// One step's samples from the generator `rng`, or `None` when the change detector misses the
/// step (a dark brick that lost its depth returns, say).
fn pair_sample(
    config: &DataConfig,
    world: Option<&World>,
    rng: &mut ChaCha8Rng,
    renderer: &mut Renderer,
    g: &mut GBuffer,
) -> Option<PairSamples> {
    let structure = config.structure(rng);
    let mut calibration = config.camera(rng);
    let seed: u64 = rng.random();
    let world = world.unwrap_or_else(|| config.world(rng).world());
    let room = world.draw(config.plate, seed);
    if let Some(pose) = room.camera {
        calibration.pose = pose;
    }
    let real = SimToReal::sample(&config.profile, &calibration, &room.lighting, seed);
    let sensor = SensorModel::new(config.profile.clone(), seed);
    let step = rng.random_range(0..structure.len());
    let before_structure = structure.prefix(step);
    let after_structure = structure.prefix(step + 1);
    let (camera, surroundings) = registered(
        &room,
        &real,
        &sensor,
        &calibration,
        config.plate,
        renderer,
        g,
    );
    let first = Moment::random(rng).later(1.0);
    let second = first.later(rng.random_range(3.0..15.0));
    let before = observe(&before_structure, &room, &real, &sensor, first, renderer, g);
    let after = observe(&after_structure, &room, &real, &sensor, second, renderer, g);
    let origin = patch::changed_cells(&before, &after, [&camera; 2], config.plate)?.origin;
    let view =
        |frame: &RgbdFrame| PlateView::of(frame, &camera, origin, PATCH_STUDS, PIXELS_PER_STUD);
    let (before_view, after_view) = (view(&before), view(&after));
    let truth = &structure.bricks[step];
    let extract = ExtractSample {
        before: before_view.rgbd(),
        after: after_view.rgbd(),
        kind: truth.kind.index(),
        ori: if truth.kind.is_square() {
            0
        } else {
            usize::from(truth.ori.ori())
        },
        colour: truth.colour.index(),
        position: [
            truth.x as f32 - origin[0] as f32,
            truth.y as f32 - origin[1] as f32,
            truth.z as f32,
        ],
    };
    let occupancy = Occupancy::of(&before_structure);
    let candidates = std::iter::once(truth.clone()).chain(
        Negative::PER_STEP
            .iter()
            .map(|&negative| hard_negative(truth, negative, &occupancy, rng)),
    );
    let verify = candidates
        .map(|candidate| {
            let matches = candidate.same_placement(truth);
            let layer = candidate.z;
            let mut end_state = before_structure.clone();
            end_state.bricks.push(candidate);
            let twin_view = twin_patch(&end_state, &calibration, &surroundings, origin, renderer);
            VerifySample {
                observed_colour: after_view.colour.clone(),
                observed_depth: relative_heights(&after_view.height, layer),
                twin_colour: twin_view.colour,
                twin_depth: relative_heights(&twin_view.height, layer),
                matches,
            }
        })
        .collect();
    Some(PairSamples { extract, verify })
}

/// `count` steps' samples for the extractor and the verifier, made in parallel. Steps whose
/// change the detector misses are replaced by the next draw and counted in the second value.
pub fn pair_samples(config: &DataConfig, count: usize) -> (Vec<PairSamples>, usize) {
    pair_samples_of(config, None, count)
}

/// [`pair_samples`] with every step in `world`, which may be one training never draws from
/// (for measuring).
pub fn pair_samples_in(
    config: &DataConfig,
    world: &World,
    count: usize,
) -> (Vec<PairSamples>, usize) {
    pair_samples_of(config, Some(world), count)
}

/// `count` steps' samples in `world`, or each in one of the configuration's worlds.
fn pair_samples_of(
    config: &DataConfig,
    world: Option<&World>,
    count: usize,
) -> (Vec<PairSamples>, usize) {
    let made: Vec<(PairSamples, usize)> = (0..count)
        .into_par_iter()
        .map_init(
            || (Renderer::new(), GBuffer::default()),
            |(renderer, g), index| {
                let mut missed = 0;
                loop {
                    let mut rng = sample_rng(config.seed, 0xE7_7AC7 + missed as u64, index);
                    if let Some(sample) = pair_sample(config, world, &mut rng, renderer, g) {
                        return (sample, missed);
                    }
                    missed += 1;
                }
            },
        )
        .collect();
    let missed = made.iter().map(|(_, m)| m).sum();
    (made.into_iter().map(|(s, _)| s).collect(), missed)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> DataConfig {
        DataConfig {
            seed: 5,
            max_bricks: 6,
            width: 320,
            ..DataConfig::default()
        }
    }

    #[test]
    fn random_structures_are_buildable_and_in_the_region() {
        let config = DataConfig::default();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..50 {
            let structure = config.structure(&mut rng);
            let report = lego::buildability::check(&structure);
            assert!(report.is_buildable(), "{:?}", report.findings);
            let (x0, y0, x1, y1) = structure.extent().unwrap();
            assert!(
                x0 >= 12 && y0 >= 12 && x1 <= 36 && y1 <= 36,
                "{:?}",
                structure.extent()
            );
        }
    }

    #[test]
    fn pair_samples_are_labelled_with_the_placed_brick_inside_the_patch() {
        let (pairs, _missed) = pair_samples(&small(), 3);
        assert_eq!(pairs.len(), 3);
        for pair in &pairs {
            let [x, y, z] = pair.extract.position;
            let kind = BrickKind::ALL[pair.extract.kind];
            assert!(
                x >= 0.0 && y >= 0.0 && z >= 1.0,
                "{:?}",
                pair.extract.position
            );
            assert!(x + kind.short() as f32 <= PATCH_STUDS as f32 + 1.0);
            assert!(
                y + kind.short() as f32 <= PATCH_STUDS as f32 + 1.0,
                "{:?} {kind:?}",
                pair.extract.position
            );
            assert_eq!(pair.verify.len(), 1 + Negative::PER_STEP.len());
            assert!(pair.verify[0].matches && pair.verify[1..].iter().all(|v| !v.matches));
            let positive = &pair.verify[0];
            for negative in &pair.verify[1..] {
                assert!(
                    positive.twin_depth != negative.twin_depth
                        || positive.twin_colour != negative.twin_colour,
                    "a negative renders like the truth"
                );
            }
        }
        assert_eq!(
            pair_samples(&small(), 3).0,
            pairs,
            "same seed, different data"
        );
    }

    #[test]
    fn hard_negatives_differ_from_the_truth() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let truth = Brick::new(BrickKind::B2x2, Colour::Red, 0, 0, 1, Orientation::AlongY);
        for kind in Negative::ALL {
            for _ in 0..50 {
                let negative =
                    hard_negative(&truth, kind, &Occupancy::new(Plate::STANDARD), &mut rng);
                assert!(!negative.same_placement(&truth));
                assert!(Plate::STANDARD.contains(&negative));
            }
        }
    }
}
