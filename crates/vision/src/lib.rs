//! The three networks of SaLfD and what turns their outputs into decisions.
//!
//! - [`keyframe`]: is a person operating at this frame? It reads the frame's colour and the
//!   view's motion ([`keyframe_input`]); [`sliding`] turns per-frame probabilities into
//!   keyframes (stage 1).
//! - [`extract`]: which brick went where between two keyframes? [`ranking`] turns its heads into
//!   ranked candidate bricks (stage 2).
//! - [`verify`]: does the twin's rendering of a candidate match the observation? (stage 3).
//!
//! Inference takes the project's own types and returns typed results, so that no caller builds a
//! tensor: [`Networks`] holds the three (embedded or from a directory, [`weights`]);
//! [`KeyframeNet::operating`] judges frames, [`Extractor::read`] reads a step's patches,
//! [`Verifier::score`] compares observed and rendered patches. [`patch`] cuts what the networks
//! read from camera frames with the calibration, and the twin's patches of a plan.
//!
//! Training is apart ([`training`]: data made with the digital twin, training from a seed,
//! held-out figures); inference never imports it. The networks run on burn's Flex CPU backend
//! ([`device`]).

#[cfg(feature = "bench")]
pub mod bench;
pub mod extract;
pub mod keyframe;
pub mod keyframe_input;
pub mod networks;
pub mod patch;
pub mod ranking;
pub mod sliding;
pub mod statistics;
mod tower;
pub mod training;
pub mod verify;
pub mod weights;

pub use extract::{Extraction, Extractor, ExtractorConfig, HeadOutputs};
pub use keyframe::{KeyframeNet, KeyframeNetConfig};
pub use networks::Networks;
pub use verify::{Comparison, Verifier, VerifierConfig, VerifierInput};

use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::{Device, Tensor};

/// The CPU device the networks run on (burn's Flex backend).
pub fn device() -> Device {
    Device::flex()
}

/// Runs `init` (which initialises a network on `device`) with burn's generator seeded from
/// `seed`, and draws every parameter's initial value before returning.
///
/// Burn's generator is global to the process and draws a parameter's value lazily, at its first
/// use; so the seeding and all the draws hold a lock together. Otherwise two threads initialising
/// at once would draw from one stream in an unpredictable order, and the same seed would give
/// different weights.
pub fn seeded<M: Module>(seed: u64, device: &Device, init: impl FnOnce(&Device) -> M) -> M {
    struct Materialise;
    impl ModuleVisitor for Materialise {
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            param.val();
        }
    }
    static GENERATOR: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _guard = GENERATOR
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    device.seed(seed);
    let module = init(device);
    module.visit(&mut Materialise);
    module
}
