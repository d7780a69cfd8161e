//! The building blocks the three networks share: a convolution tower (3 × conv → ReLU → 2x2
//! max-pool, as in the paper) and a stack of fully connected layers with ReLU between them.

use burn::config::Config;
use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::pool::{MaxPool2d, MaxPool2dConfig};
use burn::nn::{Linear, LinearConfig, PaddingConfig2d, Relu};
use burn::tensor::{Device, Tensor};

/// Configuration of a [`ConvTower`].
#[derive(Config, Debug)]
pub struct ConvTowerConfig {
    /// Channels of the input image (3 for colour, 1 for depth, 4 for RGB-D).
    pub in_channels: usize,
    /// Output channels of the three convolutions.
    pub channels: [usize; 3],
    /// Side of the square convolution kernels ("same" padding keeps the size before pooling).
    #[config(default = 3)]
    pub kernel: usize,
}

/// Three convolutions, each followed by ReLU and 2x2 max-pooling: an input `[n, c, h, w]` becomes
/// `[n, channels[2], h / 8, w / 8]` (each pooling floors).
///
/// The input is centred first by subtracting 0.5 (colours in [0, 1] become [−0.5, 0.5]): with
/// all-positive inputs the first layer's gradients share one sign and training stalls.
#[derive(Module, Debug)]
pub struct ConvTower {
    convs: Vec<Conv2d>,
    pool: MaxPool2d,
    activation: Relu,
}

impl ConvTowerConfig {
    /// A tower with freshly initialised weights.
    pub fn init(&self, device: &Device) -> ConvTower {
        let mut inputs = self.in_channels;
        let convs = self
            .channels
            .iter()
            .map(|&outputs| {
                let conv = Conv2dConfig::new([inputs, outputs], [self.kernel, self.kernel])
                    .with_padding(PaddingConfig2d::Same)
                    .init(device);
                inputs = outputs;
                conv
            })
            .collect();
        ConvTower {
            convs,
            pool: MaxPool2dConfig::new([2, 2]).init(),
            activation: Relu::new(),
        }
    }

    /// The number of features a tower yields for an input of `height` x `width` pixels.
    pub fn features(&self, height: usize, width: usize) -> usize {
        self.channels[2] * (height / 8) * (width / 8)
    }
}

impl ConvTower {
    /// `[n, c, h, w]` images to flattened features `[n, channels[2] · (h/8) · (w/8)]`.
    pub fn forward(&self, images: Tensor<4>) -> Tensor<2> {
        let features = self.convs.iter().fold(images.sub_scalar(0.5), |x, conv| {
            self.pool.forward(self.activation.forward(conv.forward(x)))
        });
        features.flatten(1, 3)
    }
}

/// Configuration of a [`Mlp`].
#[derive(Config, Debug)]
pub struct MlpConfig {
    /// Widths from the input through every layer to the output: `n + 1` widths make `n` layers.
    pub widths: Vec<usize>,
}

/// Fully connected layers with ReLU after every layer but the last (whose raw outputs are logits
/// or regression values).
#[derive(Module, Debug)]
pub struct Mlp {
    layers: Vec<Linear>,
    activation: Relu,
}

impl MlpConfig {
    /// A stack with freshly initialised weights.
    pub fn init(&self, device: &Device) -> Mlp {
        let layers = self
            .widths
            .windows(2)
            .map(|pair| LinearConfig::new(pair[0], pair[1]).init(device))
            .collect();
        Mlp {
            layers,
            activation: Relu::new(),
        }
    }
}

impl Mlp {
    /// `[n, widths[0]]` to `[n, widths.last()]`.
    pub fn forward(&self, input: Tensor<2>) -> Tensor<2> {
        let last = self.layers.len().saturating_sub(1);
        self.layers.iter().enumerate().fold(input, |x, (i, layer)| {
            let y = layer.forward(x);
            if i < last {
                self.activation.forward(y)
            } else {
                y
            }
        })
    }
}
