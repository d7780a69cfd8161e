//! Training: a seeded minibatch loop with Adam, and per-epoch validation metrics.
//!
//! [`train`] runs any [`Objective`]; [`KeyframeObjective`], [`ExtractObjective`] and
//! [`VerifyObjective`] are the three networks'. The same seed, data and configuration give the
//! same weights: the seed initialises burn's generator (weight initialisation) and a ChaCha8
//! generator that shuffles the training set every epoch.
//!
//! The learning rate follows a cosine from its initial value down to a twentieth of it at the
//! last epoch, and the network returned is the one after the epoch with the lowest validation
//! loss (the last epoch's is not always the best: the validation loss of a small set moves).

use burn::module::Module;
use burn::nn::loss::CrossEntropyLossConfig;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::activation::sigmoid;
use burn::tensor::{Device, Tensor};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use crate::extract::Extractor;
use crate::keyframe::KeyframeNet;
use crate::training::metrics;
use crate::training::samples::{ExtractSample, KeyframeSample, VerifySample, classes, floats};
use crate::verify::Verifier;

/// Settings of a training run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrainConfig {
    /// Passes over the training set.
    pub epochs: usize,
    /// Samples per optimiser step.
    pub batch_size: usize,
    /// Adam's learning rate.
    pub learning_rate: f64,
    /// Seeds weight initialisation and shuffling.
    pub seed: u64,
}

impl Default for TrainConfig {
    /// 10 epochs of 32-sample batches at learning rate 10⁻³, seed 0.
    fn default() -> Self {
        TrainConfig {
            epochs: 10,
            batch_size: 32,
            learning_rate: 1e-3,
            seed: 0,
        }
    }
}

/// What a network learns from: its loss on a batch and its metrics on a validation set.
pub trait Objective {
    /// The network.
    type Model: Module;
    /// One training example.
    type Sample;
    /// A fresh network on `device`.
    fn init(&self, device: &Device) -> Self::Model;
    /// The mean loss of `model` on `batch` (a `[1]` tensor).
    fn loss(&self, model: &Self::Model, batch: &[&Self::Sample], device: &Device) -> Tensor<1>;
    /// Named validation metrics of `model` on `samples`.
    fn metrics(
        &self,
        model: &Self::Model,
        samples: &[Self::Sample],
        device: &Device,
    ) -> Vec<(&'static str, f32)>;
}

/// One epoch's figures.
#[derive(Debug, Clone, PartialEq)]
pub struct EpochReport {
    /// 1-based epoch number.
    pub epoch: usize,
    /// Mean training loss over the epoch's batches.
    pub train_loss: f32,
    /// Loss on the validation set after the epoch.
    pub valid_loss: f32,
    /// The objective's validation metrics after the epoch.
    pub metrics: Vec<(&'static str, f32)>,
}

/// What [`train`] reports while it runs.
#[derive(Debug, Clone, PartialEq)]
pub enum Progress {
    /// A batch was trained on: how many of the epoch's batches are done, of how many.
    Batch {
        /// Batches done this epoch.
        done: usize,
        /// Batches per epoch.
        total: usize,
    },
    /// An epoch ended.
    Epoch(EpochReport),
}

/// Why [`train`] gave no network: a loss stopped being a finite number, so every weight after it
/// would be meaningless.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "the {which} loss is {loss} in epoch {epoch}: training diverged (a lower learning rate may help)"
)]
pub struct Diverged {
    /// The 1-based epoch it happened in.
    pub epoch: usize,
    /// `"training"` or `"validation"`.
    pub which: &'static str,
    /// The loss.
    pub loss: f32,
}

/// Trains a fresh network for `objective` on `train_set`, validating on `valid_set` after each
/// epoch; returns the network after the epoch of lowest validation loss (for inference, without
/// autodiff) and the epoch reports. Stops at the first batch or validation whose loss is not
/// finite, with no network.
pub fn train<O: Objective>(
    objective: &O,
    train_set: &[O::Sample],
    valid_set: &[O::Sample],
    config: TrainConfig,
    mut progress: impl FnMut(Progress),
) -> Result<(O::Model, Vec<EpochReport>), Diverged> {
    let plain = crate::device();
    let device = plain.clone().autodiff();
    let mut model = crate::seeded(config.seed, &device, |device| objective.init(device));
    let mut optimiser = AdamConfig::new().init();
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let mut order: Vec<usize> = (0..train_set.len()).collect();
    let batch_size = config.batch_size.max(1);
    let total = order.len().div_ceil(batch_size);
    let mut reports = Vec::with_capacity(config.epochs);
    let mut best: Option<(f32, O::Model)> = None;
    for epoch in 1..=config.epochs {
        let progress_through = (epoch - 1) as f64 / config.epochs.max(2).saturating_sub(1) as f64;
        let learning_rate = config.learning_rate
            * (0.05 + 0.95 * 0.5 * (1.0 + (std::f64::consts::PI * progress_through).cos()));
        order.shuffle(&mut rng);
        let mut loss_sum = 0.0;
        for (done, indices) in order.chunks(batch_size).enumerate() {
            let batch: Vec<&O::Sample> = indices.iter().map(|&i| &train_set[i]).collect();
            let loss = objective.loss(&model, &batch, &device);
            let value = loss.clone().into_scalar::<f32>();
            finite(value, epoch, "training")?;
            loss_sum += value;
            let grads = GradientsParams::from_grads(loss.backward(), &model);
            model = optimiser.step(learning_rate, model, grads);
            progress(Progress::Batch {
                done: done + 1,
                total,
            });
        }
        let valid = model.valid();
        let report = EpochReport {
            epoch,
            train_loss: loss_sum / total.max(1) as f32,
            valid_loss: mean_loss(objective, &valid, valid_set, batch_size, &plain),
            metrics: objective.metrics(&valid, valid_set, &plain),
        };
        finite(report.valid_loss, epoch, "validation")?;
        progress(Progress::Epoch(report.clone()));
        if best
            .as_ref()
            .is_none_or(|(loss, _)| report.valid_loss < *loss)
        {
            best = Some((report.valid_loss, valid));
        }
        reports.push(report);
    }
    let model = best.map_or_else(|| model.valid(), |(_, model)| model);
    Ok((model, reports))
}

/// `Ok` when `loss` is a finite number, else the [`Diverged`] of `epoch`.
fn finite(loss: f32, epoch: usize, which: &'static str) -> Result<(), Diverged> {
    if loss.is_finite() {
        Ok(())
    } else {
        Err(Diverged { epoch, which, loss })
    }
}

/// The mean loss of `model` over `samples` in batches (0 for no samples).
pub fn mean_loss<O: Objective>(
    objective: &O,
    model: &O::Model,
    samples: &[O::Sample],
    batch_size: usize,
    device: &Device,
) -> f32 {
    let mut sum = 0.0;
    for chunk in samples.chunks(batch_size.max(1)) {
        let batch: Vec<&O::Sample> = chunk.iter().collect();
        sum += objective.loss(model, &batch, device).into_scalar::<f32>() * chunk.len() as f32;
    }
    sum / samples.len().max(1) as f32
}

/// Mean binary cross-entropy of `logits` against 0/1 `targets`, computed stably as
/// max(z, 0) − z·y + ln(1 + e^−|z|).
fn binary_cross_entropy(logits: Tensor<1>, targets: Tensor<1>) -> Tensor<1> {
    let softplus_tail = logits.clone().abs().neg().exp().log1p();
    (logits.clone().clamp_min(0.0) - logits * targets + softplus_tail).mean()
}

/// The values of a `[n]` network output.
pub(crate) fn values(tensor: Tensor<1>) -> Vec<f32> {
    tensor
        .into_data()
        .try_into_vec::<f32>()
        .expect("network outputs are f32")
}

/// `run` on `samples` in batches of 64, the results in order.
pub(crate) fn in_batches<S, T>(samples: &[S], mut run: impl FnMut(&[&S]) -> Vec<T>) -> Vec<T> {
    samples
        .chunks(64)
        .flat_map(|chunk| run(&chunk.iter().collect::<Vec<_>>()))
        .collect()
}

/// The keyframe network's objective: binary cross-entropy on "operating".
#[derive(Debug, Clone)]
pub struct KeyframeObjective {
    /// The network's configuration.
    pub config: crate::KeyframeNetConfig,
}

impl Default for KeyframeObjective {
    /// The default network.
    fn default() -> Self {
        KeyframeObjective {
            config: crate::KeyframeNetConfig::new(),
        }
    }
}

impl Objective for KeyframeObjective {
    type Model = KeyframeNet;
    type Sample = KeyframeSample;

    fn init(&self, device: &Device) -> KeyframeNet {
        self.config.init(device)
    }

    fn loss(&self, model: &KeyframeNet, batch: &[&KeyframeSample], device: &Device) -> Tensor<1> {
        let targets = floats(
            batch.iter().map(|s| f32::from(s.operating)).collect(),
            device,
        );
        binary_cross_entropy(
            model.forward(KeyframeSample::frames(batch, device)),
            targets,
        )
    }

    /// `accuracy`: the share of frames classified right at probability 0.5.
    fn metrics(
        &self,
        model: &KeyframeNet,
        samples: &[KeyframeSample],
        device: &Device,
    ) -> Vec<(&'static str, f32)> {
        let p = in_batches(samples, |batch| {
            values(model.probability(KeyframeSample::frames(batch, device)))
        });
        let labels: Vec<bool> = samples.iter().map(|s| s.operating).collect();
        vec![("accuracy", metrics::accuracy(&p, &labels, 0.5))]
    }
}

/// The extractor's objective: cross-entropy on type, orientation and colour plus
/// [`ExtractObjective::position_weight`] times the mean squared position error (studs², layers²).
#[derive(Debug, Clone)]
pub struct ExtractObjective {
    /// The network's configuration.
    pub config: crate::ExtractorConfig,
    /// Weight of the position term.
    pub position_weight: f32,
}

impl Default for ExtractObjective {
    /// The default network, position weight 1.
    fn default() -> Self {
        ExtractObjective {
            config: crate::ExtractorConfig::new(),
            position_weight: 1.0,
        }
    }
}

impl Objective for ExtractObjective {
    type Model = Extractor;
    type Sample = ExtractSample;

    fn init(&self, device: &Device) -> Extractor {
        self.config.init(device)
    }

    fn loss(&self, model: &Extractor, batch: &[&ExtractSample], device: &Device) -> Tensor<1> {
        let (before, after) = ExtractSample::patches(batch, device);
        let out = model.forward(before, after);
        let ce = CrossEntropyLossConfig::new().init(device);
        let kind = ce.forward(out.kind, classes(batch.iter().map(|s| s.kind), device));
        let ori = ce.forward(out.ori, classes(batch.iter().map(|s| s.ori), device));
        let colour = ce.forward(out.colour, classes(batch.iter().map(|s| s.colour), device));
        let truth: Vec<f32> = batch.iter().flat_map(|s| s.position).collect();
        let truth = floats(truth, device).reshape([batch.len(), 3]);
        let position = (out.position - truth).square().mean();
        kind + ori + colour + position.mul_scalar(self.position_weight)
    }

    /// `type`, `ori`, `colour`: head accuracies; `position_error`: mean Euclidean distance of μ
    /// from the truth (studs and layers); `position_exact`: the share with round(μ) = truth.
    fn metrics(
        &self,
        model: &Extractor,
        samples: &[ExtractSample],
        device: &Device,
    ) -> Vec<(&'static str, f32)> {
        let outputs = in_batches(samples, |batch| {
            let (before, after) = ExtractSample::patches(batch, device);
            model.forward(before, after).into_outputs()
        });
        let n = samples.len().max(1) as f32;
        let share = |hit: &dyn Fn(&crate::HeadOutputs, &ExtractSample) -> bool| {
            outputs
                .iter()
                .zip(samples)
                .filter(|(o, s)| hit(o, s))
                .count() as f32
                / n
        };
        let errors: Vec<f32> = outputs
            .iter()
            .zip(samples)
            .map(|(o, s)| metrics::distance(o.position, s.position))
            .collect();
        vec![
            ("type", share(&|o, s| metrics::argmax(&o.kind) == s.kind)),
            ("ori", share(&|o, s| metrics::argmax(&o.ori) == s.ori)),
            (
                "colour",
                share(&|o, s| metrics::argmax(&o.colour) == s.colour),
            ),
            ("position_error", errors.iter().sum::<f32>() / n),
            (
                "position_exact",
                share(&|o, s| {
                    o.position
                        .iter()
                        .zip(s.position)
                        .all(|(m, t)| m.round() == t)
                }),
            ),
        ]
    }
}

/// The verifier's objective: binary cross-entropy on "the candidate matches".
#[derive(Debug, Clone)]
pub struct VerifyObjective {
    /// The network's configuration.
    pub config: crate::VerifierConfig,
}

impl Default for VerifyObjective {
    /// The default network.
    fn default() -> Self {
        VerifyObjective {
            config: crate::VerifierConfig::new(),
        }
    }
}

impl Objective for VerifyObjective {
    type Model = Verifier;
    type Sample = VerifySample;

    fn init(&self, device: &Device) -> Verifier {
        self.config.init(device)
    }

    fn loss(&self, model: &Verifier, batch: &[&VerifySample], device: &Device) -> Tensor<1> {
        let targets = floats(batch.iter().map(|s| f32::from(s.matches)).collect(), device);
        binary_cross_entropy(model.forward(VerifySample::input(batch, device)), targets)
    }

    /// `accuracy` at s = 0.5 and `roc_auc`.
    fn metrics(
        &self,
        model: &Verifier,
        samples: &[VerifySample],
        device: &Device,
    ) -> Vec<(&'static str, f32)> {
        let s = in_batches(samples, |batch| {
            values(sigmoid(model.forward(VerifySample::input(batch, device))))
        });
        let labels: Vec<bool> = samples.iter().map(|s| s.matches).collect();
        vec![
            ("accuracy", metrics::accuracy(&s, &labels, 0.5)),
            ("roc_auc", metrics::roc_auc(&s, &labels)),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::training::samples::FRAME_SHAPE;
    use rand::RngExt;

    /// Frames of noise in which "operating" frames carry a bright skin-coloured square somewhere:
    /// a task the network can only learn by looking at the pixels.
    fn toy_frames(n: usize, seed: u64) -> Vec<KeyframeSample> {
        let [c, h, w] = FRAME_SHAPE;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|i| {
                let operating = i % 2 == 0;
                // Colour is noise, the motion channels nearly still; a hand is a skin-coloured
                // square that also moves.
                let mut frame: Vec<f32> = (0..c * h * w)
                    .map(|i| rng.random::<f32>() * if i < 3 * h * w { 0.5 } else { 0.05 })
                    .collect();
                if operating {
                    let (y0, x0) = (rng.random_range(0..h - 12), rng.random_range(0..w - 12));
                    for (channel, value) in [0.9, 0.7, 0.6, 0.4, 0.4].into_iter().enumerate() {
                        for y in y0..y0 + 12 {
                            for x in x0..x0 + 12 {
                                frame[(channel * h + y) * w + x] = value;
                            }
                        }
                    }
                }
                KeyframeSample { frame, operating }
            })
            .collect()
    }

    fn short_run(seed: u64) -> Vec<EpochReport> {
        let train_set = toy_frames(96, 1);
        let valid_set = toy_frames(32, 2);
        let config = TrainConfig {
            epochs: 12,
            batch_size: 16,
            learning_rate: 6e-3,
            seed,
        };
        train(
            &KeyframeObjective::default(),
            &train_set,
            &valid_set,
            config,
            |_| {},
        )
        .unwrap()
        .1
    }

    /// The keyframe objective with its loss multiplied past any finite number.
    struct Exploding(KeyframeObjective);

    impl Objective for Exploding {
        type Model = KeyframeNet;
        type Sample = KeyframeSample;

        fn init(&self, device: &Device) -> KeyframeNet {
            self.0.init(device)
        }

        fn loss(
            &self,
            model: &KeyframeNet,
            batch: &[&KeyframeSample],
            device: &Device,
        ) -> Tensor<1> {
            self.0.loss(model, batch, device).mul_scalar(f32::INFINITY)
        }

        fn metrics(
            &self,
            model: &KeyframeNet,
            samples: &[KeyframeSample],
            device: &Device,
        ) -> Vec<(&'static str, f32)> {
            self.0.metrics(model, samples, device)
        }
    }

    #[test]
    fn a_loss_that_is_not_finite_stops_training_without_a_network() {
        let config = TrainConfig {
            epochs: 3,
            batch_size: 8,
            ..TrainConfig::default()
        };
        let mut epochs_reported = 0;
        let result = train(
            &Exploding(KeyframeObjective::default()),
            &toy_frames(16, 1),
            &toy_frames(8, 2),
            config,
            |progress| epochs_reported += usize::from(matches!(progress, Progress::Epoch(_))),
        );
        let Err(err) = result else {
            panic!("training did not stop on a loss that is not finite");
        };
        assert_eq!((err.epoch, err.which), (1, "training"));
        assert_eq!(epochs_reported, 0);
        assert!(
            err.to_string().contains("in epoch 1: training diverged"),
            "{err}"
        );
    }

    #[test]
    fn a_short_training_run_lowers_the_loss_and_repeats_exactly() {
        let first = short_run(7);
        // Training keeps the epoch of lowest validation loss.
        let start = &first[0];
        let kept = first
            .iter()
            .min_by(|a, b| a.valid_loss.total_cmp(&b.valid_loss))
            .unwrap();
        assert!(
            kept.valid_loss < 0.5 * start.valid_loss && kept.train_loss < start.train_loss,
            "{first:?}"
        );
        assert!(
            kept.metrics[0].1 >= 0.9,
            "validation accuracy {:?}",
            kept.metrics
        );
        assert_eq!(first, short_run(7), "same seed, different run");
    }
}
