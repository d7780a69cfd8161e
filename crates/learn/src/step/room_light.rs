//! The room's light against the twin's, from the bricks read so far.
//!
//! A brick's top gives its albedo times the room's gain (light and camera) relative to the
//! first keyframe's, which the twin's plate was taken from ([`vision::patch::Surroundings`]).
//! One surface cannot tell its colour from the light on it: a dark grey brick under a bright
//! lamp reads as a light grey one under a dim lamp. But every brick is one of the palette's
//! colours, so the gain that puts the bricks read so far nearest to palette colours is the
//! room's ([`RoomLight::gain`]). Per channel in log space, as light scales colours:
//!
//! cost(g) = Σᵢ min(d²(aᵢ e⁻ᵍ, palette), cap) + (σₙ / σ_g)² |g|²
//!
//! where d is a brick's log distance to its nearest palette colour, capped (a brick misread
//! beside a shadow or a hand should not pull the light), and the prior keeps the gain near one
//! when the bricks cannot tell (one brick, or bricks of one grey). The minimum is found by
//! alternating: each brick takes its nearest palette colour under the gain, then each channel's
//! gain is the best for those colours (a 1-D search), from several starting brightnesses. The
//! last [`EVIDENCE`] bricks read are the evidence, so a step costs the same in any plan.

use glam::Vec3;
use lego::Colour;
use rgbd::colour::srgb_to_linear_rgb;

/// Added to linear values before taking logs: a channel a colour lacks (yellow's blue) is then
/// compared in absolute terms, not as a ratio of two noisy near-zeros.
pub(crate) const DARK: f32 = 0.02;
/// The spread of the room's log gain per channel at the first keyframe against the twin's
/// nominal light: the root mean square over 200 rooms of the `randomized` world
/// (`room_gain_prior_is_the_randomized_worlds` measures it).
const GAIN_SD: f32 = 0.36;
/// The spread of a read brick's log albedo about its palette colour (its moulding's shade,
/// the sensor's noise, what the gain estimate leaves).
const READ_SD: f32 = 0.1;
/// The log gains searched per channel.
const GAIN_RANGE: f32 = 1.2;
/// Steps of the 1-D search's coarse pass over that range, and of its fine pass over one coarse
/// step either side of the best (under a hundredth of a log unit).
const GAIN_STEPS: usize = 25;
/// The bricks read last that the gain is fitted to: three numbers need few, and a step's cost
/// stays the same however big the plan grows.
const EVIDENCE: usize = 64;
/// The starting brightnesses (log gain on every channel) the alternation starts from.
const STARTS: [f32; 5] = [-0.6, -0.3, 0.0, 0.3, 0.6];
/// Rounds of the alternation at most (it settles in two or three).
const ROUNDS: usize = 12;

/// The palette's colours in log space, with [`DARK`] added.
fn palette_logs() -> Vec<[f32; 3]> {
    Colour::ALL
        .iter()
        .map(|c| log(srgb_to_linear_rgb(c.rgb())))
        .collect()
}

/// `v` in log space, with [`DARK`] added.
pub(crate) fn log(v: Vec3) -> [f32; 3] {
    (v + Vec3::splat(DARK)).to_array().map(f32::ln)
}

/// The bricks' tops read so far, for the room's light.
#[derive(Debug, Clone, Default)]
pub struct RoomLight {
    /// Each brick's albedo as read under the first keyframe's light.
    albedos: Vec<Vec3>,
}

impl RoomLight {
    /// Remembers a brick's albedo as read under the first keyframe's light.
    pub fn record(&mut self, albedo: Vec3) {
        self.albedos.push(albedo);
    }

    /// The gain per channel that best puts the bricks read so far and `also` on palette
    /// colours.
    pub fn gain(&self, also: Vec3) -> Vec3 {
        let recent = self.albedos.len().saturating_sub(EVIDENCE - 1);
        let logs: Vec<[f32; 3]> = self.albedos[recent..]
            .iter()
            .chain(std::iter::once(&also))
            .map(|&a| a.to_array())
            .collect();
        let fit = Fit::new(&logs);
        let best = STARTS
            .iter()
            .map(|&b| fit.settle([b; 3]))
            .min_by(|a, b| fit.cost(*a).total_cmp(&fit.cost(*b)))
            .unwrap_or([0.0; 3]);
        Vec3::from_array(best.map(f32::exp))
    }
}

/// The cost of gains for a set of albedos.
struct Fit<'a> {
    albedos: &'a [[f32; 3]],
    palette: Vec<[f32; 3]>,
    cap: f32,
    prior: f32,
}

impl<'a> Fit<'a> {
    fn new(albedos: &'a [[f32; 3]]) -> Fit<'a> {
        let palette = palette_logs();
        Fit {
            albedos,
            cap: nearest_pair(&palette).powi(2) / 4.0,
            palette,
            prior: (READ_SD / GAIN_SD).powi(2),
        }
    }

    /// Squared log distance of albedo `a` under gain `g` to palette colour `p`.
    fn distance(a: &[f32; 3], g: [f32; 3], p: &[f32; 3]) -> f32 {
        (0..3)
            .map(|c| (Self::channel(a[c], g[c]) - p[c]).powi(2))
            .sum()
    }

    /// Channel value `a` under log gain `g`, in log space.
    fn channel(a: f32, g: f32) -> f32 {
        (a * (-g).exp() + DARK).ln()
    }

    /// The palette colour nearest to `a` under `g`.
    fn nearest(&self, a: &[f32; 3], g: [f32; 3]) -> usize {
        (0..self.palette.len())
            .min_by(|&i, &j| {
                Self::distance(a, g, &self.palette[i]).total_cmp(&Self::distance(
                    a,
                    g,
                    &self.palette[j],
                ))
            })
            .unwrap_or(0)
    }

    /// The total cost of gain `g`.
    fn cost(&self, g: [f32; 3]) -> f32 {
        let data: f32 = self
            .albedos
            .iter()
            .map(|a| Self::distance(a, g, &self.palette[self.nearest(a, g)]).min(self.cap))
            .sum();
        data + self.prior * g.iter().map(|v| v * v).sum::<f32>()
    }

    /// The alternation from `start` until the colours stop changing.
    fn settle(&self, start: [f32; 3]) -> [f32; 3] {
        let mut g = start;
        let mut colours: Vec<usize> = Vec::new();
        for _ in 0..ROUNDS {
            let now: Vec<usize> = self.albedos.iter().map(|a| self.nearest(a, g)).collect();
            if now == colours {
                break;
            }
            colours = now;
            g = [0, 1, 2].map(|c| self.channel_gain(c, &colours));
        }
        g
    }

    /// The best log gain of channel `c` for the albedos taken as `colours`.
    fn channel_gain(&self, c: usize, colours: &[usize]) -> f32 {
        let cost = |g: f32| -> f32 {
            let data: f32 = self
                .albedos
                .iter()
                .zip(colours)
                .map(|(a, &k)| {
                    (Self::channel(a[c], g) - self.palette[k][c])
                        .powi(2)
                        .min(self.cap)
                })
                .sum();
            data + self.prior * g * g
        };
        let best_of = |low: f32, high: f32| {
            (0..GAIN_STEPS)
                .map(|i| low + (high - low) * i as f32 / (GAIN_STEPS - 1) as f32)
                .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))
                .unwrap_or(0.0)
        };
        let step = 2.0 * GAIN_RANGE / (GAIN_STEPS - 1) as f32;
        let coarse = best_of(-GAIN_RANGE, GAIN_RANGE);
        best_of(coarse - step, coarse + step)
    }
}

/// The smallest log distance between two palette colours.
fn nearest_pair(palette: &[[f32; 3]]) -> f32 {
    let mut best = f32::INFINITY;
    for (i, a) in palette.iter().enumerate() {
        for b in &palette[i + 1..] {
            let d: f32 = (0..3).map(|c| (a[c] - b[c]).powi(2)).sum::<f32>().sqrt();
            best = best.min(d);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use lego::{Plate, Structure};
    use rayon::prelude::*;
    use twin::{DemoOptions, Demonstration, Renderer, World};
    use vision::patch::Surroundings;

    fn albedo(colour: Colour) -> Vec3 {
        srgb_to_linear_rgb(colour.rgb())
    }

    #[test]
    fn bricks_of_several_colours_give_the_rooms_gain() {
        let room = Vec3::new(1.45, 1.3, 1.1);
        let mut light = RoomLight::default();
        for colour in [Colour::Red, Colour::Yellow, Colour::Blue, Colour::White] {
            light.record(albedo(colour) * room);
        }
        let found = light.gain(albedo(Colour::DarkBluishGrey) * room);
        let off = (found / room).to_array().map(|r| r.ln().abs());
        assert!(off.iter().all(|&d| d < 0.08), "found {found}, room {room}");
    }

    #[test]
    fn one_brick_keeps_the_gain_near_one() {
        let light = RoomLight::default();
        let found = light.gain(albedo(Colour::DarkBluishGrey) * 1.2);
        // The brick is dark bluish grey under a brighter light or something nearby under the
        // first keyframe's: the prior takes the light as it was.
        let read = albedo(Colour::DarkBluishGrey) * 1.2 / found;
        let nearest = Colour::ALL
            .iter()
            .min_by(|a, b| {
                let d = |c: &Colour| {
                    let (x, y) = (log(read), log(albedo(*c)));
                    (0..3).map(|i| (x[i] - y[i]).powi(2)).sum::<f32>()
                };
                d(a).total_cmp(&d(b))
            })
            .copied();
        assert_eq!(nearest, Some(Colour::DarkBluishGrey));
    }

    /// [`GAIN_SD`] is what the `randomized` world's rooms show: the root mean square over 200
    /// of them of the log ratio, per channel, of the plate's colour found at the first keyframe
    /// to its true albedo (the room's light and camera against the twin's nominal light).
    /// Channels a plate lacks (a blue plate's red) say nothing and are left out. Ignored in
    /// the default run (a minute in release: `cargo test --release -p learn -- --ignored`).
    #[test]
    #[ignore]
    fn room_gain_prior_is_the_randomized_worlds() {
        let world = World::named("randomized").expect("a named world");
        let plate = Plate::STANDARD;
        let empty = Structure::new(plate, Vec::new());
        let logs: Vec<f32> = (0..200u64)
            .into_par_iter()
            .flat_map_iter(|seed| {
                let demo = Demonstration::new(
                    &empty,
                    DemoOptions {
                        seed: 9000 + seed,
                        world: world.clone(),
                        ..DemoOptions::new(plate)
                    },
                );
                let calibration = *demo.calibration();
                let twin = vision::patch::render_twin(
                    &empty,
                    &calibration,
                    &Surroundings::default(),
                    &mut Renderer::new(),
                );
                let observed = demo.frame(0).rgbd;
                let camera = vision::patch::register(&observed, &twin, &calibration, plate)
                    .corrected(&calibration);
                let found = Surroundings::seen(&observed, &twin, &camera, plate).plate_albedo;
                let truth = demo.room().plate_albedo;
                (0..3)
                    .filter(move |&c| truth[c] > 0.01)
                    .map(move |c| (found[c] / truth[c]).ln())
            })
            .collect();
        let rms = (logs.iter().map(|v| v * v).sum::<f32>() / logs.len() as f32).sqrt();
        assert!(
            (rms / GAIN_SD - 1.0).abs() < 0.1,
            "measured {rms}, GAIN_SD {GAIN_SD}"
        );
    }
}
