//! The keyframe network's training data: frames of whole synthetic demonstrations
//! ([`DataConfig::demonstration`]), each with the frames its motion channels compare it with,
//! labelled operating when the operating hand or forearm, or the brick it carries, is in view
//! (a hand resting still beside the plate is not it). A frame without them may still hold the
//! hand's shadow, so the sliding filter's choice within a still stretch matters.

use std::collections::HashMap;

use rand::RngExt;
use rayon::prelude::*;
use twin::Demonstration;
use twin::render::{GBuffer, RenderOptions, Renderer};

use crate::keyframe_input::{
    FrameSummary, KEYFRAME_HEIGHT, KEYFRAME_WIDTH, compared_frames, keyframe_input, motion_lags,
};
use crate::training::dataset::{DataConfig, sample_rng};
use crate::training::samples::KeyframeSample;

/// Frames `indices` of `demo` (increasing) as keyframe samples; each frame's input compares it with the frames its motion lags away, as
/// [`crate::keyframe_input::MotionWindow`] does in a streamed recording. The frames are rendered
/// in order on this thread.
pub fn demo_frames(
    demo: &Demonstration,
    indices: impl Iterator<Item = usize>,
) -> Vec<KeyframeSample> {
    let wanted: Vec<usize> = indices.collect();
    let lags = motion_lags(demo.options().fps);
    let mut needed: Vec<usize> = wanted
        .iter()
        .flat_map(|&i| std::iter::once(i).chain(compared_frames(i, demo.len(), lags)))
        .collect();
    needed.sort_unstable();
    needed.dedup();
    let (mut renderer, mut g) = (Renderer::new(), GBuffer::default());
    let serial = RenderOptions { parallel: false };
    let rendered: HashMap<usize, (FrameSummary, bool)> = needed
        .into_iter()
        .map(|i| {
            let frame = demo.frame_with(i, &mut renderer, &mut g, serial);
            (
                i,
                (
                    FrameSummary::of(&frame.rgbd),
                    frame.label.hand_or_brick_visible,
                ),
            )
        })
        .collect();
    wanted
        .iter()
        .map(|&i| {
            let (now, operating) = &rendered[&i];
            let compared = compared_frames(i, demo.len(), lags).map(|c| &rendered[&c].0);
            KeyframeSample {
                frame: keyframe_input(now, compared),
                operating: *operating,
            }
        })
        .collect()
}

/// `count` keyframe samples from synthetic demonstrations, `per_demo` frames drawn at random from
/// each (many short looks at many set-ups rather than many frames of a few; demonstrations
/// rendered in parallel, taken in order).
pub fn keyframe_samples(config: &DataConfig, count: usize, per_demo: usize) -> Vec<KeyframeSample> {
    let per_demo = per_demo.max(1);
    let demo = |index: usize| {
        let mut rng = sample_rng(config.seed, 0x4B_E7F2, index);
        let demo = config.demonstration(&mut rng);
        let mut frames =
            rand::seq::index::sample(&mut rng, demo.len(), per_demo.min(demo.len())).into_vec();
        frames.sort_unstable();
        demo_frames(&demo, frames.into_iter())
    };
    let mut samples = Vec::with_capacity(count);
    let batch = rayon::current_num_threads().max(1) * 4;
    let mut next = 0;
    while samples.len() < count {
        let made: Vec<Vec<KeyframeSample>> =
            (next..next + batch).into_par_iter().map(demo).collect();
        next += batch;
        samples.extend(made.into_iter().flatten());
    }
    samples.truncate(count);
    samples
}

/// Shuffles the colour channels of each sample's frame by a permutation drawn from `seed` and
/// its index (the identity one time in six), so that no colour by itself means a hand: a plate,
/// table or light the network has never seen may have any colour, and what tells a hand is its
/// shape and its motion. The motion channels average the three colours and stay as they are.
pub fn permute_colours(samples: &mut [KeyframeSample], seed: u64) {
    const PERMUTATIONS: [[usize; 3]; 6] = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let plane = KEYFRAME_WIDTH * KEYFRAME_HEIGHT;
    for (index, sample) in samples.iter_mut().enumerate() {
        let order = PERMUTATIONS[sample_rng(seed, 0xC0_10F5, index).random_range(0..6)];
        let colour: Vec<f32> = order
            .iter()
            .flat_map(|&c| sample.frame[c * plane..(c + 1) * plane].to_vec())
            .collect();
        sample.frame[..3 * plane].copy_from_slice(&colour);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn demonstration_frames_hold_both_labels() {
        let config = DataConfig {
            seed: 5,
            max_bricks: 6,
            width: 160,
            ..DataConfig::default()
        };
        let samples = keyframe_samples(&config, 40, 10);
        assert_eq!(samples.len(), 40);
        assert!(samples.iter().any(|s| s.operating) && samples.iter().any(|s| !s.operating));
    }
}
