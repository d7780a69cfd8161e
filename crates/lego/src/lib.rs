//! LEGO bricks, colours and structures on a baseplate: the catalogue, the occupancy index,
//! buildability and stability checks, the [`Verdict`] of both on a plan ([`validate`]), and the
//! plan formats (task JSON, LDraw, BrickGPT text), the project's example plans built in, and
//! random plans as people build them.
//!
//! Conventions: plate frame in stud cells `(x, y)` with 1-based layers `z`, as in the authors'
//! task JSON; metres elsewhere. A brick's short side `h` is at most its long side `w`; `ori = 0`
//! runs the long side along y.

pub mod atomic;
mod brick;
pub mod buildability;
pub mod catalogue;
mod colour;
pub mod compare;
pub mod examples;
pub mod formats;
pub mod generate;
mod occupancy;
pub mod stability;
mod structure;
mod verdict;

pub use brick::{Brick, Orientation, PressSide, StepMeta};
pub use catalogue::BrickKind;
pub use colour::{BASEPLATE_RGB, Colour};
pub use occupancy::Occupancy;
pub use structure::{Plate, Structure};
pub use verdict::{Fall, Verdict, validate, validate_with_progress};
