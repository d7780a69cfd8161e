//! The named worlds besides `default`: `randomized` (what training draws from) and `heldout`
//! (values the training never draws, for evaluation only).

use super::World;
use super::sections::{
    BrickLook, CameraPlacement, Capture, Lights, People, PlateLook, Rgb, Side, TableLook,
    TableTexture,
};

const ALL_SIDES: [Side; 4] = [Side::Near, Side::Far, Side::Left, Side::Right];

fn colours(hex: &[u32]) -> Vec<Rgb> {
    hex.iter().map(|&v| Rgb::hex(v)).collect()
}

/// The training ranges: the baseplates LEGO sells in the commonest colours, wood, laminate and
/// cloth tables, one to three lights from a warm bulb to daylight, the camera where a person
/// would put it, glossy bricks, any person from any side, a real colour camera's optics.
pub(super) fn randomized() -> World {
    World {
        name: "randomized".into(),
        evaluation_only: false,
        plate: PlateLook {
            colours: colours(&[0x237841, 0xA0A5A9, 0x6C6E68, 0x0055BF, 0xF4F4F4]),
        },
        table: TableLook {
            colours: colours(&[0xC8B496, 0x8B5A2B, 0xD8D0C0, 0x505860, 0x2C3E50, 0xE8E8E4]),
            textures: vec![TableTexture::Plain, TableTexture::Wood, TableTexture::Cloth],
            texture_contrast: [0.0, 0.25],
            grain_period_m: [0.004, 0.02],
            blotch: [0.0, 0.15],
        },
        light: Some(Lights::default()),
        camera: Some(CameraPlacement::default()),
        bricks: BrickLook {
            colour_variation: 0.05,
            gloss: [0.0, 0.5],
        },
        people: People {
            sides: ALL_SIDES.to_vec(),
            yaw_jitter_deg: 20.0,
            hand_scale: [0.85, 1.15],
            skin_tone: [0.0, 1.0],
            glove_probability: 0.2,
            glove_colours: colours(&[0x3060C8, 0x202428, 0xF0F0F0]),
            sleeve_probability: 0.5,
            sleeve_colours: colours(&[0x22304A, 0x808080, 0x9A2020, 0xE0E0E0, 0x2E5E3A]),
            resting_hand_probability: 0.3,
        },
        capture: Capture {
            distortion_k1: [-0.08, 0.08],
            distortion_k2: [-0.05, 0.05],
            distortion_p: [-0.002, 0.002],
            registration_px: [0.0, 2.0],
            nudge_m: [0.0, 0.003],
            nudge_deg: [0.0, 0.3],
            motion_blur_s: [0.0, 0.015],
            jpeg_probability: 0.5,
            jpeg_quality: [70, 95],
            exposure_steps: [0, 3],
            exposure_step: [0.05, 0.25],
        },
    }
}

/// Beyond the training ranges: plate and table colours training never shows, cold light from
/// low in the sky, bright enough to clip, a camera farther and more tilted than training
/// places it, larger hands in other gloves and sleeves, stronger optics and compression.
pub(super) fn heldout() -> World {
    World {
        name: "heldout".into(),
        evaluation_only: true,
        plate: PlateLook {
            colours: colours(&[0xE4CD9E, 0x4B9F4A, 0x958A73]),
        },
        table: TableLook {
            colours: colours(&[0x1A1A1A, 0x8E1B1B, 0x1F4E9A, 0xF0E6B0]),
            textures: vec![TableTexture::Wood, TableTexture::Cloth],
            texture_contrast: [0.25, 0.35],
            grain_period_m: [0.02, 0.03],
            blotch: [0.15, 0.25],
        },
        light: Some(Lights {
            count: [2, 3],
            temperature_k: [6500.0, 9000.0],
            white_balance_error: [0.1, 0.15],
            elevation_deg: [20.0, 35.0],
            azimuth_deg: [0.0, 360.0],
            intensity: [1.4, 1.7],
            ambient_share: [0.15, 0.25],
        }),
        camera: Some(CameraPlacement {
            distance_m: [0.8, 0.9],
            tilt_deg: [45.0, 52.0],
            azimuth_deg: [0.0, 360.0],
            roll_deg: [10.0, 15.0],
            aim_offset_m: [0.06, 0.08],
        }),
        bricks: BrickLook {
            colour_variation: 0.08,
            gloss: [0.5, 0.8],
        },
        people: People {
            sides: ALL_SIDES.to_vec(),
            yaw_jitter_deg: 30.0,
            hand_scale: [1.15, 1.3],
            skin_tone: [0.0, 1.0],
            glove_probability: 0.5,
            glove_colours: colours(&[0x6A3D9A, 0xE07020]),
            sleeve_probability: 0.7,
            sleeve_colours: colours(&[0xD8B020, 0xD070A0]),
            resting_hand_probability: 0.5,
        },
        capture: Capture {
            distortion_k1: [0.08, 0.12],
            distortion_k2: [0.05, 0.08],
            distortion_p: [0.002, 0.003],
            registration_px: [2.0, 3.0],
            nudge_m: [0.003, 0.005],
            nudge_deg: [0.3, 0.5],
            motion_blur_s: [0.015, 0.025],
            jpeg_probability: 1.0,
            jpeg_quality: [55, 70],
            exposure_steps: [2, 4],
            exposure_step: [0.25, 0.35],
        },
    }
}
