//! Training examples for the three networks, and how a batch of them becomes tensors.
//!
//! Images are flat `f32` vectors, channels first (`[c, h, w]` row-major), in the layouts the
//! networks' modules document.

use burn::tensor::{Device, Int, Tensor, TensorData};

use crate::keyframe::{KEYFRAME_CHANNELS, KEYFRAME_HEIGHT, KEYFRAME_WIDTH};
use crate::patch::{PATCH_SIZE, RGBD_CHANNELS};
use crate::verify::VerifierInput;

/// A frame for the keyframe network and whether a person is operating in it.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyframeSample {
    /// `[KEYFRAME_CHANNELS, KEYFRAME_HEIGHT, KEYFRAME_WIDTH]` ([`crate::keyframe_input`]).
    pub frame: Vec<f32>,
    /// The label: a person is operating.
    pub operating: bool,
}

/// A keyframe pair for the extractor and the brick placed between them.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtractSample {
    /// The RGB-D patch before the step, `[4, PATCH_SIZE, PATCH_SIZE]`.
    pub before: Vec<f32>,
    /// The RGB-D patch after the step.
    pub after: Vec<f32>,
    /// Index of the brick type in `lego::BrickKind::ALL`.
    pub kind: usize,
    /// The task JSON `ori` (0 for square bricks, whose orientation is no information).
    pub ori: usize,
    /// Index of the colour in `lego::Colour::ALL`.
    pub colour: usize,
    /// The brick's minimum stud corner from the patch origin and its layer.
    pub position: [f32; 3],
}

/// An observation, the twin's rendering of a candidate, and whether the candidate is right.
#[derive(Debug, Clone, PartialEq)]
pub struct VerifySample {
    /// Observed colour patch `[3, PATCH_SIZE, PATCH_SIZE]`.
    pub observed_colour: Vec<f32>,
    /// Observed height patch `[1, PATCH_SIZE, PATCH_SIZE]`, layers.
    pub observed_depth: Vec<f32>,
    /// The twin's colour rendering of the candidate's end state.
    pub twin_colour: Vec<f32>,
    /// The twin's height rendering of the candidate's end state.
    pub twin_depth: Vec<f32>,
    /// The label: the candidate is the brick that was placed.
    pub matches: bool,
}

/// Stacks equally sized images into a `[n, c, h, w]` tensor.
///
/// # Panics
/// When an image does not hold `c · h · w` values: samples are made by this crate, so that is a
/// bug, not bad input.
pub fn stack<'a>(
    images: impl ExactSizeIterator<Item = &'a [f32]>,
    [c, h, w]: [usize; 3],
    device: &Device,
) -> Tensor<4> {
    let n = images.len();
    let mut values = Vec::with_capacity(n * c * h * w);
    for image in images {
        assert_eq!(image.len(), c * h * w, "image of the wrong size");
        values.extend_from_slice(image);
    }
    Tensor::from_data(TensorData::new(values, [n, c, h, w]), device)
}

/// A `[n]` float tensor.
pub fn floats(values: Vec<f32>, device: &Device) -> Tensor<1> {
    let n = values.len();
    Tensor::from_data(TensorData::new(values, [n]), device)
}

/// A `[n]` class-index tensor.
pub fn classes(values: impl Iterator<Item = usize>, device: &Device) -> Tensor<1, Int> {
    let values: Vec<i64> = values.map(|v| v as i64).collect();
    let n = values.len();
    Tensor::from_data(TensorData::new(values, [n]), device)
}

/// Layout of a keyframe frame.
pub const FRAME_SHAPE: [usize; 3] = [KEYFRAME_CHANNELS, KEYFRAME_HEIGHT, KEYFRAME_WIDTH];
/// Layout of an RGB-D patch.
pub const RGBD_SHAPE: [usize; 3] = [RGBD_CHANNELS, PATCH_SIZE, PATCH_SIZE];
/// Layout of a colour patch.
pub const COLOUR_SHAPE: [usize; 3] = [3, PATCH_SIZE, PATCH_SIZE];
/// Layout of a height patch.
pub const DEPTH_SHAPE: [usize; 3] = [1, PATCH_SIZE, PATCH_SIZE];

impl KeyframeSample {
    /// The frames of a batch as a tensor.
    pub fn frames(batch: &[&KeyframeSample], device: &Device) -> Tensor<4> {
        stack(
            batch.iter().map(|s| s.frame.as_slice()),
            FRAME_SHAPE,
            device,
        )
    }
}

impl VerifySample {
    /// The four inputs of a batch as tensors.
    pub fn input(batch: &[&VerifySample], device: &Device) -> VerifierInput {
        let part = |get: fn(&VerifySample) -> &[f32], shape| {
            stack(batch.iter().map(|s| get(s)), shape, device)
        };
        VerifierInput {
            observed_colour: part(|s| &s.observed_colour, COLOUR_SHAPE),
            observed_depth: part(|s| &s.observed_depth, DEPTH_SHAPE),
            twin_colour: part(|s| &s.twin_colour, COLOUR_SHAPE),
            twin_depth: part(|s| &s.twin_depth, DEPTH_SHAPE),
        }
    }
}

impl ExtractSample {
    /// The before and after patches of a batch as tensors.
    pub fn patches(batch: &[&ExtractSample], device: &Device) -> (Tensor<4>, Tensor<4>) {
        (
            stack(
                batch.iter().map(|s| s.before.as_slice()),
                RGBD_SHAPE,
                device,
            ),
            stack(batch.iter().map(|s| s.after.as_slice()), RGBD_SHAPE, device),
        )
    }
}
