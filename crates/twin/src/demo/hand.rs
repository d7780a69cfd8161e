//! The person's hand and forearm as capsules and an ellipsoid, holding a brick by its sides.

use glam::{Mat3, Vec3};

use crate::geometry::{Capsule, Ellipsoid, Shape};
use crate::scene::Primitive;
use rgbd::colour::srgb_to_linear_rgb;

/// A hand: its skin colour, what it wears, its size and which way it points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hand {
    /// Linear albedo of the skin.
    pub skin: Vec3,
    /// Linear albedo of a glove over palm and fingers, if worn.
    pub glove: Option<Vec3>,
    /// Linear albedo of a sleeve over the forearm, if worn.
    pub sleeve: Option<Vec3>,
    /// Size relative to an adult's average hand.
    pub scale: f32,
    /// Turn about the vertical, radians: 0 has the forearm run back along −y.
    pub yaw: f32,
}

/// The lightest and darkest skin tones a person may have (sRGB).
const SKIN_RANGE: [[u8; 3]; 2] = [[0xEC, 0xC4, 0xA8], [0x5C, 0x3C, 0x2A]];

impl Hand {
    /// A hand whose skin tone sits at `tone` (0 lightest, 1 darkest) in the range of tones.
    pub fn with_tone(tone: f32) -> Hand {
        let [a, b] = SKIN_RANGE.map(srgb_to_linear_rgb);
        Hand {
            skin: a.lerp(b, tone.clamp(0.0, 1.0)),
            glove: None,
            sleeve: None,
            scale: 1.0,
            yaw: 0.0,
        }
    }

    /// The hand's parts with the pinch point (between thumb and fingertips) at `pinch`, holding
    /// something `half_width` metres either side along the hand's x, the forearm running back
    /// along the hand's −y (towards the person) and up; the hand's axes are the plate's turned
    /// by [`Hand::yaw`].
    pub fn primitives(&self, pinch: Vec3, half_width: f32) -> Vec<Primitive> {
        let turn = Mat3::from_rotation_z(self.yaw);
        let s = self.scale;
        let at = |x: f32, y: f32, z: f32| pinch + turn * (Vec3::new(x, y, z) * s);
        let tip = half_width / s + 0.007;
        let capsule = |a: Vec3, b: Vec3, radius: f32| {
            Shape::Capsule(Capsule {
                a,
                b,
                radius: radius * s,
            })
        };
        let palm = Shape::Ellipsoid(Ellipsoid {
            centre: at(0.0, -0.05, 0.032),
            rotation: turn * Mat3::from_rotation_x(-0.45),
            radii: Vec3::new(0.036 + 0.3 * half_width / s, 0.045, 0.013) * s,
        });
        let shapes = [
            palm,
            // Index and middle finger on the +x side.
            capsule(at(0.022, -0.025, 0.035), at(tip, 0.004, -0.002), 0.0075),
            capsule(at(0.03, -0.032, 0.03), at(tip + 0.002, -0.012, 0.0), 0.0075),
            // Ring and little finger curled under the palm.
            capsule(at(0.032, -0.05, 0.028), at(0.028, -0.03, 0.012), 0.007),
            // Thumb on the −x side.
            capsule(at(-0.03, -0.055, 0.02), at(-tip, -0.002, -0.002), 0.0085),
            // Forearm from the wrist back to the person.
            capsule(at(0.0, -0.1, 0.055), at(0.0, -0.36, 0.17), 0.03),
        ];
        let hand = self.glove.unwrap_or(self.skin);
        let forearm = self.sleeve.unwrap_or(self.skin);
        let last = shapes.len() - 1;
        shapes
            .into_iter()
            .enumerate()
            .map(|(i, shape)| Primitive {
                shape,
                albedo: if i == last { forearm } else { hand },
            })
            .collect()
    }
}
