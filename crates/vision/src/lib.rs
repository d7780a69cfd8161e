//! The three networks of SaLfD and what turns their outputs into decisions.
//!
//! - [`keyframe`]: is a person operating in this frame? [`sliding`] turns per-frame
//!   probabilities into keyframes (stage 1).
//! - [`extract`]: which brick went where between two keyframes? [`ranking`] turns its heads into
//!   ranked candidate bricks (stage 2).
//! - [`verify`]: does the twin's rendering of a candidate match the observation? (stage 3).
//!
//! [`patch`] cuts what the networks read from camera frames with the calibration, [`dataset`]
//! makes training data with the digital twin, [`train`] trains from a seed, [`weights`] saves and
//! loads safetensors files and [`bench`] times inference. The networks run on burn's Flex CPU
//! backend ([`device`]).

pub mod bench;
pub mod dataset;
pub mod extract;
pub mod heldout;
pub mod keyframe;
pub mod metrics;
pub mod patch;
pub mod ranking;
pub mod samples;
pub mod sliding;
mod tower;
pub mod train;
pub mod verify;
pub mod weights;

pub use extract::{Extraction, Extractor, ExtractorConfig, HeadOutputs};
pub use keyframe::{KeyframeNet, KeyframeNetConfig};
pub use verify::{Verifier, VerifierConfig, VerifierInput};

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
