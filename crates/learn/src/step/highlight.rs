//! The key light's glossy highlight on the bricks' tops, from the bricks read so far.
//!
//! ABS is glossy: where the key light's mirror image falls on the plate, a brick's top reads
//! brighter and paler than its colour, the light's own colour added to it (a red brick reads
//! pink, a black one grey). The twin's render of a candidate has no highlight (it does not know
//! the room's lamp), so a top read against it is its albedo plus the highlight over the light
//! falling on it. Every top faces up, so the highlight is one lobe about the half-vector
//! between the lamp and the camera (Blinn–Phong):
//!
//! s_b = A (up · h_b)^m / E_b,  h_b = normalize(ℓ + v_b)
//!
//! with v_b the direction from brick b's top to the camera and E_b the light falling on that top
//! in the twin's render; the lamp's direction ℓ, the lobe's sharpness m and its strength A are
//! the room's, searched for where the bricks read so far come nearest to palette colours
//! ([`super::room_light`]). The highlight takes the room's colour gain: the lamp lights the
//! bricks, and its colour is most of the room's.

use glam::Vec3;

/// The lamp's elevations searched, degrees: from low over the table to straight above.
const ELEVATIONS_DEG: [f32; 2] = [10.0, 85.0];
/// The step of the coarse search over the lamp's elevation and azimuth, degrees (the lobe of
/// the sharpest sharpness searched is about 12° wide in the lamp's direction) ...
const COARSE_STEP_DEG: f32 = 15.0;
/// ... and of the fine search around the best of it.
const FINE_STEP_DEG: f32 = 5.0;
/// The lobe's sharpnesses searched: plastic from satin to polished.
const SHARPNESS: [f32; 3] = [16.0, 48.0, 128.0];
/// The strengths searched (palette units under the room's light, in steps of about 1.4: a
/// tenth pales black to dark grey).
const STRENGTHS: [f32; 8] = [0.02, 0.03, 0.05, 0.07, 0.1, 0.14, 0.2, 0.28];
/// The light falling on a top below which it is taken as this (a top in deep shadow would
/// otherwise take any highlight).
const MIN_IRRADIANCE: f32 = 0.05;

/// Where a brick's top lies for the highlight: the direction to the camera, and the light the
/// twin's render has falling on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopGeometry {
    /// Unit vector from the top's centre to the camera, plate frame.
    pub view: Vec3,
    /// The light falling on the top in the twin's render (its nominal white light: 1 is a
    /// sunlit top facing the lamp).
    pub irradiance: f32,
}

/// The key light's highlight on the bricks' tops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Highlight {
    /// Unit vector towards the lamp, plate frame.
    to_light: Vec3,
    /// The lobe's exponent m (0: as strong on every top, a lamp whose lobe covers the plate).
    sharpness: f32,
    /// Its strength A, in the palette's linear units under the room's light.
    strength: f32,
}

impl Highlight {
    /// The highlight of a lamp towards `to_light` (normalized here).
    #[cfg(test)]
    pub(crate) fn of_lamp(to_light: Vec3, sharpness: f32, strength: f32) -> Highlight {
        Highlight {
            to_light: to_light.normalize(),
            sharpness,
            strength,
        }
    }

    /// What the highlight adds to `top`'s albedo, in the palette's units under the room's
    /// light (the same on every channel there).
    pub fn on(&self, top: &TopGeometry) -> f32 {
        self.strength * lobe(self.to_light, self.sharpness, top)
    }

    /// The highlights of the coarse search: lamps over the hemisphere at every sharpness, and
    /// a highlight alike on every top, each at every strength.
    pub fn searched() -> impl Iterator<Item = Highlight> {
        let uniform = std::iter::once((Vec3::Z, 0.0));
        let lamps = directions(
            ELEVATIONS_DEG,
            [0.0, 360.0 - COARSE_STEP_DEG],
            COARSE_STEP_DEG,
        )
        .flat_map(|d| SHARPNESS.map(|m| (d, m)));
        at_every_strength(uniform.chain(lamps))
    }

    /// The highlights of the fine search around this one's lamp (none for a highlight alike on
    /// every top).
    pub fn around(&self) -> impl Iterator<Item = Highlight> + use<> {
        let elevation = self.to_light.z.clamp(-1.0, 1.0).asin().to_degrees();
        let azimuth = self.to_light.y.atan2(self.to_light.x).to_degrees();
        let span = COARSE_STEP_DEG - FINE_STEP_DEG;
        let lamps = (self.sharpness > 0.0)
            .then(|| {
                directions(
                    [elevation - span, elevation + span],
                    [azimuth - span, azimuth + span],
                    FINE_STEP_DEG,
                )
                .flat_map(|d| SHARPNESS.map(|m| (d, m)))
            })
            .into_iter()
            .flatten();
        at_every_strength(lamps)
    }
}

/// Each of `lamps` (direction, sharpness) at each of [`STRENGTHS`].
fn at_every_strength(lamps: impl Iterator<Item = (Vec3, f32)>) -> impl Iterator<Item = Highlight> {
    lamps.flat_map(|(to_light, sharpness)| {
        STRENGTHS.map(|strength| Highlight {
            to_light,
            sharpness,
            strength,
        })
    })
}

/// The lobe of unit strength towards `to_light` of `sharpness` on `top`, over the light
/// falling there.
fn lobe(to_light: Vec3, sharpness: f32, top: &TopGeometry) -> f32 {
    let half = (to_light + top.view).normalize_or_zero();
    half.z.max(0.0).powf(sharpness) / top.irradiance.max(MIN_IRRADIANCE)
}

/// The lamp's directions from elevation `elevations[0]` to `elevations[1]` (within those
/// searched) and azimuth `azimuths[0]` to `azimuths[1]`, degrees, in steps of `step`.
fn directions(elevations: [f32; 2], azimuths: [f32; 2], step: f32) -> impl Iterator<Item = Vec3> {
    let [low, high] = elevations.map(|e| e.clamp(ELEVATIONS_DEG[0], ELEVATIONS_DEG[1]));
    let count = move |from: f32, to: f32| ((to - from) / step).round().max(0.0) as usize + 1;
    (0..count(low, high)).flat_map(move |i| {
        let elevation = (low + step * i as f32).to_radians();
        (0..count(azimuths[0], azimuths[1])).map(move |j| {
            let azimuth = (azimuths[0] + step * j as f32).to_radians();
            Vec3::new(
                elevation.cos() * azimuth.cos(),
                elevation.cos() * azimuth.sin(),
                elevation.sin(),
            )
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lamp_lights_the_tops_where_its_mirror_image_falls() {
        // A camera above the plate's near edge, the lamp above its far edge: the mirror image
        // falls on the middle of the plate.
        let camera = Vec3::new(0.19, -0.35, 0.55);
        let top = |y: f32| {
            let at = Vec3::new(0.19, y, 0.01);
            TopGeometry {
                view: (camera - at).normalize(),
                irradiance: 0.8,
            }
        };
        let lamp = Highlight::of_lamp(Vec3::new(0.0, 1.0, 1.0), 128.0, 0.2);
        let (near, middle, far) = (lamp.on(&top(0.0)), lamp.on(&top(0.19)), lamp.on(&top(0.38)));
        // At the mirror image the whole strength over the light falling there (0.8).
        assert!((middle - 0.25).abs() < 0.01, "{middle}");
        assert!(middle > 1.3 * near.max(far), "{near} {middle} {far}");
    }
}
