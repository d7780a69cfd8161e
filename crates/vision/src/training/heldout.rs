//! The model card's figures: the three networks measured on data they were not trained on.
//!
//! - Keyframes: frame accuracy over whole synthetic demonstrations, and per demonstration the
//!   recall and precision of the sliding filter's keyframes against the true still stretches (a
//!   keyframe is right when it lies in a still stretch no earlier keyframe took).
//! - Extraction: over held-out steps, how often the true brick is the top-ranked candidate
//!   (top-1) or among the first five (top-5), the head accuracies, and the distribution of
//!   ‖μ − p‖ (studs and layers).
//! - Verification: ROC AUC over the truth and its four hard negatives per step, and the
//!   accuracy at δ_s.
//!
//! The keyframe, extraction and verification figures are also given per world: the twin's
//! default, the training ranges and the held-out world.

use burn::tensor::activation::sigmoid;
use lego::{Brick, BrickKind, Colour, Orientation};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use twin::{Demonstration, World};

use crate::extract::HeadOutputs;
use crate::ranking::RankingConfig;
use crate::sliding::SlidingFilter;
use crate::training::dataset::{DataConfig, PairSamples, pair_samples, pair_samples_in};
use crate::training::keyframe_data::demo_frames;
use crate::training::metrics;
use crate::training::samples::{ExtractSample, KeyframeSample, VerifySample};
use crate::training::train::{in_batches, values};
use crate::{Extractor, KeyframeNet, Verifier};

/// How much held-out data to make.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldOutConfig {
    /// The data (its seed must differ from the training data's).
    pub data: DataConfig,
    /// Whole demonstrations for the keyframe figures.
    pub demos: usize,
    /// Whole demonstrations in each of [`HeldOutConfig::WORLDS`] for the keyframe figures per
    /// world.
    pub world_demos: usize,
    /// Steps for the extraction and verification figures.
    pub steps: usize,
    /// Steps in each of [`HeldOutConfig::WORLDS`] for those figures per world.
    pub world_steps: usize,
    /// The verifier's acceptance threshold.
    pub delta_s: f32,
    /// The sliding filter.
    pub filter: SlidingFilter,
}

impl HeldOutConfig {
    /// The model card's held-out set: data seed [`HeldOutConfig::CARD_SEED`] (no training
    /// seed of `salfd train` draws it) in the `default` world, 6 demonstrations, 400 steps,
    /// 10 demonstrations and 200 steps in each of [`HeldOutConfig::WORLDS`], δ_s = 0.95 (the
    /// pipeline's), the default sliding filter. Samples are drawn per index, so a smaller set
    /// with the same seed is the first part of this one.
    pub fn card() -> HeldOutConfig {
        HeldOutConfig {
            data: DataConfig {
                seed: Self::CARD_SEED,
                ..DataConfig::default()
            },
            demos: 6,
            world_demos: 10,
            steps: 400,
            world_steps: 200,
            delta_s: 0.95,
            filter: SlidingFilter::default(),
        }
    }

    /// The seed of the model card's held-out data.
    pub const CARD_SEED: u64 = 0x00C4_7D00_0000_0001;

    /// The worlds the figures per world are measured in: the twin's default, the training
    /// ranges and the held-out world (values training never draws).
    pub const WORLDS: [&str; 3] = ["default", "randomized", "heldout"];
}

/// Keyframe figures over demonstrations of one world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldKeyframes {
    /// The world's name.
    pub world: String,
    /// Demonstrations.
    pub demos: usize,
    /// Share of their frames classified right at probability 0.5.
    pub frame_accuracy: f32,
    /// Still stretches found / still stretches, over all of them.
    pub recall: f32,
    /// Keyframes in a still stretch not already taken / keyframes, over all of them.
    pub precision: f32,
    /// Demonstrations whose keyframes are exactly one per still stretch.
    pub exact_demos: usize,
    /// Each demonstration's figures, in the held-out set's order.
    pub per_demo: Vec<DemoKeyframes>,
}

/// Keyframe figures of one demonstration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DemoKeyframes {
    /// Frames.
    pub frames: usize,
    /// Still stretches: runs of at least the sliding filter's `min_still` frames with no
    /// operation in view.
    pub still_stretches: usize,
    /// Keyframes the sliding filter gave.
    pub keyframes: usize,
    /// Still stretches found / still stretches.
    pub recall: f32,
    /// Keyframes in a still stretch not already taken / keyframes.
    pub precision: f32,
}

/// Extraction and verification figures over steps of one world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepFigures {
    /// The world's name; for the steps of the configuration's own data, its worlds' names
    /// joined by `+`.
    pub world: String,
    /// Steps measured.
    pub extract_steps: usize,
    /// Share of steps whose top-ranked candidate is the true brick.
    pub extract_top1: f32,
    /// Share of steps with the true brick among the first five candidates.
    pub extract_top5: f32,
    /// Head accuracies: type, orientation (non-square bricks), colour.
    pub extract_heads: [f32; 3],
    /// ‖μ − p‖ in studs and layers.
    pub position_error: Quantiles,
    /// Verifier samples (the truth and four hard negatives per step).
    pub verify_samples: usize,
    /// ROC AUC of the similarity.
    pub verify_roc_auc: f32,
    /// Share of samples classified right at δ_s.
    pub verify_accuracy: f32,
}

/// Quantiles of a distribution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quantiles {
    /// Median.
    pub p50: f32,
    /// 90th percentile.
    pub p90: f32,
    /// 99th percentile.
    pub p99: f32,
    /// Largest value.
    pub max: f32,
}

impl Quantiles {
    /// The quantiles of `values` (all 0 when empty).
    pub fn of(mut values: Vec<f32>) -> Quantiles {
        if values.is_empty() {
            return Quantiles {
                p50: 0.0,
                p90: 0.0,
                p99: 0.0,
                max: 0.0,
            };
        }
        values.sort_by(f32::total_cmp);
        let at = |q: f64| values[((values.len() - 1) as f64 * q).round() as usize];
        Quantiles {
            p50: at(0.5),
            p90: at(0.9),
            p99: at(0.99),
            max: at(1.0),
        }
    }
}

/// Every held-out figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeldOut {
    /// Share of demonstration frames classified right at probability 0.5.
    pub keyframe_frame_accuracy: f32,
    /// Per demonstration.
    pub keyframe_demos: Vec<DemoKeyframes>,
    /// Per world of [`HeldOutConfig::WORLDS`].
    pub keyframe_worlds: Vec<WorldKeyframes>,
    /// The threshold the verifier's accuracy is measured at.
    pub delta_s: f32,
    /// Extraction and verification over the configuration's steps.
    pub steps: StepFigures,
    /// The same per world of [`HeldOutConfig::WORLDS`].
    pub step_worlds: Vec<StepFigures>,
}

/// Measures the networks on held-out data made from `config`.
pub fn measure(
    keyframe: &KeyframeNet,
    extractor: &Extractor,
    verifier: &Verifier,
    config: &HeldOutConfig,
) -> HeldOut {
    let data = &config.data;
    let (accuracy, demos) = keyframes(keyframe, config, config.demos, |rng| {
        data.demonstration(rng)
    });
    let figures = |world: &str, pairs: &[PairSamples]| {
        step_figures(world, extractor, verifier, pairs, config.delta_s)
    };
    let own_worlds: Vec<&str> = data
        .worlds
        .iter()
        .map(|w| w.world().name.as_str())
        .collect();
    let steps = figures(&own_worlds.join("+"), &pair_samples(data, config.steps).0);
    let (keyframe_worlds, step_worlds) = HeldOutConfig::WORLDS
        .iter()
        .map(|&name| {
            let world = World::named(name).expect("a named world");
            let (accuracy, demos) = keyframes(keyframe, config, config.world_demos, |rng| {
                data.demonstration_in(rng, &world)
            });
            let pairs = pair_samples_in(data, &world, config.world_steps).0;
            (
                world_keyframes(name, accuracy, &demos),
                figures(name, &pairs),
            )
        })
        .unzip();
    HeldOut {
        keyframe_frame_accuracy: accuracy,
        keyframe_demos: demos,
        keyframe_worlds,
        delta_s: config.delta_s,
        steps,
        step_worlds,
    }
}

/// The extraction and verification figures of `pairs`, steps of `world`.
fn step_figures(
    world: &str,
    extractor: &Extractor,
    verifier: &Verifier,
    pairs: &[PairSamples],
    delta_s: f32,
) -> StepFigures {
    let extract: Vec<ExtractSample> = pairs.iter().map(|p| p.extract.clone()).collect();
    let verify: Vec<VerifySample> = pairs.iter().flat_map(|p| p.verify.clone()).collect();
    let (top1, top5, heads, errors) = extraction(extractor, &extract);
    let device = crate::device();
    let scores = in_batches(&verify, |batch| {
        values(sigmoid(
            verifier.forward(VerifySample::input(batch, &device)),
        ))
    });
    let labels: Vec<bool> = verify.iter().map(|s| s.matches).collect();
    StepFigures {
        world: world.to_string(),
        extract_steps: extract.len(),
        extract_top1: top1,
        extract_top5: top5,
        extract_heads: heads,
        position_error: Quantiles::of(errors),
        verify_samples: verify.len(),
        verify_roc_auc: metrics::roc_auc(&scores, &labels),
        verify_accuracy: metrics::accuracy(&scores, &labels, delta_s),
    }
}

/// Frame accuracy over `count` demonstrations made by `demonstration` (from the held-out
/// seed's generator of each index) and each one's keyframe recall and precision.
fn keyframes(
    net: &KeyframeNet,
    config: &HeldOutConfig,
    count: usize,
    demonstration: impl Fn(&mut ChaCha8Rng) -> Demonstration + Sync,
) -> (f32, Vec<DemoKeyframes>) {
    let demos: Vec<Vec<KeyframeSample>> = (0..count)
        .into_par_iter()
        .map(|index| {
            let mut rng = ChaCha8Rng::seed_from_u64(config.data.seed ^ 0xDE_0050);
            rng.set_stream(index as u64);
            let demo = demonstration(&mut rng);
            demo_frames(&demo, 0..demo.len())
        })
        .collect();
    let device = crate::device();
    let (mut right, mut total) = (0usize, 0usize);
    let figures = demos
        .iter()
        .map(|samples| {
            let p = in_batches(samples, |batch| {
                values(net.probability(KeyframeSample::frames(batch, &device)))
            });
            right += samples
                .iter()
                .zip(&p)
                .filter(|(s, p)| s.operating == (**p >= 0.5))
                .count();
            total += samples.len();
            let operating: Vec<bool> = samples.iter().map(|s| s.operating).collect();
            demo_keyframes(
                &config.filter.keyframes(&p),
                &operating,
                config.filter.min_still,
            )
        })
        .collect();
    (right as f32 / total.max(1) as f32, figures)
}

/// A world's keyframe figures from its demonstrations' figures.
fn world_keyframes(world: &str, frame_accuracy: f32, demos: &[DemoKeyframes]) -> WorldKeyframes {
    let (stretches, keyframes) = demos.iter().fold((0.0, 0.0), |(s, k), d| {
        (s + d.still_stretches as f32, k + d.keyframes as f32)
    });
    let found: f32 = demos
        .iter()
        .map(|d| (d.recall * d.still_stretches as f32).round())
        .sum();
    WorldKeyframes {
        world: world.to_string(),
        demos: demos.len(),
        frame_accuracy,
        recall: found / stretches.max(1.0),
        precision: found / keyframes.max(1.0),
        exact_demos: demos
            .iter()
            .filter(|d| d.recall == 1.0 && d.precision == 1.0)
            .count(),
        per_demo: demos.to_vec(),
    }
}

/// Recall and precision of `keyframes` against the still stretches of a demonstration whose
/// frames are `operating` or not (runs of at least `min_still` frames with no operation in
/// view).
fn demo_keyframes(
    keyframes: &[crate::sliding::Keyframe],
    operating: &[bool],
    min_still: usize,
) -> DemoKeyframes {
    let mut stretches: Vec<std::ops::Range<usize>> = Vec::new();
    for (i, &operating) in operating.iter().enumerate() {
        if operating {
            continue;
        }
        match stretches.last_mut() {
            Some(last) if last.end == i => last.end = i + 1,
            _ => stretches.push(i..i + 1),
        }
    }
    stretches.retain(|s| s.len() >= min_still);
    let mut taken = vec![false; stretches.len()];
    let mut right = 0;
    for keyframe in keyframes {
        if let Some(s) = stretches.iter().position(|s| s.contains(&keyframe.frame))
            && !taken[s]
        {
            taken[s] = true;
            right += 1;
        }
    }
    DemoKeyframes {
        frames: operating.len(),
        still_stretches: stretches.len(),
        keyframes: keyframes.len(),
        recall: right as f32 / stretches.len().max(1) as f32,
        precision: right as f32 / keyframes.len().max(1) as f32,
    }
}

/// Top-1 and top-5 exact-candidate accuracy, head accuracies and position errors.
fn extraction(extractor: &Extractor, samples: &[ExtractSample]) -> (f32, f32, [f32; 3], Vec<f32>) {
    let device = crate::device();
    let outputs: Vec<HeadOutputs> = in_batches(samples, |batch| {
        let (before, after) = ExtractSample::patches(batch, &device);
        extractor.forward(before, after).into_outputs()
    });
    let ranking = RankingConfig::default();
    let plate = lego::Plate::STANDARD;
    let (mut top1, mut top5) = (0usize, 0usize);
    let mut heads = [0usize; 3];
    let mut oriented = 0usize;
    let mut errors = Vec::with_capacity(samples.len());
    for (o, s) in outputs.iter().zip(samples) {
        // Positions are relative to the patch; rank in a patch laid at the plate's corner.
        let kind = BrickKind::ALL[s.kind];
        let ori = if s.ori == 1 {
            Orientation::AlongX
        } else {
            Orientation::AlongY
        };
        let [x, y, z] = s.position.map(|v| v.max(0.0) as u32);
        let truth = Brick::new(kind, Colour::ALL[s.colour], x, y, z, ori);
        let ranked = ranking.rank(o, [0, 0], plate);
        let place = ranked.iter().position(|c| c.brick.same_placement(&truth));
        top1 += usize::from(place == Some(0));
        top5 += usize::from(place.is_some_and(|p| p < 5));
        heads[0] += usize::from(metrics::argmax(&o.kind) == s.kind);
        if !kind.is_square() {
            oriented += 1;
            heads[1] += usize::from(metrics::argmax(&o.ori) == s.ori);
        }
        heads[2] += usize::from(metrics::argmax(&o.colour) == s.colour);
        errors.push(metrics::distance(o.position, s.position));
    }
    let n = samples.len().max(1) as f32;
    (
        top1 as f32 / n,
        top5 as f32 / n,
        [
            heads[0] as f32 / n,
            heads[1] as f32 / oriented.max(1) as f32,
            heads[2] as f32 / n,
        ],
        errors,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sliding::Keyframe;

    #[test]
    fn keyframes_in_distinct_still_stretches_count_once_and_short_runs_not_at_all() {
        let operating = [false, false, true, true, false, false, false, true, false];
        let at = |frame| Keyframe {
            frame,
            stretch: frame..frame + 1,
            confidence: 1.0,
        };
        let figures = demo_keyframes(&[at(0), at(1), at(5)], &operating, 2);
        assert_eq!((figures.still_stretches, figures.keyframes), (2, 3));
        assert_eq!(figures.recall, 1.0);
        assert!((figures.precision - 2.0 / 3.0).abs() < 1e-6);
    }

    #[test]
    fn quantiles_of_a_ramp() {
        let q = Quantiles::of((0..=100).map(|v| v as f32).collect());
        assert_eq!((q.p50, q.p90, q.p99, q.max), (50.0, 90.0, 99.0, 100.0));
    }
}
