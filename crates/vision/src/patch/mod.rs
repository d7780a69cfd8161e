//! What the networks read, cut from camera frames with the calibration.
//!
//! # Keyframe input
//! [`keyframe_input`]: the colour image box-averaged down to the keyframe network's
//! [`KEYFRAME_WIDTH`] x [`KEYFRAME_HEIGHT`].
//!
//! # Patches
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
//! Channels: red, green, blue in [0, 1], then the height above the plate in layers (so that
//! "one layer up" is the same number everywhere).

mod change;
mod register;
mod view;

pub use change::{ChangedCells, changed_cells, risen_cells};
pub use register::{Registration, SEARCH_STUDS, register, register_image, shifted_image};
pub use view::{Crop, PlateView, window};

use twin::RgbdFrame;

use crate::keyframe::{KEYFRAME_HEIGHT, KEYFRAME_WIDTH};

/// Studs along each side of a patch.
pub const PATCH_STUDS: usize = 16;
/// Pixels per stud in a patch.
pub const PIXELS_PER_STUD: usize = 4;
/// Pixels along each side of a patch.
pub const PATCH_SIZE: usize = PATCH_STUDS * PIXELS_PER_STUD;
/// Channels of an RGB-D patch: red, green, blue, height.
pub const RGBD_CHANNELS: usize = 4;

/// A frame's colour box-averaged to `[3, KEYFRAME_HEIGHT, KEYFRAME_WIDTH]`, values in [0, 1].
pub fn keyframe_input(frame: &RgbdFrame) -> Vec<f32> {
    let (w, h) = (frame.width as usize, frame.height as usize);
    let mut out = vec![0.0; 3 * KEYFRAME_HEIGHT * KEYFRAME_WIDTH];
    for oy in 0..KEYFRAME_HEIGHT {
        let (y0, y1) = (
            oy * h / KEYFRAME_HEIGHT,
            ((oy + 1) * h / KEYFRAME_HEIGHT).max(oy * h / KEYFRAME_HEIGHT + 1),
        );
        for ox in 0..KEYFRAME_WIDTH {
            let (x0, x1) = (
                ox * w / KEYFRAME_WIDTH,
                ((ox + 1) * w / KEYFRAME_WIDTH).max(ox * w / KEYFRAME_WIDTH + 1),
            );
            let mut sum = [0u32; 3];
            for y in y0..y1.min(h) {
                for x in x0..x1.min(w) {
                    let i = 3 * (y * w + x);
                    for (total, &value) in sum.iter_mut().zip(&frame.colour[i..i + 3]) {
                        *total += u32::from(value);
                    }
                }
            }
            let n = ((y1.min(h) - y0) * (x1.min(w) - x0)).max(1) as f32 * 255.0;
            for c in 0..3 {
                out[(c * KEYFRAME_HEIGHT + oy) * KEYFRAME_WIDTH + ox] = sum[c] as f32 / n;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keyframe_input_averages_the_colour_down() {
        let mut frame = RgbdFrame::new(640, 480);
        for (i, byte) in frame.colour.iter_mut().enumerate() {
            // Left half white, right half black, red channel only.
            let pixel = i / 3;
            *byte = if i % 3 == 0 && pixel % 640 < 320 {
                255
            } else {
                0
            };
        }
        let input = keyframe_input(&frame);
        assert_eq!(input.len(), 3 * KEYFRAME_HEIGHT * KEYFRAME_WIDTH);
        assert_eq!(input[0], 1.0);
        assert_eq!(input[KEYFRAME_WIDTH - 1], 0.0);
        assert_eq!(input[KEYFRAME_HEIGHT * KEYFRAME_WIDTH], 0.0);
    }
}
