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
//! which is what makes ≥ 300 frames/s on two CPU cores possible. [`keyframe_input`] makes it
//! from a frame; [`KeyframeNet::operating`] judges frames.

use burn::config::Config;
use burn::module::Module;
use burn::tensor::activation::sigmoid;
use burn::tensor::{Device, Tensor, TensorData};
use rgbd::RgbdFrame;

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

    /// The probability that a person is operating in each of `frames` (one batch).
    pub fn operating(&self, frames: &[&RgbdFrame]) -> Vec<f32> {
        let input: Vec<f32> = frames.iter().flat_map(|f| keyframe_input(f)).collect();
        let shape = [frames.len(), 3, KEYFRAME_HEIGHT, KEYFRAME_WIDTH];
        let batch = Tensor::from_data(TensorData::new(input, shape), &crate::device());
        self.probability(batch)
            .into_data()
            .try_into_vec::<f32>()
            .expect("network outputs are f32")
    }
}

/// A frame's colour box-averaged to `[3, KEYFRAME_HEIGHT, KEYFRAME_WIDTH]`, values in [0, 1].
pub fn keyframe_input(frame: &RgbdFrame) -> Vec<f32> {
    let (w, h) = (frame.width as usize, frame.height as usize);
    let mut out = vec![0.0; 3 * KEYFRAME_HEIGHT * KEYFRAME_WIDTH];
    for oy in 0..KEYFRAME_HEIGHT {
        let (y0, y1) = (
            oy * h / KEYFRAME_HEIGHT,
            ((oy + 1) * h / KEYFRAME_HEIGHT).max(oy * h / KEYFRAME_HEIGHT + 1),
        );
        for ox in 0..KEYFRAME_WIDTH {
            let (x0, x1) = (
                ox * w / KEYFRAME_WIDTH,
                ((ox + 1) * w / KEYFRAME_WIDTH).max(ox * w / KEYFRAME_WIDTH + 1),
            );
            let mut sum = [0u32; 3];
            for y in y0..y1.min(h) {
                for x in x0..x1.min(w) {
                    let i = 3 * (y * w + x);
                    for (total, &value) in sum.iter_mut().zip(&frame.colour[i..i + 3]) {
                        *total += u32::from(value);
                    }
                }
            }
            let n = ((y1.min(h) - y0) * (x1.min(w) - x0)).max(1) as f32 * 255.0;
            for c in 0..3 {
                out[(c * KEYFRAME_HEIGHT + oy) * KEYFRAME_WIDTH + ox] = sum[c] as f32 / n;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keyframe_input_averages_the_colour_down() {
        let mut frame = RgbdFrame::new(640, 480);
        for (i, byte) in frame.colour.iter_mut().enumerate() {
            // Left half white, right half black, red channel only.
            let pixel = i / 3;
            *byte = if i % 3 == 0 && pixel % 640 < 320 {
                255
            } else {
                0
            };
        }
        let input = keyframe_input(&frame);
        assert_eq!(input.len(), 3 * KEYFRAME_HEIGHT * KEYFRAME_WIDTH);
        assert_eq!(input[0], 1.0);
        assert_eq!(input[KEYFRAME_WIDTH - 1], 0.0);
        assert_eq!(input[KEYFRAME_HEIGHT * KEYFRAME_WIDTH], 0.0);
    }
}
