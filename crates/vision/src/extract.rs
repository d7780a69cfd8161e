//! Stage 2's network: which brick was placed between two consecutive keyframes, and where?
//!
//! As in the paper: one tower of three convolutions per keyframe of the pair (RGB-D input), their
//! features concatenated, then four fully connected layers with ReLU between them. The last layer
//! holds the heads: brick type (logits over [`BrickKind::ALL`]), orientation (2 logits, index
//! [`Orientation::ori`]), colour (logits over [`Colour::ALL`], our addition: the paper keeps
//! colour in its brick id) and the position mean μ = (μx, μy, μz).
//!
//! # Input
//! Each keyframe is an RGB-D patch of [`PATCH_SIZE`] x [`PATCH_SIZE`] pixels, channels first:
//! red, green, blue in [0, 1] and the height above the plate in layers (see
//! [`crate::patch`] for how a frame becomes a patch). μx and μy are in studs from the patch's
//! origin cell, μz is the layer (1-based), so that the network never has to learn where on the
//! 48x48 plate the patch was cut. The after tower also reads the change, after minus before
//! (8 channels): the brick is what changed, and a convolution finds its footprint in the
//! difference directly.

use burn::config::Config;
use burn::module::Module;
use burn::tensor::activation::softmax;
use burn::tensor::{Device, Tensor, TensorData};
use lego::{BrickKind, Colour};

use crate::patch::{PATCH_SIZE, PATCH_STUDS, PlateView, RGBD_CHANNELS};
use crate::tower::{ConvTower, ConvTowerConfig, Mlp, MlpConfig};

#[cfg(doc)]
use lego::Orientation;

/// Logits in the extractor's output row, in order: types, orientations, colours, then μ.
const TYPES: usize = BrickKind::ALL.len();
const ORIENTATIONS: usize = 2;
const COLOURS: usize = Colour::ALL.len();
const POSITION: usize = 3;
/// What the position head adds to its raw output: a brick near the middle of the patch (the
/// patch is centred on the change) on the first layer. The head then learns offsets of a few
/// studs instead of values near 8, so that the position loss starts small and does not swamp
/// the classification heads early in training.
const POSITION_PRIOR: [f32; 3] = [
    PATCH_STUDS as f32 / 2.0 - 1.0,
    PATCH_STUDS as f32 / 2.0 - 1.0,
    1.0,
];

/// Configuration of an [`Extractor`].
#[derive(Config, Debug)]
pub struct ExtractorConfig {
    /// Output channels of each tower's three convolutions.
    #[config(default = "[16, 32, 32]")]
    pub channels: [usize; 3],
    /// Widths of the three hidden fully connected layers (the fourth layer is the heads).
    #[config(default = "[256, 128, 64]")]
    pub hidden: [usize; 3],
}

/// The task extractor.
#[derive(Module, Debug)]
pub struct Extractor {
    before: ConvTower,
    after: ConvTower,
    head: Mlp,
}

/// What the extractor says about a batch of keyframe pairs.
#[derive(Debug, Clone)]
pub struct Extraction {
    /// Brick type logits `[n, BrickKind::ALL.len()]`.
    pub kind: Tensor<2>,
    /// Orientation logits `[n, 2]`.
    pub ori: Tensor<2>,
    /// Colour logits `[n, Colour::ALL.len()]`.
    pub colour: Tensor<2>,
    /// Position mean `[n, 3]`: studs from the patch origin along x and y, and the layer.
    pub position: Tensor<2>,
}

impl ExtractorConfig {
    /// A network with freshly initialised weights.
    pub fn init(&self, device: &Device) -> Extractor {
        let tower = ConvTowerConfig::new(RGBD_CHANNELS, self.channels);
        let with_change = ConvTowerConfig::new(2 * RGBD_CHANNELS, self.channels);
        let features = 2 * tower.features(PATCH_SIZE, PATCH_SIZE);
        let outputs = TYPES + ORIENTATIONS + COLOURS + POSITION;
        let [a, b, c] = self.hidden;
        Extractor {
            before: tower.init(device),
            after: with_change.init(device),
            head: MlpConfig::new(vec![features, a, b, c, outputs]).init(device),
        }
    }
}

impl Extractor {
    /// Keyframe patches before and after a step, each `[n, 4, PATCH_SIZE, PATCH_SIZE]`.
    pub fn forward(&self, before: Tensor<4>, after: Tensor<4>) -> Extraction {
        let change = after.clone() - before.clone();
        let features = Tensor::cat(
            vec![
                self.before.forward(before),
                self.after.forward(Tensor::cat(vec![after, change], 1)),
            ],
            1,
        );
        let out = self.head.forward(features);
        let mut start = 0;
        let mut take = |width: usize| {
            let part = out.clone().narrow(1, start, width);
            start += width;
            part
        };
        let (kind, ori, colour) = (take(TYPES), take(ORIENTATIONS), take(COLOURS));
        let position = take(POSITION);
        let prior = Tensor::<1>::from_floats(POSITION_PRIOR, &position.device()).unsqueeze_dim(0);
        Extraction {
            kind,
            ori,
            colour,
            position: position + prior,
        }
    }
}

impl Extractor {
    /// What the extractor reads from the patches of one step's keyframes, before and after.
    pub fn read(&self, before: &PlateView, after: &PlateView) -> HeadOutputs {
        let shape = [1, RGBD_CHANNELS, PATCH_SIZE, PATCH_SIZE];
        let patch =
            |v: &PlateView| Tensor::from_data(TensorData::new(v.rgbd(), shape), &crate::device());
        self.forward(patch(before), patch(after))
            .into_outputs()
            .remove(0)
    }
}

impl Extraction {
    /// The probabilities of every head and the position mean, one [`HeadOutputs`] per pair.
    pub fn into_outputs(self) -> Vec<HeadOutputs> {
        let kind = rows(softmax(self.kind, 1));
        let ori = rows(softmax(self.ori, 1));
        let colour = rows(softmax(self.colour, 1));
        let position = rows(self.position);
        kind.into_iter()
            .zip(ori)
            .zip(colour)
            .zip(position)
            .map(|(((kind, ori), colour), position)| HeadOutputs {
                kind,
                ori: [ori[0], ori[1]],
                colour,
                position: [position[0], position[1], position[2]],
            })
            .collect()
    }
}

/// One keyframe pair's extraction as plain numbers, what candidate ranking reads.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadOutputs {
    /// Probability of each [`BrickKind::ALL`] entry.
    pub kind: Vec<f32>,
    /// Probability of `ori = 0` and `ori = 1`.
    pub ori: [f32; 2],
    /// Probability of each [`Colour::ALL`] entry.
    pub colour: Vec<f32>,
    /// μ: studs from the patch origin along x and y, and the layer.
    pub position: [f32; 3],
}

/// The rows of a `[n, m]` tensor.
pub(crate) fn rows(tensor: Tensor<2>) -> Vec<Vec<f32>> {
    let [_, m] = tensor.dims();
    let values = tensor
        .into_data()
        .try_into_vec::<f32>()
        .expect("network outputs are f32");
    values.chunks(m.max(1)).map(<[f32]>::to_vec).collect()
}
