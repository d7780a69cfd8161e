//! sRGB ↔ linear conversion (the renderer shades in linear light).

use std::sync::LazyLock;

use glam::Vec3;

/// Luminance weights of linear sRGB.
pub const LUMA: Vec3 = Vec3::new(0.2126, 0.7152, 0.0722);

/// Linear value of an 8-bit sRGB channel.
pub fn srgb_to_linear(c: u8) -> f32 {
    srgb_unit_to_linear(f32::from(c) / 255.0)
}

/// Linear value of an sRGB channel in [0, 1] (a mean of 8-bit values, say).
pub fn srgb_unit_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear albedo of an 8-bit sRGB colour.
pub fn srgb_to_linear_rgb(rgb: [u8; 3]) -> Vec3 {
    Vec3::new(
        srgb_to_linear(rgb[0]),
        srgb_to_linear(rgb[1]),
        srgb_to_linear(rgb[2]),
    )
}

const LUT_SIZE: usize = 4096;

static ENCODE: LazyLock<[u8; LUT_SIZE + 1]> = LazyLock::new(|| {
    let mut lut = [0u8; LUT_SIZE + 1];
    for (i, v) in lut.iter_mut().enumerate() {
        let c = i as f32 / LUT_SIZE as f32;
        let s = if c <= 0.003_130_8 {
            c * 12.92
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        };
        *v = (s * 255.0).round().clamp(0.0, 255.0) as u8;
    }
    lut
});

/// The 8-bit sRGB encoding of a linear value (clamped to `[0, 1]`), by table.
#[inline]
pub fn linear_to_srgb(c: f32) -> u8 {
    SrgbEncoder::new().encode(c)
}

/// The sRGB encoding table, fetched once for a loop over many pixels.
#[derive(Clone, Copy, Debug)]
pub struct SrgbEncoder(&'static [u8; LUT_SIZE + 1]);

impl SrgbEncoder {
    /// The encoder (builds the table on first use).
    pub fn new() -> SrgbEncoder {
        SrgbEncoder(&ENCODE)
    }

    /// The 8-bit sRGB encoding of a linear value (clamped to `[0, 1]`).
    #[inline]
    pub fn encode(self, c: f32) -> u8 {
        self.0[(c.clamp(0.0, 1.0) * LUT_SIZE as f32 + 0.5) as usize]
    }
}

impl Default for SrgbEncoder {
    fn default() -> Self {
        SrgbEncoder::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_8_bit_value_round_trips_within_one_step() {
        for c in 0..=255u8 {
            let back = linear_to_srgb(srgb_to_linear(c));
            assert!(back.abs_diff(c) <= 1, "{c} came back as {back}");
        }
    }
}
