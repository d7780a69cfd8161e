//! Per-frame sensor effects applied to a render.

use rayon::prelude::*;

use super::{SensorProfile, mix};
use crate::colour::linear_to_srgb;
use crate::frame::{RgbdFrame, depth_counts};
use crate::render::{GBuffer, Sample};
use crate::scene::Surface;

/// A sensor profile bound to one recording's seed: the per-brick biases and drift phases are
/// fixed by the seed; per-pixel noise depends on (seed, frame index, pixel).
#[derive(Clone, Debug, PartialEq)]
pub struct SensorModel {
    /// The profile.
    pub profile: SensorProfile,
    seed: u64,
    /// Phases of the exposure and the three white-balance drifts, radians.
    phases: [f64; 5],
}

/// A uniform value in `[0, 1)` from the top 24 bits.
fn unit(bits: u64) -> f32 {
    (bits >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
}

/// An approximately standard normal value from 64 random bits: the sum of four 16-bit uniforms
/// (Irwin–Hall), centred and scaled to unit variance. Its tails end at ±3.46.
fn normal(bits: u64) -> f32 {
    let lanes = (bits & 0xFFFF) + ((bits >> 16) & 0xFFFF) + ((bits >> 32) & 0xFFFF) + (bits >> 48);
    (lanes as f32 / 65536.0 - 2.0) * 3f32.sqrt()
}

impl SensorModel {
    /// The model of one recording.
    pub fn new(profile: SensorProfile, seed: u64) -> SensorModel {
        let phase = |k: u64| f64::from(unit(mix(seed ^ (0xD21F_7000 + k)))) * std::f64::consts::TAU;
        SensorModel {
            profile,
            seed,
            phases: [phase(0), phase(1), phase(2), phase(3), phase(4)],
        }
    }

    /// The constant depth offset of brick `id`, metres.
    pub fn brick_bias(&self, id: u32) -> f64 {
        let u = f64::from(unit(mix(self.seed ^ 0xB1A5_0000_0000 ^ u64::from(id))));
        (2.0 * u - 1.0) * self.profile.brick_bias_max_m
    }

    /// The exposure (gain on linear colour) at time `t` seconds.
    pub fn exposure(&self, t: f64) -> f64 {
        let p = &self.profile;
        let w = std::f64::consts::TAU * t / p.exposure_period_s.max(1e-3);
        1.0 + p.exposure_drift * (0.7 * (w + self.phases[0]).sin() + 0.3 * (2.7 * w).sin())
    }

    /// The white-balance gains (red, green, blue) at time `t` seconds.
    pub fn white_balance(&self, t: f64) -> [f64; 3] {
        let p = &self.profile;
        let w = std::f64::consts::TAU * t / p.white_balance_period_s.max(1e-3);
        [1, 2, 3].map(|k| 1.0 + p.white_balance_drift * (w + self.phases[k]).sin())
    }

    /// The recorded frame of render `g`, frame number `index` at time `t` seconds.
    pub fn apply(&self, g: &GBuffer, index: u64, t: f64, out: &mut RgbdFrame) {
        out.resize(g.width, g.height);
        let exposure = self.exposure(t);
        let gains = self.white_balance(t).map(|w| (w * exposure) as f32);
        let width = g.width as usize;
        let frame_seed = mix(self.seed ^ index.wrapping_mul(0x9E37_79B9));
        out.colour
            .par_chunks_mut(3 * width)
            .zip(out.depth.par_chunks_mut(width))
            .enumerate()
            .for_each(|(y, (colour, depth))| {
                for x in 0..width {
                    let i = y * width + x;
                    let s = &g.samples[i];
                    let bits = mix(frame_seed ^ (i as u64).wrapping_mul(0xA24B_AED4_963E_E407));
                    let rgb = &mut colour[3 * x..3 * x + 3];
                    for (c, ((v, gain), k)) in
                        rgb.iter_mut().zip(s.colour.iter().zip(gains).zip(1u64..))
                    {
                        let encoded = f32::from(linear_to_srgb(v * gain));
                        let noise = normal(mix(bits ^ k)) * self.profile.colour_noise_sigma as f32;
                        *c = (encoded + noise).round().clamp(0.0, 255.0) as u8;
                    }
                    depth[x] = depth_counts(self.depth(g, x, y, s, bits));
                }
            });
    }

    /// The measured depth of one pixel, metres (0 for no return).
    fn depth(&self, g: &GBuffer, x: usize, y: usize, s: &Sample, bits: u64) -> f64 {
        let p = &self.profile;
        let z = f64::from(s.depth);
        if s.surface() == Surface::Nothing || z < p.min_range_m || z > p.max_range_m {
            return 0.0;
        }
        let drop_bits = mix(bits ^ 0xD0);
        let u = f64::from(unit(drop_bits));
        let dark = (1.0 - f64::from(s.reflectance) / p.dark_reflectance).max(0.0);
        let glancing = (1.0 - f64::from(s.facing) / p.glancing_cos).max(0.0);
        let keep = (1.0 - p.random_dropout_probability)
            * (1.0 - p.dark_dropout_probability * dark)
            * (1.0 - p.glancing_dropout_probability * glancing);
        if u >= keep {
            return 0.0;
        }
        let mut z = z;
        if p.flying_pixel_probability > 0.0
            && let Some(other) = self.edge_neighbour(g, x, y, z)
        {
            let fly_bits = mix(bits ^ 0xF1);
            if f64::from(unit(fly_bits)) < p.flying_pixel_probability {
                z += (other - z) * f64::from(unit(mix(fly_bits)));
            }
        }
        if let Surface::Brick(id) = s.surface() {
            z += self.brick_bias(id);
        }
        z + f64::from(normal(mix(bits ^ 0xDE))) * p.depth_sigma(z)
    }

    /// The depth across an edge at pixel `(x, y)`: the neighbour with the largest jump beyond
    /// `edge_jump_m`.
    fn edge_neighbour(&self, g: &GBuffer, x: usize, y: usize, z: f64) -> Option<f64> {
        let (w, h) = (g.width as usize, g.height as usize);
        let mut best: Option<f64> = None;
        let mut jump = self.profile.edge_jump_m;
        let neighbours = [
            (x.wrapping_sub(1), y),
            (x + 1, y),
            (x, y.wrapping_sub(1)),
            (x, y + 1),
        ];
        for (nx, ny) in neighbours {
            if nx < w && ny < h {
                let d = f64::from(g.samples[ny * w + nx].depth);
                if d > 0.0 && (d - z).abs() > jump {
                    jump = (d - z).abs();
                    best = Some(d);
                }
            }
        }
        best
    }
}
