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
const DARK: f32 = 0.02;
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
fn log(v: Vec3) -> [f32; 3] {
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

    /// The palette colour of a brick whose albedo under the first keyframe's light is
    /// `albedo`, under the room's light as the bricks read so far and this one show it.
    pub fn colour(&self, albedo: Vec3) -> Colour {
        let fit = self.fit(albedo);
        Colour::ALL[fit.nearest(&albedo.to_array(), fit.best()).0]
    }

    /// The palette colour nearest to `albedo` under the first keyframe's light, the room's
    /// light not fitted (what the fit buys, in an ablation).
    pub fn unfitted_colour(albedo: Vec3) -> Colour {
        let fit = Fit::new(Vec::new());
        Colour::ALL[fit.nearest(&albedo.to_array(), [0.0; 3]).0]
    }

    /// The fit over the last [`EVIDENCE`] bricks, the last of them `also`.
    fn fit(&self, also: Vec3) -> Fit {
        let recent = self.albedos.len().saturating_sub(EVIDENCE - 1);
        let albedos = self.albedos[recent..]
            .iter()
            .chain(std::iter::once(&also))
            .map(|a| a.to_array())
            .collect();
        Fit::new(albedos)
    }
}

/// The item of `items` of least `cost` and that cost, each item's cost evaluated once; of
/// items as cheap, the first.
fn least<T>(items: impl Iterator<Item = T>, cost: impl Fn(&T) -> f32) -> Option<(T, f32)> {
    items
        .map(|item| {
            let c = cost(&item);
            (item, c)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The cost of gains for a set of albedos.
struct Fit {
    albedos: Vec<[f32; 3]>,
    palette: Vec<[f32; 3]>,
    cap: f32,
    prior: f32,
}

impl Fit {
    fn new(albedos: Vec<[f32; 3]>) -> Fit {
        let palette = palette_logs();
        Fit {
            albedos,
            cap: nearest_pair(&palette).powi(2) / 4.0,
            palette,
            prior: (READ_SD / GAIN_SD).powi(2),
        }
    }

    /// The log gain of least cost over the alternations from each of [`STARTS`].
    fn best(&self) -> [f32; 3] {
        least(STARTS.iter().map(|&b| self.settle([b; 3])), |g| {
            self.cost(*g)
        })
        .map_or([0.0; 3], |(g, _)| g)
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

    /// The palette colour nearest to `a` under `g`, and its squared log distance.
    fn nearest(&self, a: &[f32; 3], g: [f32; 3]) -> (usize, f32) {
        least(0..self.palette.len(), |&i| {
            Self::distance(a, g, &self.palette[i])
        })
        .unwrap_or((0, f32::INFINITY))
    }

    /// The total cost of gain `g`.
    fn cost(&self, g: [f32; 3]) -> f32 {
        let data: f32 = self
            .albedos
            .iter()
            .map(|a| self.nearest(a, g).1.min(self.cap))
            .sum();
        data + self.prior * g.iter().map(|v| v * v).sum::<f32>()
    }

    /// The alternation from `start` until the colours stop changing.
    fn settle(&self, start: [f32; 3]) -> [f32; 3] {
        let mut g = start;
        let mut colours: Vec<usize> = Vec::new();
        for _ in 0..ROUNDS {
            let now: Vec<usize> = self.albedos.iter().map(|a| self.nearest(a, g).0).collect();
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
        let cost = |g: &f32| -> f32 {
            let data: f32 = self
                .albedos
                .iter()
                .zip(colours)
                .map(|(a, &k)| {
                    (Self::channel(a[c], *g) - self.palette[k][c])
                        .powi(2)
                        .min(self.cap)
                })
                .sum();
            data + self.prior * g * g
        };
        let best_of = |low: f32, high: f32| {
            let grid =
                (0..GAIN_STEPS).map(|i| low + (high - low) * i as f32 / (GAIN_STEPS - 1) as f32);
            least(grid, cost).map_or(0.0, |(g, _)| g)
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
        let found = Vec3::from_array(light.fit(albedo(Colour::DarkBluishGrey) * room).best()).exp();
        let off = (found / room).to_array().map(|r| r.ln().abs());
        assert!(off.iter().all(|&d| d < 0.08), "found {found}, room {room}");
    }

    #[test]
    fn one_brick_keeps_the_gain_near_one() {
        // The brick is dark bluish grey under a brighter light or something nearby under the
        // first keyframe's: the prior takes the light as it was.
        let read = RoomLight::default().colour(albedo(Colour::DarkBluishGrey) * 1.2);
        assert_eq!(read, Colour::DarkBluishGrey);
    }

    #[test]
    fn unfitted_the_colour_is_the_nearest_under_the_first_keyframes_light() {
        // Every palette colour reads as itself at the first keyframe's light; a brighter room
        // is not taken out without the fit (the ablation shows what the fit buys).
        for colour in Colour::ALL {
            assert_eq!(RoomLight::unfitted_colour(albedo(colour)), colour);
        }
        assert_ne!(
            RoomLight::unfitted_colour(albedo(Colour::DarkBluishGrey) * 2.5),
            Colour::DarkBluishGrey
        );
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
                let camera = vision::patch::register(&observed, &twin, &calibration, plate, None)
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
