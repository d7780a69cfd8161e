//! One step: the brick placed between two keyframes, as the networks' methods read it. The
//! stages, each a module, in the order [`choose`] calls them:
//!
//! - [`propose`]: the candidates — the extractor's heads ranked, and every brick resting where
//!   the depth rose;
//! - [`rise`]: where the depth rose, and how well a candidate explains it;
//! - [`verify`]: each candidate added to the plan, rendered by the twin and scored against the
//!   observation, until one passes δ_s; [`depth_only`]: what a change in the depth alone needs;
//! - [`duel`] and [`rivals`]: the one taken against its rivals in shape, pixel by pixel on the
//!   observed depth;
//! - [`colour`]: the colour its top shows, the room's light taken out ([`room_light`]: the
//!   light the bricks read so far show);
//! - [`choose`]: the stages in order, and the brick taken.
//!
//! [`context`] holds what a step is told and what it finds, for every method.

mod choose;
mod colour;
#[cfg(test)]
mod colour_reads;
mod context;
mod depth_only;
mod duel;
mod highlight;
mod palette_fit;
mod propose;
mod rise;
mod rivals;
mod room_light;
mod top_pixels;
mod track;
mod verify;

pub use choose::NetworkSteps;
pub(crate) use colour::top_colour;
pub use context::{StepContext, StepExtractor, StepFinding};
pub(crate) use room_light::RoomLight;
pub(crate) use top_pixels::Sight;
pub(crate) use track::CameraTrack;
