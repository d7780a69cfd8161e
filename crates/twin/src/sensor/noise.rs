//! Per-frame sensor effects applied to a render.

use rayon::prelude::*;

use super::{SensorProfile, mix};
use crate::render::{GBuffer, RenderOptions, Sample};
use crate::scene::Surface;
use rgbd::colour::SrgbEncoder;
use rgbd::frame::{RgbdFrame, depth_counts};

/// A sensor profile bound to one recording's seed: the per-brick biases and drift phases are
/// fixed by the seed; per-pixel noise depends on (seed, frame index, pixel).
#[derive(Clone, Debug, PartialEq)]
pub struct SensorModel {
    /// The profile.
    pub profile: SensorProfile,
    seed: u64,
    /// Phases of the exposure and the three white-balance drifts, radians.
    phases: [f64; 5],
    /// The biases of the first bricks, metres (looked up per pixel).
    biases: Vec<f32>,
}

/// Bricks whose bias is kept in a table.
const BIAS_TABLE: u32 = 1024;

/// A uniform value in `[0, 1)` from the low 24 bits.
fn unit(bits: u64) -> f32 {
    (bits & 0xFF_FFFF) as f32 * (1.0 / (1u64 << 24) as f32)
}

/// An approximately standard normal value from 32 random bits: the sum of four 8-bit uniforms
/// (Irwin–Hall), centred and scaled to unit variance (variance of the discrete sum included).
/// Its tails end at ±3.46.
fn normal(bits: u32) -> f32 {
    let sum = (bits & 0xFF) + ((bits >> 8) & 0xFF) + ((bits >> 16) & 0xFF) + (bits >> 24);
    // Four uniform bytes: mean 4 · 127.5, variance 4 · (256² − 1) / 12.
    const MEAN: f32 = 510.0;
    const INV_STD: f32 = 0.006_765_875; // 1 / sqrt(4 · 65535 / 12)
    (sum as f32 - MEAN) * INV_STD
}

impl SensorModel {
    /// The model of one recording.
    pub fn new(profile: SensorProfile, seed: u64) -> SensorModel {
        let phase = |k: u64| f64::from(unit(mix(seed ^ (0xD21F_7000 + k)))) * std::f64::consts::TAU;
        let mut model = SensorModel {
            profile,
            seed,
            phases: [phase(0), phase(1), phase(2), phase(3), phase(4)],
            biases: Vec::new(),
        };
        model.biases = (0..BIAS_TABLE)
            .map(|id| model.brick_bias(id) as f32)
            .collect();
        model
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

    /// The recorded frame of render `g`, frame number `index` at time `t` seconds; rows are
    /// processed on rayon's pool when `options.parallel`.
    pub fn apply(
        &self,
        g: &GBuffer,
        index: u64,
        t: f64,
        out: &mut RgbdFrame,
        options: RenderOptions,
    ) {
        out.resize(g.width, g.height);
        let exposure = self.exposure(t);
        let gains = self.white_balance(t).map(|w| (w * exposure) as f32);
        let width = g.width as usize;
        let frame_seed = mix(self.seed ^ index.wrapping_mul(0x9E37_79B9));
        let colour_sigma = self.profile.colour_noise_sigma as f32;
        let srgb = SrgbEncoder::new();
        let constants = DepthConstants::of(&self.profile);
        let row = |(y, (colour, depth)): (usize, (&mut [u8], &mut [u16]))| {
            let samples = &g.samples[y * width..(y + 1) * width];
            let pixels = samples
                .iter()
                .zip(colour.chunks_exact_mut(3))
                .zip(depth.iter_mut());
            for (x, ((s, rgb), d)) in pixels.enumerate() {
                let i = (y * width + x) as u64;
                let a = mix(frame_seed ^ i.wrapping_mul(0xA24B_AED4_963E_E407));
                let b = mix(a);
                let normals = [a as u32, (a >> 32) as u32, b as u32];
                for (((c, &v), gain), n) in rgb.iter_mut().zip(&s.colour).zip(gains).zip(normals) {
                    let encoded = f32::from(srgb.encode(v * gain));
                    *c = (encoded + normal(n) * colour_sigma + 0.5).clamp(0.0, 255.0) as u8;
                }
                let z = self.depth(&constants, g, (x, y), s, normal((b >> 32) as u32), mix(b));
                *d = depth_counts(z);
            }
        };
        if options.parallel {
            out.colour
                .par_chunks_mut(3 * width)
                .zip(out.depth.par_chunks_mut(width))
                .enumerate()
                .for_each(row);
        } else {
            out.colour
                .chunks_mut(3 * width)
                .zip(out.depth.chunks_mut(width))
                .enumerate()
                .for_each(row);
        }
    }

    /// The measured depth of one pixel, metres (0 for no return), given a standard normal
    /// value and 64 random bits.
    #[inline]
    fn depth(
        &self,
        k: &DepthConstants,
        g: &GBuffer,
        (x, y): (usize, usize),
        s: &Sample,
        gauss: f32,
        bits: u64,
    ) -> f32 {
        let z = s.depth;
        let surface = s.surface();
        if surface == Surface::Nothing || z < k.min_range || z > k.max_range {
            return 0.0;
        }
        let dark = (1.0 - s.reflectance * k.inv_dark_reflectance).max(0.0);
        let glancing = (1.0 - s.facing * k.inv_glancing_cos).max(0.0);
        let keep =
            k.random_keep * (1.0 - k.dark_dropout * dark) * (1.0 - k.glancing_dropout * glancing);
        if unit(bits) >= keep {
            return 0.0;
        }
        let mut z = z;
        if unit(bits >> 24) < k.flying
            && let Some(other) = self.edge_neighbour(g, x, y, z, k.edge_jump)
        {
            z += (other - z) * unit(bits >> 40);
        }
        if let Surface::Brick(id) = surface {
            z += match self.biases.get(id as usize) {
                Some(&bias) => bias,
                None => self.brick_bias(id) as f32,
            };
        }
        (z + gauss * (k.sigma_base + k.sigma_quadratic * z * z)).max(0.0)
    }

    /// The depth across an edge at pixel `(x, y)`: the neighbour with the largest jump beyond
    /// `edge_jump_m`.
    fn edge_neighbour(
        &self,
        g: &GBuffer,
        x: usize,
        y: usize,
        z: f32,
        edge_jump: f32,
    ) -> Option<f32> {
        let (w, h) = (g.width as usize, g.height as usize);
        let mut best: Option<f32> = None;
        let mut jump = edge_jump;
        let neighbours = [
            (x.wrapping_sub(1), y),
            (x + 1, y),
            (x, y.wrapping_sub(1)),
            (x, y + 1),
        ];
        for (nx, ny) in neighbours {
            if nx < w && ny < h {
                let d = g.samples[ny * w + nx].depth;
                if d > 0.0 && (d - z).abs() > jump {
                    jump = (d - z).abs();
                    best = Some(d);
                }
            }
        }
        best
    }
}

/// The profile's depth parameters in single precision, divisions done once per frame.
struct DepthConstants {
    min_range: f32,
    max_range: f32,
    inv_dark_reflectance: f32,
    dark_dropout: f32,
    inv_glancing_cos: f32,
    glancing_dropout: f32,
    random_keep: f32,
    flying: f32,
    edge_jump: f32,
    sigma_base: f32,
    sigma_quadratic: f32,
}

impl DepthConstants {
    fn of(p: &SensorProfile) -> DepthConstants {
        DepthConstants {
            min_range: p.min_range_m as f32,
            max_range: p.max_range_m as f32,
            inv_dark_reflectance: (1.0 / p.dark_reflectance.max(1e-9)) as f32,
            dark_dropout: p.dark_dropout_probability as f32,
            inv_glancing_cos: (1.0 / p.glancing_cos.max(1e-9)) as f32,
            glancing_dropout: p.glancing_dropout_probability as f32,
            random_keep: (1.0 - p.random_dropout_probability) as f32,
            flying: p.flying_pixel_probability as f32,
            edge_jump: p.edge_jump_m as f32,
            sigma_base: p.depth_noise_base_m as f32,
            sigma_quadratic: p.depth_noise_quadratic_per_m as f32,
        }
    }
}
