//! The patches the extractor and the verifier read.
//!
//! A patch is a square window of the plate, [`PATCH_STUDS`] studs on a side at
//! [`PIXELS_PER_STUD`] pixels per stud, seen from straight above. Cutting it with the camera
//! calibration around the change between two keyframes does two things: it rectifies the view (a
//! stud is the same number of pixels wherever the brick is and however the camera is posed), and
//! it makes the position a network must regress small and local (studs from the patch origin
//! rather than anywhere on a 48x48 plate).
//!
//! Channels: red, green, blue in [0, 1], then the height above the plate in layers (depth
//! converted with the calibration, so that "one layer up" is the same number everywhere).

/// Studs along each side of a patch.
pub const PATCH_STUDS: usize = 16;
/// Pixels per stud in a patch.
pub const PIXELS_PER_STUD: usize = 4;
/// Pixels along each side of a patch.
pub const PATCH_SIZE: usize = PATCH_STUDS * PIXELS_PER_STUD;
/// Channels of an RGB-D patch: red, green, blue, height.
pub const RGBD_CHANNELS: usize = 4;
