//! The sections of a world's TOML. Every range is `[low, high]`, drawn uniformly (a range whose
//! ends are equal is that value); every list is drawn from with equal chances.

use std::fmt;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// An sRGB colour, written `"#RRGGBB"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb(pub [u8; 3]);

impl Rgb {
    /// The colour of the 24-bit value `0xRRGGBB`.
    pub const fn hex(v: u32) -> Rgb {
        Rgb([(v >> 16) as u8, (v >> 8) as u8, v as u8])
    }
}

impl fmt::Display for Rgb {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [r, g, b] = self.0;
        write!(f, "#{r:02X}{g:02X}{b:02X}")
    }
}

impl Serialize for Rgb {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl<'de> Deserialize<'de> for Rgb {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Rgb, D::Error> {
        let text = String::deserialize(d)?;
        let hex = text
            .strip_prefix('#')
            .filter(|h| h.len() == 6)
            .and_then(|h| u32::from_str_radix(h, 16).ok());
        hex.map(Rgb::hex).ok_or_else(|| {
            serde::de::Error::custom(format!("`{text}` is no colour: write \"#RRGGBB\""))
        })
    }
}

/// The pattern on the table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TableTexture {
    /// One colour.
    Plain,
    /// Wood grain: bands along x, wavering.
    Wood,
    /// Cloth: a fine weave.
    Cloth,
}

/// The side of the plate the person stands on, seen from above with the plate's x to the right
/// and y up.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Below y = 0.
    Near,
    /// Beyond the plate's far edge (largest y).
    Far,
    /// Left of x = 0.
    Left,
    /// Right of the plate's largest x.
    Right,
}

impl Side {
    /// The unit direction from the plate towards the person (x, y).
    pub const fn outward(self) -> [f32; 2] {
        match self {
            Side::Near => [0.0, -1.0],
            Side::Far => [0.0, 1.0],
            Side::Left => [-1.0, 0.0],
            Side::Right => [1.0, 0.0],
        }
    }

    /// The hand's yaw about z (radians) that turns a forearm running along −y towards the
    /// person.
    pub fn yaw(self) -> f32 {
        let [x, y] = self.outward();
        // Rotating (0, −1) by the yaw gives (x, y).
        x.atan2(-y)
    }
}

macro_rules! section {
    ($(#[doc = $sdoc:literal])+ $name:ident {
        $( $(#[doc = $doc:literal])+ $field:ident : $ty:ty = $default:expr; )+
    }) => {
        $(#[doc = $sdoc])+
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        #[serde(default, deny_unknown_fields)]
        pub struct $name {
            $( $(#[doc = $doc])+ pub $field: $ty, )+
        }

        impl Default for $name {
            fn default() -> Self {
                $name { $( $field: $default, )+ }
            }
        }

        impl $name {
            /// Every field's name and documentation, in declaration order.
            pub const FIELDS: &[(&str, &str)] =
                &[ $( (stringify!($field), concat!($($doc, "\n"),+)), )+ ];
        }
    };
}

section! {
    /// The baseplate.
    PlateLook {
        /// The baseplate's colours (LEGO's 48x48 plates come in green, light and dark bluish
        /// grey, blue, tan, white, ...), one drawn per demonstration.
        colours: Vec<Rgb> = vec![Rgb::hex(0x6C6E68)];
    }
}

section! {
    /// The table under the plate.
    TableLook {
        /// The table's colours, one drawn per demonstration.
        colours: Vec<Rgb> = vec![Rgb::hex(0xC8B496)];
        /// Its patterns, one drawn per demonstration.
        textures: Vec<TableTexture> = vec![TableTexture::Plain];
        /// How far the pattern swings the table's albedo, relative (0: plain).
        texture_contrast: [f64; 2] = [0.0, 0.0];
        /// The period of the grain or weave, metres.
        grain_period_m: [f64; 2] = [0.004, 0.02];
        /// How far slow blotches (stains, a cloth's folds, uneven light from the room) swing
        /// the table's albedo, relative.
        blotch: [f64; 2] = [0.0, 0.0];
    }
}

section! {
    /// The room's lights: the first casts shadows, the others fill. Their total irradiance on
    /// a face looking up is the intensity; a brick top under intensity 1 and white light shows
    /// its palette colour, above 1 bright tops clip.
    Lights {
        /// How many lights (1 to 3).
        count: [u32; 2] = [1, 3];
        /// Each light's colour temperature, kelvin (2,700: a warm bulb; 6,500: daylight).
        temperature_k: [f64; 2] = [2700.0, 6500.0];
        /// The camera's white balance: the temperature it corrects for, relative to the first
        /// light's (0: perfect auto white balance).
        white_balance_error: [f64; 2] = [-0.1, 0.1];
        /// Each light's elevation above the table, degrees.
        elevation_deg: [f64; 2] = [35.0, 85.0];
        /// Each light's azimuth about the plate, degrees.
        azimuth_deg: [f64; 2] = [0.0, 360.0];
        /// The total irradiance on a face looking up (1: nominal).
        intensity: [f64; 2] = [0.7, 1.4];
        /// The share of that irradiance that comes from everywhere (ambient, never shadowed).
        ambient_share: [f64; 2] = [0.25, 0.55];
    }
}

section! {
    /// Where a person puts the camera: looking at a point near the plate's centre from a
    /// distance and a tilt, from any side, rolled.
    CameraPlacement {
        /// Distance from the point looked at, metres.
        distance_m: [f64; 2] = [0.35, 0.8];
        /// Angle between the view axis and the vertical, degrees.
        tilt_deg: [f64; 2] = [0.0, 45.0];
        /// The side the camera stands on, degrees about the plate (90: beyond the far edge).
        azimuth_deg: [f64; 2] = [0.0, 360.0];
        /// Roll about the view axis, degrees.
        roll_deg: [f64; 2] = [-10.0, 10.0];
        /// How far the point looked at lies from the plate's centre, metres (parts of the
        /// plate may leave the view).
        aim_offset_m: [f64; 2] = [0.0, 0.06];
    }
}

section! {
    /// The bricks' plastic.
    BrickLook {
        /// Largest relative change of one brick's albedo from its colour's (moulding batches
        /// differ; each brick draws its own, per channel).
        colour_variation: f64 = 0.0;
        /// Strength of the key light's glossy highlight on bricks (0: matte).
        gloss: [f64; 2] = [0.0, 0.0];
    }
}

section! {
    /// The person building.
    People {
        /// The sides of the plate a person may stand on.
        sides: Vec<Side> = vec![Side::Near];
        /// Largest turn of the hand about the vertical from straight at the plate, degrees.
        yaw_jitter_deg: f64 = 0.0;
        /// The hand's size, relative to an adult's average.
        hand_scale: [f64; 2] = [1.0, 1.0];
        /// The skin tone (0: the lightest, 1: the darkest the twin knows).
        skin_tone: [f64; 2] = [0.0, 1.0];
        /// Probability that the person wears gloves.
        glove_probability: f64 = 0.0;
        /// The gloves' colours.
        glove_colours: Vec<Rgb> = vec![Rgb::hex(0x3060C8)];
        /// Probability that a sleeve covers the forearm.
        sleeve_probability: f64 = 0.0;
        /// The sleeves' colours.
        sleeve_colours: Vec<Rgb> = vec![Rgb::hex(0x22304A)];
        /// Probability that the other hand rests in view at the plate's edge for part of the
        /// recording, still, while nothing else moves.
        resting_hand_probability: f64 = 0.0;
    }
}

section! {
    /// What the camera's optics and image pipeline do to the colour image.
    Capture {
        /// Radial distortion k1 of the colour lens left in the registered image
        /// (Brown–Conrady).
        distortion_k1: [f64; 2] = [0.0, 0.0];
        /// Radial distortion k2.
        distortion_k2: [f64; 2] = [0.0, 0.0];
        /// Tangential distortion p1 (and p2, drawn from the same range).
        distortion_p: [f64; 2] = [0.0, 0.0];
        /// How far colour sits from depth after registration, pixels (colour and depth come
        /// from two sensors).
        registration_px: [f64; 2] = [0.0, 0.0];
        /// How far the camera is knocked once during the recording, metres.
        nudge_m: [f64; 2] = [0.0, 0.0];
        /// How far it turns when knocked, degrees.
        nudge_deg: [f64; 2] = [0.0, 0.0];
        /// Exposure time that blurs a moving hand, seconds.
        motion_blur_s: [f64; 2] = [0.0, 0.0];
        /// Probability that colour frames come through JPEG compression.
        jpeg_probability: f64 = 0.0;
        /// The JPEG quality (1 to 100).
        jpeg_quality: [u32; 2] = [75, 95];
        /// How many times auto-exposure steps during the recording.
        exposure_steps: [u32; 2] = [0, 0];
        /// The size of one step, relative (up or down).
        exposure_step: [f64; 2] = [0.05, 0.25];
    }
}
