//! Synthetic recordings: a demonstration written in the camera's layout ([`rgbd::recording`])
//! with its truth beside it:
//!
//! ```text
//! DIR/truth.json            the plan as demonstrated, the camera that really recorded, and
//!                           per-frame labels
//! ```

mod bag;
mod truth;
mod write;

pub use bag::{offset_colour_sensor, write_demonstration_bag};
pub use truth::{TRUTH_FILE, Truth, read_truth};
pub use write::write_demonstration;
