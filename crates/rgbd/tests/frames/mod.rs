//! Frames with content for the tests to write and read back.

use rgbd::{Intrinsics, RgbdFrame};

/// A frame of `k`'s size whose colour and depth vary with the pixel and `seed`; every 11th
/// pixel has no depth return.
pub fn patterned_frame(seed: u8, k: &Intrinsics) -> RgbdFrame {
    let mut frame = RgbdFrame::new(k.width, k.height);
    for (i, c) in frame.colour.iter_mut().enumerate() {
        *c = (i as u8).wrapping_mul(7).wrapping_add(seed);
    }
    for (i, d) in frame.depth.iter_mut().enumerate() {
        *d = if i % 11 == 0 {
            0
        } else {
            2000 + (i as u16 % 500) + u16::from(seed)
        };
    }
    frame
}
