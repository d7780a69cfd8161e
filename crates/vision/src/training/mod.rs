//! Training the networks, apart from inference: the pipeline never imports this module.
//!
//! [`dataset`] makes training data with the digital twin ([`keyframe_data`] the keyframe
//! network's frames of its demonstrations), [`samples`] stacks it into batches,
//! [`train`] trains a network from a seed, and [`heldout`] and [`metrics`] measure it on
//! held-out demonstrations (the model card's figures).

pub mod dataset;
pub mod heldout;
pub mod keyframe_data;
pub mod metrics;
pub mod samples;
pub mod train;
