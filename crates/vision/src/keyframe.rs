//! Stage 1's network: is a person operating at this frame?
//!
//! As in the paper: three convolutions, each followed by ReLU and 2x2 max-pooling, then three fully
//! connected layers with ReLU between them. The output is one logit; [`KeyframeNet::probability`]
//! turns it into the probability that a person is operating.
//!
//! # Input
//! The frame's colour and how the view moved ([`crate::keyframe_input`]), at
//! [`KEYFRAME_WIDTH`] x [`KEYFRAME_HEIGHT`] (640x480 divided by 10). The question, "is a hand or
//! arm operating over the plate?", is about objects that cover a large part of the view: a hand
//! over the plate is still about ten pixels across at this size, so more pixels would only cost
//! speed. At this size the network is ≈ 3 M multiply-adds per frame, which is what makes ≥ 300
//! frames/s on two CPU cores possible. [`MotionWindow`] makes the inputs of a recording's
//! frames in order; [`KeyframeNet::operating`] judges them.

use burn::config::Config;
use burn::module::Module;
use burn::tensor::activation::sigmoid;
use burn::tensor::{Device, Tensor, TensorData};

pub use crate::keyframe_input::{KEYFRAME_CHANNELS, KEYFRAME_HEIGHT, KEYFRAME_WIDTH, MotionWindow};
use crate::tower::{ConvTower, ConvTowerConfig, Mlp, MlpConfig};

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
        let tower = ConvTowerConfig::new(KEYFRAME_CHANNELS, self.channels);
        let features = tower.features(KEYFRAME_HEIGHT, KEYFRAME_WIDTH);
        KeyframeNet {
            tower: tower.init(device),
            head: MlpConfig::new(vec![features, self.hidden[0], self.hidden[1], 1]).init(device),
        }
    }
}

impl KeyframeNet {
    /// Frames `[n, KEYFRAME_CHANNELS, KEYFRAME_HEIGHT, KEYFRAME_WIDTH]` to logits `[n]` (positive: operating).
    pub fn forward(&self, frames: Tensor<4>) -> Tensor<1> {
        self.head.forward(self.tower.forward(frames)).flatten(0, 1)
    }

    /// Frames `[n, KEYFRAME_CHANNELS, KEYFRAME_HEIGHT, KEYFRAME_WIDTH]` to the probability that a person is
    /// operating in each, `[n]`.
    pub fn probability(&self, frames: Tensor<4>) -> Tensor<1> {
        sigmoid(self.forward(frames))
    }

    /// The probability that a person is operating at each of `inputs` (one batch, each made
    /// by [`MotionWindow::push`]).
    pub fn operating(&self, inputs: &[Vec<f32>]) -> Vec<f32> {
        let flat: Vec<f32> = inputs.iter().flatten().copied().collect();
        let shape = [
            inputs.len(),
            KEYFRAME_CHANNELS,
            KEYFRAME_HEIGHT,
            KEYFRAME_WIDTH,
        ];
        let batch = Tensor::from_data(TensorData::new(flat, shape), &crate::device());
        self.probability(batch)
            .into_data()
            .try_into_vec::<f32>()
            .expect("network outputs are f32")
    }
}
