//! What the networks read, cut from camera frames with the calibration.
//!
//! A patch ([`PlateView`]) is a square window of the plate, [`PATCH_STUDS`] studs on a side at
//! [`PIXELS_PER_STUD`] pixels per stud, seen from straight above: every depth pixel is
//! unprojected with the camera into the plate frame and splatted into the window, each pixel the
//! mean of its points on the highest surface there (a height map with the colour of the surface
//! seen there; pixels no point fell in take a neighbour's value). Cutting the patch around the
//! change between two keyframes ([`changed_cells`]) does two things: it rectifies the view (a
//! stud is the same number of pixels wherever the brick is and however the camera is posed, so
//! the networks need not learn the perspective), and it makes the position a network must
//! regress small and local (studs from the patch origin rather than anywhere on a 48x48 plate).
//!
//! Observed frames are rectified through the calibration refined against the twin
//! ([`register`]), so that an observed patch and the twin's patch of the same state line up to a
//! fraction of a stud.
//!
//! The twin's patches of a plan ([`twin_patch`]) are cut the same way from its clean render
//! through the calibration, so that the two can be compared pixel for pixel.
//!
//! Channels: red, green, blue in [0, 1], then the height above the plate in layers (so that
//! "one layer up" is the same number everywhere).

mod change;
mod edges;
mod register;
mod surroundings;
mod twin_view;
mod view;

pub use change::{ChangedCells, changed_cells, patch_over, risen_cells};
pub use register::{Registration, SEARCH_STUDS, register, register_image, shifted_image};
pub use surroundings::Surroundings;
pub use twin_view::{render_twin, twin_crop, twin_patch};
pub use view::{Crop, PlateView, window};

/// Studs along each side of a patch.
pub const PATCH_STUDS: usize = 16;
/// Pixels per stud in a patch.
pub const PIXELS_PER_STUD: usize = 4;
/// Pixels along each side of a patch.
pub const PATCH_SIZE: usize = PATCH_STUDS * PIXELS_PER_STUD;
/// Channels of an RGB-D patch: red, green, blue, height.
pub const RGBD_CHANNELS: usize = 4;
