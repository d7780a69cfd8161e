//! Inference speed of the networks on the CPU, for `salfd bench vision`.
//!
//! Speed does not depend on the weights' values, so the benchmarks run freshly initialised
//! networks on constant inputs of the real sizes.

use std::time::{Duration, Instant};

use burn::tensor::{Device, Tensor};

use crate::training::samples::{COLOUR_SHAPE, DEPTH_SHAPE, FRAME_SHAPE, RGBD_SHAPE};
use crate::verify::VerifierInput;
use crate::{ExtractorConfig, KeyframeNetConfig, VerifierConfig};

/// Keyframe detection throughput.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyframeBench {
    /// Frames classified.
    pub frames: usize,
    /// Frames per batch.
    pub batch: usize,
    /// Wall time for all of them.
    pub elapsed: Duration,
}

impl KeyframeBench {
    /// Frames per second.
    pub fn frames_per_s(&self) -> f64 {
        self.frames as f64 / self.elapsed.as_secs_f64()
    }
}

/// Time to extract one brick and verify its best candidates.
#[derive(Debug, Clone, PartialEq)]
pub struct BrickBench {
    /// Bricks timed.
    pub bricks: usize,
    /// Candidates verified per brick (one batch).
    pub candidates: usize,
    /// Mean extraction time per brick (network and candidate ranking).
    pub extract: Duration,
    /// Mean time per brick for the twin to render every candidate's patch.
    pub render: Duration,
    /// Mean verification time per brick (the network, the renders not included).
    pub verify: Duration,
}

fn constant(shape: [usize; 3], n: usize, device: &Device) -> Tensor<4> {
    let [c, h, w] = shape;
    Tensor::full([n, c, h, w], 0.5, device)
}

/// Classifies `frames` frames in batches of `batch` (one warm-up batch first, untimed).
pub fn keyframe(frames: usize, batch: usize) -> KeyframeBench {
    let device = crate::device();
    let net = crate::seeded(0, &device, |d| KeyframeNetConfig::new().init(d));
    let input = constant(FRAME_SHAPE, batch.max(1), &device);
    let run = || {
        let p = net.probability(input.clone()).into_data();
        std::hint::black_box(p);
    };
    run();
    let batches = frames.div_ceil(batch.max(1));
    let start = Instant::now();
    for _ in 0..batches {
        run();
    }
    KeyframeBench {
        frames: batches * batch.max(1),
        batch: batch.max(1),
        elapsed: start.elapsed(),
    }
}

/// Extracts `bricks` bricks one at a time, ranks their candidates, has the twin render the best
/// `candidates` of each on a twelve-brick structure and verifies them in one batch (one warm-up
/// brick first, untimed).
pub fn brick(bricks: usize, candidates: usize) -> BrickBench {
    use rand::SeedableRng;
    let data = crate::training::dataset::DataConfig {
        max_bricks: 12,
        ..Default::default()
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut structure = data.structure(&mut rng);
    let calibration = rgbd::Camera::default_for(data.plate);
    let mut renderer = twin::Renderer::new();
    let device = crate::device();
    let (extractor, verifier) = crate::seeded(0, &device, |d| {
        (
            ExtractorConfig::new().init(d),
            VerifierConfig::new().init(d),
        )
    });
    let ranking = crate::ranking::RankingConfig::default();
    let pair = constant(RGBD_SHAPE, 1, &device);
    let k = candidates.max(1);
    let input = VerifierInput {
        observed_colour: constant(COLOUR_SHAPE, k, &device),
        observed_depth: constant(DEPTH_SHAPE, k, &device),
        twin_colour: constant(COLOUR_SHAPE, k, &device),
        twin_depth: constant(DEPTH_SHAPE, k, &device),
    };
    let (mut extract, mut render, mut verify) = (Duration::ZERO, Duration::ZERO, Duration::ZERO);
    for i in 0..=bricks {
        let start = Instant::now();
        let heads = extractor.forward(pair.clone(), pair.clone()).into_outputs();
        let ranked = ranking.rank(&heads[0], [16, 16], lego::Plate::STANDARD);
        let extracted = Instant::now();
        for candidate in ranked.iter().take(k) {
            structure.bricks.push(candidate.brick.clone());
            let view = crate::patch::twin_patch(
                &structure,
                &calibration,
                &crate::patch::Surroundings::default(),
                [16, 16],
                &mut renderer,
            );
            std::hint::black_box(view);
            structure.bricks.pop();
        }
        let rendered = Instant::now();
        let s = verifier.similarity(input.clone()).into_data();
        std::hint::black_box(s);
        if i > 0 {
            extract += extracted - start;
            render += rendered - extracted;
            verify += rendered.elapsed();
        }
    }
    let n = bricks.max(1) as u32;
    BrickBench {
        bricks,
        candidates: k,
        extract: extract / n,
        render: render / n,
        verify: verify / n,
    }
}
