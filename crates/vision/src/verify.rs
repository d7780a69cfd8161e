//! Stage 3's network: does the twin's rendering of a candidate look like what the camera saw?
//!
//! As in the paper: four towers of three convolutions (observed colour, observed depth, twin
//! colour, twin depth of the candidate's end state), their features concatenated, then three fully
//! connected layers with ReLU between them. The output is a similarity s in [0, 1]; the pipeline
//! accepts a candidate when s ≥ δ_s.
//!
//! # Input
//! Four patches of [`PATCH_SIZE`] x [`PATCH_SIZE`] pixels cut around the same plate cell (see
//! [`crate::patch`]): colours in [0, 1], depths as height in layers above the bottom of the
//! candidate ([`relative_heights`]: a brick on a tower of five reads as one on the plate, so
//! what the network learns low down holds up there, and the tower's absolute height, the same
//! in both pictures, is no information). The twin's
//! towers also see the residual, observed minus twin, beside their own image (6 channels for
//! colour, 2 for depth): the question is whether two aligned pictures agree everywhere, and the
//! residual puts each pixel's answer where a convolution reads it instead of leaving the
//! comparison to the fully connected layers across flattened features.

use burn::config::Config;
use burn::module::Module;
use burn::tensor::activation::sigmoid;
use burn::tensor::{Device, Tensor, TensorData};

use crate::patch::{PATCH_SIZE, PlateView};
use crate::tower::{ConvTower, ConvTowerConfig, Mlp, MlpConfig};

/// Heights below the candidate's bottom read as this many layers under it, at most: how far
/// the surroundings drop does not say whether the candidate matches.
const RELATIVE_FLOOR: f32 = -2.0;

/// `heights` (layers above the plate) as the verifier reads them for a candidate in `layer`:
/// layers above the candidate's bottom (`layer − 1`), no lower than [`RELATIVE_FLOOR`].
pub fn relative_heights(heights: &[f32], layer: u32) -> Vec<f32> {
    let bottom = layer.saturating_sub(1) as f32;
    heights
        .iter()
        .map(|h| (h - bottom).max(RELATIVE_FLOOR))
        .collect()
}

/// Configuration of a [`Verifier`].
#[derive(Config, Debug)]
pub struct VerifierConfig {
    /// Output channels of each tower's three convolutions.
    #[config(default = "[8, 16, 32]")]
    pub channels: [usize; 3],
    /// Widths of the two hidden fully connected layers.
    #[config(default = "[128, 32]")]
    pub hidden: [usize; 2],
}

/// The verifier.
#[derive(Module, Debug)]
pub struct Verifier {
    observed_colour: ConvTower,
    observed_depth: ConvTower,
    twin_colour: ConvTower,
    twin_depth: ConvTower,
    head: Mlp,
}

/// One batch of the verifier's four inputs.
#[derive(Debug, Clone)]
pub struct VerifierInput {
    /// Observed colour `[n, 3, PATCH_SIZE, PATCH_SIZE]`.
    pub observed_colour: Tensor<4>,
    /// Observed height in layers above the candidate's bottom ([`relative_heights`]),
    /// `[n, 1, PATCH_SIZE, PATCH_SIZE]`.
    pub observed_depth: Tensor<4>,
    /// The twin's colour rendering of the candidate's end state.
    pub twin_colour: Tensor<4>,
    /// The twin's height rendering of the candidate's end state, as the observed one.
    pub twin_depth: Tensor<4>,
}

impl VerifierConfig {
    /// A network with freshly initialised weights.
    pub fn init(&self, device: &Device) -> Verifier {
        let colour = ConvTowerConfig::new(3, self.channels);
        let depth = ConvTowerConfig::new(1, self.channels);
        let twin_colour = ConvTowerConfig::new(6, self.channels);
        let twin_depth = ConvTowerConfig::new(2, self.channels);
        let features = 4 * colour.features(PATCH_SIZE, PATCH_SIZE);
        let [a, b] = self.hidden;
        Verifier {
            observed_colour: colour.init(device),
            observed_depth: depth.init(device),
            twin_colour: twin_colour.init(device),
            twin_depth: twin_depth.init(device),
            head: MlpConfig::new(vec![features, a, b, 1]).init(device),
        }
    }
}

impl Verifier {
    /// The similarity logits `[n]` (positive: the candidate matches the observation).
    pub fn forward(&self, input: VerifierInput) -> Tensor<1> {
        let with_residual = |twin: Tensor<4>, observed: Tensor<4>| {
            Tensor::cat(vec![twin.clone(), observed - twin], 1)
        };
        let twin_colour = with_residual(input.twin_colour, input.observed_colour.clone());
        let twin_depth = with_residual(input.twin_depth, input.observed_depth.clone());
        let features = Tensor::cat(
            vec![
                self.observed_colour.forward(input.observed_colour),
                self.observed_depth.forward(input.observed_depth),
                self.twin_colour.forward(twin_colour),
                self.twin_depth.forward(twin_depth),
            ],
            1,
        );
        self.head.forward(features).flatten(0, 1)
    }

    /// The similarity s in [0, 1] of each pair, `[n]`.
    pub fn similarity(&self, input: VerifierInput) -> Tensor<1> {
        sigmoid(self.forward(input))
    }

    /// The similarity s in [0, 1] of each comparison, in order (one batch).
    pub fn score(&self, comparisons: &[Comparison]) -> Vec<f32> {
        let (mut observed_colour, mut observed_height) = (Vec::new(), Vec::new());
        let (mut twin_colour, mut twin_height) = (Vec::new(), Vec::new());
        for c in comparisons {
            twin_colour.extend_from_slice(&c.twin.colour);
            twin_height.extend(relative_heights(&c.twin.height, c.layer));
            observed_colour.extend_from_slice(&c.observed.colour);
            observed_height.extend(relative_heights(&c.observed.height, c.layer));
        }
        let batch = comparisons.len();
        let device = crate::device();
        let tensor = |values: Vec<f32>, channels: usize| {
            Tensor::from_data(
                TensorData::new(values, [batch, channels, PATCH_SIZE, PATCH_SIZE]),
                &device,
            )
        };
        let input = VerifierInput {
            observed_colour: tensor(observed_colour, 3),
            observed_depth: tensor(observed_height, 1),
            twin_colour: tensor(twin_colour, 3),
            twin_depth: tensor(twin_height, 1),
        };
        self.similarity(input)
            .into_data()
            .try_into_vec::<f32>()
            .expect("network outputs are f32")
    }
}

/// An observed patch and the twin's patch of a candidate's end state, as the verifier compares
/// them: heights read relative to the candidate's `layer` ([`relative_heights`]).
#[derive(Clone, Copy, Debug)]
pub struct Comparison<'a> {
    /// What the camera saw.
    pub observed: &'a PlateView,
    /// The twin's render of the plan with the candidate.
    pub twin: &'a PlateView,
    /// The candidate's layer.
    pub layer: u32,
}
