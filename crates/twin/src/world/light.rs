//! The colour of light by its temperature.

use glam::Vec3;
use rgbd::colour::{LUMA, srgb_unit_to_linear};

/// The linear RGB colour of a black body at `kelvin` (1,000–40,000 K), scaled to luminance 1.
///
/// The curve is the usual fit of the black-body locus in sRGB (red saturates below 6,600 K,
/// blue above); accurate to a few percent, which is what a room's light needs.
pub fn temperature_rgb(kelvin: f64) -> Vec3 {
    let t = kelvin.clamp(1000.0, 40000.0) / 100.0;
    let red = if t <= 66.0 {
        255.0
    } else {
        329.698_727_446 * (t - 60.0).powf(-0.133_204_759_2)
    };
    let green = if t <= 66.0 {
        99.470_802_586_1 * t.ln() - 161.119_568_166_1
    } else {
        288.122_169_528_3 * (t - 60.0).powf(-0.075_514_849_2)
    };
    let blue = if t >= 66.0 {
        255.0
    } else if t <= 19.0 {
        0.0
    } else {
        138.517_731_223_1 * (t - 10.0).ln() - 305.044_792_730_7
    };
    let linear = Vec3::from_array(
        [red, green, blue].map(|c| srgb_unit_to_linear((c.clamp(0.0, 255.0) / 255.0) as f32)),
    );
    linear / linear.dot(LUMA).max(1e-6)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warm_light_is_red_and_daylight_is_near_white() {
        let warm = temperature_rgb(2700.0);
        assert!(warm.x > 1.2 && warm.z < 0.5, "{warm}");
        let day = temperature_rgb(6500.0);
        assert!((day - Vec3::ONE).abs().max_element() < 0.1, "{day}");
        let cold = temperature_rgb(9000.0);
        assert!(cold.z > cold.x, "{cold}");
    }
}
