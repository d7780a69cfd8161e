//! Stage 1's network: is a person operating in this colour frame?
//!
//! As in the paper: three convolutions, each followed by ReLU and 2x2 max-pooling, then three fully
//! connected layers with ReLU between them. The output is one logit; [`KeyframeNet::probability`]
//! turns it into the probability that a person is operating.
//!
//! # Input
//! One RGB frame (colour aligned to depth, 4:3) downsampled by area averaging to
//! [`KEYFRAME_WIDTH`] x [`KEYFRAME_HEIGHT`] (640x480 divided by 10), channels first, values in
//! [0, 1]. The question, "is a hand or arm over the plate?", is about objects that cover a large
//! part of the view: a hand over the plate is still about ten pixels across at this size, so more
//! pixels would only cost speed. At this size the network is ≈ 2.5 M multiply-adds per frame,
//! which is what makes ≥ 300 frames/s on two CPU cores possible.

use burn::config::Config;
use burn::module::Module;
use burn::tensor::activation::sigmoid;
use burn::tensor::{Device, Tensor};

use crate::tower::{ConvTower, ConvTowerConfig, Mlp, MlpConfig};

/// Width of the keyframe network's input in pixels.
pub const KEYFRAME_WIDTH: usize = 64;
/// Height of the keyframe network's input in pixels.
pub const KEYFRAME_HEIGHT: usize = 48;

/// Configuration of a [`KeyframeNet`].
#[derive(Config, Debug)]
pub struct KeyframeNetConfig {
    /// Output channels of the three convolutions.
    #[config(default = "[8, 16, 32]")]
    pub channels: [usize; 3],
    /// Widths of the two hidden fully connected layers.
    #[config(default = "[64, 32]")]
    pub hidden: [usize; 2],
}

/// The keyframe detector.
#[derive(Module, Debug)]
pub struct KeyframeNet {
    tower: ConvTower,
    head: Mlp,
}

impl KeyframeNetConfig {
    /// A network with freshly initialised weights.
    pub fn init(&self, device: &Device) -> KeyframeNet {
        let tower = ConvTowerConfig::new(3, self.channels);
        let features = tower.features(KEYFRAME_HEIGHT, KEYFRAME_WIDTH);
        KeyframeNet {
            tower: tower.init(device),
            head: MlpConfig::new(vec![features, self.hidden[0], self.hidden[1], 1]).init(device),
        }
    }
}

impl KeyframeNet {
    /// Frames `[n, 3, KEYFRAME_HEIGHT, KEYFRAME_WIDTH]` to logits `[n]` (positive: operating).
    pub fn forward(&self, frames: Tensor<4>) -> Tensor<1> {
        self.head.forward(self.tower.forward(frames)).flatten(0, 1)
    }

    /// Frames `[n, 3, KEYFRAME_HEIGHT, KEYFRAME_WIDTH]` to the probability that a person is
    /// operating in each, `[n]`.
    pub fn probability(&self, frames: Tensor<4>) -> Tensor<1> {
        sigmoid(self.forward(frames))
    }
}
