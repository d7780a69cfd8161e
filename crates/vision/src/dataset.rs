//! Training data made with the digital twin.
//!
//! Everything is drawn from one seed: random buildable structures near the plate's middle,
//! camera set-ups around the default (a few centimetres and degrees off), and for each
//! recording the twin's sim-to-real gap under the sensor profile (calibration error, room light,
//! depth noise, per-brick bias, dropouts, drift).
//!
//! - [`keyframe_samples`]: frames of synthetic demonstrations (hands of random skin tone placing
//!   bricks and passing over without placing), labelled operating when the hand is in its
//!   approach/lower/press/retreat/pass-over phases.
//! - [`pair_samples`]: for a step of a structure, the noisy keyframes before and after, cut into
//!   patches around the detected change ([`crate::patch`]), labelled with the placed brick; and
//!   for the verifier, the twin's clean rendering of the true brick (positive) and of a hard
//!   negative (one stud off, one layer up, the other orientation, another type or another
//!   colour) beside the observed patch.

use glam::DVec3;
use lego::{Brick, BrickKind, Colour, Occupancy, Orientation, Plate, Structure};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use twin::demo::Phase;
use twin::render::{GBuffer, RenderOptions, Renderer};
use twin::{
    Camera, DemoOptions, Demonstration, RgbdFrame, Scene, SensorModel, SensorProfile, SimToReal,
};

use crate::patch::{self, PATCH_STUDS, PIXELS_PER_STUD, PlateView};
use crate::samples::{ExtractSample, KeyframeSample, VerifySample};

/// What the generated data covers.
#[derive(Debug, Clone, PartialEq)]
pub struct DataConfig {
    /// Seed of every draw.
    pub seed: u64,
    /// The sensor and room profile.
    pub profile: SensorProfile,
    /// The plate.
    pub plate: Plate,
    /// Side of the square region (studs, centred on the plate) random structures are built in.
    pub region: u32,
    /// Most bricks in a random structure.
    pub max_bricks: usize,
    /// Width of the rendered frames (height is 3/4 of it).
    pub width: u32,
}

impl Default for DataConfig {
    /// Seed 0, the default profile, the standard plate, structures of up to 12 bricks within
    /// the middle 24x24 studs, frames 640x480 (the recording size).
    fn default() -> Self {
        DataConfig {
            seed: 0,
            profile: SensorProfile::default(),
            plate: Plate::STANDARD,
            region: 24,
            max_bricks: 12,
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

    /// A random buildable structure of 1 to `max_bricks` bricks: each brick of a random kind,
    /// colour and orientation at a random cell of the region, resting on the highest brick
    /// under its footprint (or the plate).
    pub fn structure(&self, rng: &mut ChaCha8Rng) -> Structure {
        let n = rng.random_range(1..=self.max_bricks.max(1));
        let low = (self
            .plate
            .width
            .min(self.plate.depth)
            .saturating_sub(self.region))
            / 2;
        let mut structure = Structure::new(self.plate, Vec::new());
        let mut occupancy = Occupancy::new(self.plate);
        while structure.len() < n {
            let kind = BrickKind::ALL[rng.random_range(0..BrickKind::ALL.len())];
            let colour = Colour::ALL[rng.random_range(0..Colour::ALL.len())];
            let ori = if kind.is_square() || rng.random_bool(0.5) {
                Orientation::AlongY
            } else {
                Orientation::AlongX
            };
            let mut brick = Brick::new(kind, colour, 0, 0, 1, ori);
            let span_x = self.region.saturating_sub(brick.extent_x()).max(1);
            let span_y = self.region.saturating_sub(brick.extent_y()).max(1);
            brick.x = low + rng.random_range(0..span_x);
            brick.y = low + rng.random_range(0..span_y);
            let top = (1..=structure.top_layer())
                .rev()
                .find(|&z| !occupancy.in_footprint(&brick, z).is_empty())
                .unwrap_or(0);
            brick.z = top + 1;
            if !self.plate.contains(&brick) {
                continue;
            }
            occupancy.fill(structure.len(), &brick);
            structure.bricks.push(brick);
        }
        structure
    }
}

/// `count` keyframe samples from synthetic demonstrations, every `stride`-th frame of each.
pub fn keyframe_samples(config: &DataConfig, count: usize, stride: usize) -> Vec<KeyframeSample> {
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut samples = Vec::with_capacity(count);
    while samples.len() < count {
        let structure = config.structure(&mut rng);
        let mut options = DemoOptions::new(config.plate);
        options.seed = rng.random();
        options.calibration = config.camera(&mut rng);
        options.profile = config.profile.clone();
        options.behaviour.pass_over_probability = 0.3;
        let demo = Demonstration::new(&structure, options);
        let offset = rng.random_range(0..stride.max(1));
        for index in (offset..demo.len()).step_by(stride.max(1)) {
            if samples.len() == count {
                break;
            }
            let frame = demo.frame(index);
            samples.push(KeyframeSample {
                frame: patch::keyframe_input(&frame.rgbd),
                operating: frame.label.phase != Phase::Still,
            });
        }
    }
    samples
}

/// One step's training material for the extractor and the verifier.
#[derive(Debug, Clone, PartialEq)]
pub struct PairSamples {
    /// The extractor's sample.
    pub extract: ExtractSample,
    /// The verifier's positive (the true brick) and hard negative.
    pub verify: [VerifySample; 2],
}

/// Renders `structure` as `real` records it: the real camera and light, then the sensor model.
fn observe(
    structure: &Structure,
    real: &SimToReal,
    sensor: &SensorModel,
    index: u64,
    renderer: &mut Renderer,
) -> RgbdFrame {
    let mut scene = Scene::of_structure(structure);
    scene.lighting = real.lighting;
    let mut g = GBuffer::default();
    renderer.render_into(&scene, &real.camera, &mut g, RenderOptions::default());
    let mut frame = RgbdFrame::default();
    sensor.apply(
        &g,
        index,
        index as f64,
        &mut frame,
        RenderOptions::default(),
    );
    frame
}

/// Renders `structure` as the twin sees it: the calibrated camera, nominal light, no noise.
pub fn render_twin(
    structure: &Structure,
    calibration: &Camera,
    renderer: &mut Renderer,
) -> RgbdFrame {
    let scene = Scene::of_structure(structure);
    let mut g = GBuffer::default();
    let mut frame = RgbdFrame::default();
    renderer.render_clean(
        &scene,
        calibration,
        &mut g,
        &mut frame,
        RenderOptions::default(),
    );
    frame
}

/// A hard negative for `truth` on top of `before`: one stud off, one layer up, the other
/// orientation, another type or another colour (drawn in turn until one differs from the truth
/// and stays on the plate).
pub fn hard_negative(truth: &Brick, plate: Plate, rng: &mut ChaCha8Rng) -> Brick {
    loop {
        let mut b = truth.clone();
        match rng.random_range(0..5) {
            0 => {
                let d: i64 = if rng.random_bool(0.5) { 1 } else { -1 };
                if rng.random_bool(0.5) {
                    b.x = (i64::from(b.x) + d).max(0) as u32;
                } else {
                    b.y = (i64::from(b.y) + d).max(0) as u32;
                }
            }
            1 => b.z += 1,
            2 => b.ori = b.ori.flipped(),
            3 => b.kind = BrickKind::ALL[rng.random_range(0..BrickKind::ALL.len())],
            _ => b.colour = Colour::ALL[rng.random_range(0..Colour::ALL.len())],
        }
        if !b.same_placement(truth) && plate.contains(&b) {
            return b;
        }
    }
}

/// `count` steps' samples for the extractor and the verifier. Steps whose change the detector
/// misses (a dark brick that lost its depth returns, say) are skipped and counted in the
/// second value.
pub fn pair_samples(config: &DataConfig, count: usize) -> (Vec<PairSamples>, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed ^ 0xE7_7AC7);
    let mut renderer = Renderer::new();
    let mut twin_renderer = Renderer::new();
    let mut samples = Vec::with_capacity(count);
    let mut missed = 0;
    while samples.len() < count {
        let structure = config.structure(&mut rng);
        let calibration = config.camera(&mut rng);
        let seed: u64 = rng.random();
        let real = SimToReal::sample(
            &config.profile,
            &calibration,
            &twin::Lighting::nominal(),
            seed,
        );
        let sensor = SensorModel::new(config.profile.clone(), seed);
        let step = rng.random_range(0..structure.len());
        let before_structure = structure.prefix(step);
        let after_structure = structure.prefix(step + 1);
        let before = observe(&before_structure, &real, &sensor, 0, &mut renderer);
        let after = observe(&after_structure, &real, &sensor, 1, &mut renderer);
        let Some(origin) = patch::change_origin(&before, &after, &calibration, config.plate) else {
            missed += 1;
            continue;
        };
        let view = |frame: &RgbdFrame| {
            PlateView::of(frame, &calibration, origin, PATCH_STUDS, PIXELS_PER_STUD)
        };
        let (before_view, after_view) = (view(&before), view(&after));
        let truth = &structure.bricks[step];
        let extract = ExtractSample {
            before: before_view.rgbd(),
            after: after_view.rgbd(),
            kind: BrickKind::ALL
                .iter()
                .position(|&k| k == truth.kind)
                .expect("catalogue kind"),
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
        let negative = hard_negative(truth, config.plate, &mut rng);
        let verify = [truth.clone(), negative].map(|candidate| {
            let matches = candidate.same_placement(truth);
            let mut end_state = before_structure.clone();
            end_state.bricks.push(candidate);
            let twin_view = view(&render_twin(&end_state, &calibration, &mut twin_renderer));
            VerifySample {
                observed_colour: after_view.colour.clone(),
                observed_depth: after_view.height.clone(),
                twin_colour: twin_view.colour,
                twin_depth: twin_view.height,
                matches,
            }
        });
        samples.push(PairSamples { extract, verify });
    }
    (samples, missed)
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
            assert!(pair.verify[0].matches && !pair.verify[1].matches);
            let (positive, negative) = (&pair.verify[0], &pair.verify[1]);
            assert!(
                positive.twin_depth != negative.twin_depth
                    || positive.twin_colour != negative.twin_colour,
                "the negative renders like the truth"
            );
        }
        assert_eq!(
            pair_samples(&small(), 3).0,
            pairs,
            "same seed, different data"
        );
    }

    #[test]
    fn demonstration_frames_hold_both_labels() {
        let config = DataConfig {
            width: 160,
            ..small()
        };
        let samples = keyframe_samples(&config, 40, 3);
        assert_eq!(samples.len(), 40);
        assert!(samples.iter().any(|s| s.operating) && samples.iter().any(|s| !s.operating));
    }

    #[test]
    fn hard_negatives_differ_from_the_truth() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let truth = Brick::new(BrickKind::B2x2, Colour::Red, 0, 0, 1, Orientation::AlongY);
        for _ in 0..100 {
            let negative = hard_negative(&truth, Plate::STANDARD, &mut rng);
            assert!(!negative.same_placement(&truth));
            assert!(Plate::STANDARD.contains(&negative));
        }
    }
}
