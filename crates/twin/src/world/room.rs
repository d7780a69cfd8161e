//! One drawn set-up: a [`World`]'s ranges made values by a seed.

use glam::{DVec3, Vec2, Vec3};
use lego::Plate;
use lego::catalogue::STUD_PITCH;
use rand::distr::uniform::SampleUniform;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rgbd::camera::{Pose, plate_centre};
use rgbd::colour::srgb_to_linear_rgb;

use super::World;
use super::light::temperature_rgb;
use super::sections::{Lights, Rgb, Side};
use crate::scene::{FillLight, Lighting, Scene, TablePattern};

/// What the colour lens and the registration of colour to depth leave in the colour image.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Optics {
    /// Brown–Conrady coefficients `[k1, k2, p1, p2]`.
    pub distortion: [f64; 4],
    /// The colour image's offset from depth, pixels `[x, y]`.
    pub registration_px: [f64; 2],
}

impl Optics {
    /// Whether the colour image is the depth's (no distortion, no offset).
    pub fn is_identity(&self) -> bool {
        self.distortion == [0.0; 4] && self.registration_px == [0.0; 2]
    }
}

/// The camera knocked once during the recording.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nudge {
    /// When, as a fraction of the recording.
    pub at: f64,
    /// How far it moves (plate frame), metres.
    pub offset: DVec3,
    /// How far it turns (rotation vector in the camera frame), radians.
    pub turn: DVec3,
}

/// The other hand, resting still at the plate's edge for part of the recording.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resting {
    /// Its pinch point (plate frame, metres).
    pub pinch: Vec3,
    /// From when, as a fraction of the recording.
    pub from: f64,
    /// Until when, as a fraction of the recording.
    pub until: f64,
}

/// One demonstration's set-up, drawn from a world.
#[derive(Clone, Debug, PartialEq)]
pub struct Room {
    /// The world's name.
    pub world: String,
    /// Where the camera stands, if the world places it (else where the calibration says).
    pub camera: Option<Pose>,
    /// The room's light (before the sensor profile's drift about it).
    pub lighting: Lighting,
    /// The baseplate's linear albedo.
    pub plate_albedo: Vec3,
    /// The table's linear albedo.
    pub table_albedo: Vec3,
    /// The table's pattern.
    pub table_pattern: TablePattern,
    /// Largest relative change of a brick's albedo.
    pub brick_variation: f32,
    /// Strength of the glossy highlight on bricks.
    pub gloss: f32,
    /// The side the person stands on.
    pub side: Side,
    /// The hand's turn from straight at the plate, radians.
    pub yaw_jitter: f32,
    /// The hand's size, relative.
    pub hand_scale: f32,
    /// The skin tone range `[lightest, darkest]` (0..1) a person's tone is drawn in.
    pub skin_tone: [f32; 2],
    /// The gloves' linear albedo, if the person wears gloves.
    pub glove: Option<Vec3>,
    /// The sleeve's linear albedo, if a sleeve covers the forearm.
    pub sleeve: Option<Vec3>,
    /// The other hand resting in view, if it does.
    pub resting: Option<Resting>,
    /// The colour image's optics.
    pub optics: Optics,
    /// The camera knocked once, if it is.
    pub nudge: Option<Nudge>,
    /// Exposure time blurring a moving hand, seconds.
    pub motion_blur_s: f64,
    /// The JPEG quality colour frames pass through, if they do.
    pub jpeg_quality: Option<u8>,
    /// Auto-exposure steps: when (fraction of the recording) and by what factor.
    pub exposure_steps: Vec<(f64, f32)>,
    /// The seed of per-brick draws.
    pub seed: u64,
}

impl Room {
    /// Gives `scene` the room's plate, table and plastic: their colours, the table's pattern,
    /// the bricks' gloss and each brick's own shade of its colour.
    pub fn dress(&self, scene: &mut Scene) {
        if let Some(plate) = &mut scene.baseplate {
            plate.albedo = self.plate_albedo;
        }
        scene.table_albedo = self.table_albedo;
        scene.table_pattern = self.table_pattern;
        scene.brick_gloss = self.gloss;
        if self.brick_variation > 0.0 {
            for brick in &mut scene.bricks {
                brick.albedo *= self.brick_shade(brick.id);
            }
        }
    }

    /// Brick `id`'s albedo factor per channel: its moulding's own shade of its colour.
    pub fn brick_shade(&self, id: u32) -> Vec3 {
        let amount = self.brick_variation;
        let unit = |k: u64| {
            let bits = crate::sensor::mix(self.seed ^ (u64::from(id) << 8) ^ k);
            (bits >> 40) as f32 / (1u64 << 24) as f32
        };
        let shade = 1.0 + amount * (2.0 * unit(0) - 1.0);
        Vec3::new(unit(1), unit(2), unit(3)).map(|u| shade + 0.3 * amount * (2.0 * u - 1.0))
    }
}

/// A value drawn from `[low, high]` (`low` itself when the range is empty or one value).
fn span<T: SampleUniform + PartialOrd + Copy>(rng: &mut ChaCha8Rng, [low, high]: [T; 2]) -> T {
    if high > low {
        rng.random_range(low..=high)
    } else {
        low
    }
}

fn pick<T: Copy>(rng: &mut ChaCha8Rng, list: &[T], fallback: T) -> T {
    match list.len() {
        0 => fallback,
        1 => list[0],
        n => list[rng.random_range(0..n)],
    }
}

fn linear(rgb: Rgb) -> Vec3 {
    srgb_to_linear_rgb(rgb.0)
}

/// A unit vector on the sphere, drawn.
fn direction(rng: &mut ChaCha8Rng) -> DVec3 {
    let z: f64 = rng.random_range(-1.0..=1.0);
    let phi = rng.random_range(0.0..std::f64::consts::TAU);
    let r = (1.0 - z * z).sqrt();
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

impl World {
    /// The set-up of the demonstration with `seed` on `plate`. The world's draws come from
    /// their own stream, so the default world leaves every other draw of the seed as it was.
    pub fn draw(&self, plate: Plate, seed: u64) -> Room {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x3A0D_D00D_5EED);
        let table_pattern = TablePattern {
            texture: pick(&mut rng, &self.table.textures, super::TableTexture::Plain),
            contrast: span(&mut rng, self.table.texture_contrast) as f32,
            period_m: span(&mut rng, self.table.grain_period_m).max(1e-3) as f32,
            blotch: span(&mut rng, self.table.blotch) as f32,
            phase: [(); 4].map(|_| rng.random_range(0.0..std::f32::consts::TAU)),
        };
        let plate_albedo = linear(pick(&mut rng, &self.plate.colours, Rgb::hex(0x6C6E68)));
        let table_albedo = linear(pick(&mut rng, &self.table.colours, Rgb::hex(0xC8B496)));
        let lighting = match &self.light {
            Some(lights) => draw_lights(lights, &mut rng),
            None => Lighting::nominal(),
        };
        let camera = self
            .camera
            .as_ref()
            .map(|c| draw_camera(c, plate, &mut rng));
        let people = &self.people;
        let side = pick(&mut rng, &people.sides, Side::Near);
        let yaw_jitter =
            span(&mut rng, [-people.yaw_jitter_deg, people.yaw_jitter_deg]).to_radians() as f32;
        let hand_scale = span(&mut rng, people.hand_scale) as f32;
        let chance = |rng: &mut ChaCha8Rng, p: f64| p > 0.0 && rng.random_bool(p.min(1.0));
        let glove = chance(&mut rng, people.glove_probability)
            .then(|| linear(pick(&mut rng, &people.glove_colours, Rgb::hex(0x3060C8))));
        let sleeve = chance(&mut rng, people.sleeve_probability)
            .then(|| linear(pick(&mut rng, &people.sleeve_colours, Rgb::hex(0x22304A))));
        let resting = chance(&mut rng, people.resting_hand_probability)
            .then(|| draw_resting(plate, side, hand_scale, &mut rng));
        let capture = &self.capture;
        let optics = Optics {
            distortion: [
                span(&mut rng, capture.distortion_k1),
                span(&mut rng, capture.distortion_k2),
                span(&mut rng, capture.distortion_p),
                span(&mut rng, capture.distortion_p),
            ],
            registration_px: {
                let length = span(&mut rng, capture.registration_px);
                let angle = rng.random_range(0.0..std::f64::consts::TAU);
                [length * angle.cos(), length * angle.sin()]
            },
        };
        let nudge_m = span(&mut rng, capture.nudge_m);
        let nudge_deg = span(&mut rng, capture.nudge_deg);
        let nudge = (nudge_m > 0.0 || nudge_deg > 0.0).then(|| Nudge {
            at: rng.random_range(0.2..0.8),
            offset: direction(&mut rng) * nudge_m,
            turn: direction(&mut rng) * nudge_deg.to_radians(),
        });
        let motion_blur_s = span(&mut rng, capture.motion_blur_s);
        let jpeg_quality = chance(&mut rng, capture.jpeg_probability)
            .then(|| span(&mut rng, capture.jpeg_quality).clamp(1, 100) as u8);
        let steps = span(&mut rng, capture.exposure_steps);
        let mut exposure_steps: Vec<(f64, f32)> = (0..steps)
            .map(|_| {
                let size = span(&mut rng, capture.exposure_step) as f32;
                let up = rng.random_bool(0.5);
                let at = rng.random_range(0.05..0.95);
                (at, if up { 1.0 + size } else { 1.0 / (1.0 + size) })
            })
            .collect();
        exposure_steps.sort_by(|a, b| a.0.total_cmp(&b.0));
        let gloss = span(&mut rng, self.bricks.gloss) as f32;
        Room {
            world: self.name.clone(),
            camera,
            lighting,
            plate_albedo,
            table_albedo,
            table_pattern,
            brick_variation: self.bricks.colour_variation as f32,
            gloss,
            side,
            yaw_jitter,
            hand_scale,
            skin_tone: people.skin_tone.map(|t| t.clamp(0.0, 1.0) as f32),
            glove,
            sleeve,
            resting,
            optics,
            nudge,
            motion_blur_s,
            jpeg_quality,
            exposure_steps,
            seed: rng.random(),
        }
    }
}

/// The key light and its fills.
fn draw_lights(lights: &Lights, rng: &mut ChaCha8Rng) -> Lighting {
    let n = span(rng, lights.count).clamp(1, 3) as usize;
    let key_kelvin = span(rng, lights.temperature_k);
    let balance = temperature_rgb(key_kelvin * (1.0 + span(rng, lights.white_balance_error)));
    let intensity = span(rng, lights.intensity) as f32;
    let ambient_share = span(rng, lights.ambient_share).clamp(0.0, 1.0) as f32;
    // The key light takes at least half of the directional share.
    let mut shares: Vec<f32> = (0..n)
        .map(|i| {
            if i == 0 {
                1.0
            } else {
                rng.random_range(0.1..1.0)
            }
        })
        .collect();
    let total: f32 = shares.iter().sum();
    shares.iter_mut().for_each(|s| *s /= total);
    let mut light = |share: f32| {
        let kelvin = span(rng, lights.temperature_k);
        let elevation = span(rng, lights.elevation_deg)
            .clamp(5.0, 90.0)
            .to_radians();
        let azimuth = span(rng, lights.azimuth_deg).to_radians();
        let direction = Vec3::new(
            (elevation.cos() * azimuth.cos()) as f32,
            (elevation.cos() * azimuth.sin()) as f32,
            elevation.sin() as f32,
        );
        let colour = temperature_rgb(kelvin) / balance;
        let irradiance = intensity * (1.0 - ambient_share) * share / direction.z.max(0.2);
        (direction, colour, irradiance)
    };
    let (sun_direction, tint, sun) = light(shares[0]);
    let mut fills = [FillLight::OFF; 2];
    for (fill, &share) in fills.iter_mut().zip(&shares[1..]) {
        let (direction, colour, irradiance) = light(share);
        *fill = FillLight {
            direction,
            irradiance: colour * irradiance,
        };
    }
    Lighting {
        ambient: intensity * ambient_share,
        sun,
        sun_direction,
        tint,
        shadows: true,
        fills,
    }
}

/// The camera's pose: looking at a point near the plate's centre from the drawn distance, tilt
/// and side, rolled, with the image's top away from the camera's side.
fn draw_camera(placement: &super::CameraPlacement, plate: Plate, rng: &mut ChaCha8Rng) -> Pose {
    let aim = span(rng, placement.aim_offset_m);
    let aim_angle = rng.random_range(0.0..std::f64::consts::TAU);
    let target =
        plate_centre(plate) + DVec3::new(aim * aim_angle.cos(), aim * aim_angle.sin(), 0.0);
    let distance = span(rng, placement.distance_m).max(0.05);
    let tilt = span(rng, placement.tilt_deg).clamp(0.0, 80.0).to_radians();
    let azimuth = span(rng, placement.azimuth_deg).to_radians();
    let roll = span(rng, placement.roll_deg).to_radians();
    let toward = DVec3::new(azimuth.cos(), azimuth.sin(), 0.0);
    let eye = target + distance * (tilt.sin() * toward + DVec3::new(0.0, 0.0, tilt.cos()));
    let pose = Pose::look_at(eye, target, -toward);
    pose.perturbed(DVec3::ZERO, DVec3::new(0.0, 0.0, roll))
}

/// The other hand: flat at the person's edge of the plate, its fingers a few studs onto it.
fn draw_resting(plate: Plate, side: Side, scale: f32, rng: &mut ChaCha8Rng) -> Resting {
    let pitch = STUD_PITCH as f32;
    let size = Vec2::new(plate.width as f32, plate.depth as f32) * pitch;
    let [ox, oy] = side.outward();
    let out = Vec2::new(ox, oy);
    let along = Vec2::new(-oy, ox).abs();
    let centre = size / 2.0;
    let edge = centre + out * (out.abs().dot(size) / 2.0);
    let inset = rng.random_range(0.015..0.035);
    let lateral = rng.random_range(-0.35..0.35) * along.dot(size);
    let pinch = edge - out * inset + along * lateral;
    let from = rng.random_range(0.0..0.6);
    Resting {
        pinch: pinch.extend(0.0095 * scale),
        from,
        until: (from + rng.random_range(0.2..0.5)).min(1.0),
    }
}
