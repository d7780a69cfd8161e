//! The room's colour gain that puts read albedos nearest to palette colours.
//!
//! Per channel in log space, as light scales colours:
//!
//! cost(g) = Σᵢ min(d²(aᵢ e⁻ᵍ, palette), cap) + min(d²(p e⁻ᵍ, plates), cap) + σₙ² gᵀ M⁻¹ g
//!
//! where d is a reading's log distance to its nearest palette colour, capped (a brick misread
//! beside a shadow or a hand should not pull the light); p, where known, is the baseplate's
//! colour as the first keyframe shows it, against the colours LEGO baseplates come in; and the
//! prior, of the rooms' measured second moment M ([`GAIN_SECOND_MOMENT`]) and the readings'
//! spread σₙ ([`READ_SD`]), keeps the gain near one when the readings cannot tell (one brick,
//! or bricks of one grey) and lets it move most where rooms' light does. The minimum is found
//! by alternating: each reading takes its nearest palette colour under the gain, then each
//! channel's gain is the best for those colours (a 1-D search), from several starting
//! brightnesses.

use glam::{Mat3, Vec3};
use lego::{BASEPLATE_RGB, Colour};
use rgbd::colour::srgb_to_linear_rgb;

/// Added to linear values before taking logs: a channel a colour lacks (yellow's blue) is then
/// compared in absolute terms, not as a ratio of two noisy near-zeros.
pub(super) const DARK: f32 = 0.02;
/// The second moment of the room's log gain (red, green, blue) at the first keyframe against
/// the twin's nominal light, over the rooms of the `randomized` world whose plate shows every
/// channel (`room_gain_prior_is_the_randomized_worlds` measures it): the prior's covariance.
/// Light varies along the temperature's red–blue axis most, green least.
pub(super) const GAIN_SECOND_MOMENT: [[f32; 3]; 3] = [
    [0.090, 0.016, -0.060],
    [0.016, 0.037, 0.061],
    [-0.060, 0.061, 0.226],
];
/// The spread of a read brick's log albedo about its palette colour (its moulding's shade,
/// the sensor's noise, what the gain estimate leaves).
pub(super) const READ_SD: f32 = 0.1;
/// The log gains searched per channel.
const GAIN_RANGE: f32 = 1.8;
/// Steps of the 1-D search's coarse pass over that range, and of its fine pass over one coarse
/// step either side of the best (under a hundredth of a log unit).
const GAIN_STEPS: usize = 25;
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

/// The baseplates' colours in log space, with [`DARK`] added.
fn plate_logs() -> Vec<[f32; 3]> {
    BASEPLATE_RGB
        .iter()
        .map(|&rgb| log(srgb_to_linear_rgb(rgb)))
        .collect()
}

/// `v` in log space, with [`DARK`] added.
fn log(v: Vec3) -> [f32; 3] {
    (v + Vec3::splat(DARK)).to_array().map(f32::ln)
}

/// The item of `items` of least `cost` and that cost, each item's cost evaluated once; of
/// items as cheap, the first.
pub(super) fn least<T>(
    items: impl Iterator<Item = T>,
    cost: impl Fn(&T) -> f32,
) -> Option<(T, f32)> {
    items
        .map(|item| {
            let c = cost(&item);
            (item, c)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The cost of gains for a set of albedos read off bricks, and the plate's where known.
pub(super) struct Fit {
    /// The bricks' linear albedos under the first keyframe's light.
    pub(super) albedos: Vec<[f32; 3]>,
    plate: Option<[f32; 3]>,
    palette: Vec<[f32; 3]>,
    plates: Vec<[f32; 3]>,
    cap: f32,
    /// The prior's weight per squared log gain: [`READ_SD`]² over [`GAIN_SECOND_MOMENT`].
    prior: Mat3,
}

impl Fit {
    /// The fit of bricks read as `albedos`.
    pub(super) fn new(albedos: Vec<[f32; 3]>) -> Fit {
        let palette = palette_logs();
        Fit {
            albedos,
            plate: None,
            cap: nearest_pair(&palette).powi(2) / 4.0,
            palette,
            plates: plate_logs(),
            prior: gain_prior(),
        }
    }

    /// The same fit with the plate read as `plate` (linear, under the first keyframe's light).
    pub(super) fn with_plate(self, plate: Option<Vec3>) -> Fit {
        Fit {
            plate: plate.map(|p| p.to_array()),
            ..self
        }
    }

    /// The log gain of least cost over the alternations from each of [`STARTS`].
    pub(super) fn best(&self) -> [f32; 3] {
        least(STARTS.iter().map(|&b| self.settle([b; 3])), |g| {
            self.cost(*g)
        })
        .map_or([0.0; 3], |(g, _)| g)
    }

    /// Channel value `a` under log gain `g`, in log space.
    fn channel(a: f32, g: f32) -> f32 {
        (a * (-g).exp() + DARK).ln()
    }

    /// The palette colour (index into [`Colour::ALL`]) nearest to `a` under `g`, and its
    /// squared log distance.
    pub(super) fn nearest(&self, a: &[f32; 3], g: [f32; 3]) -> (usize, f32) {
        Self::nearest_of(&self.palette, a, g)
    }

    /// The colour of `colours` nearest to `a` under `g`, and its squared log distance.
    fn nearest_of(colours: &[[f32; 3]], a: &[f32; 3], g: [f32; 3]) -> (usize, f32) {
        let seen: [f32; 3] = std::array::from_fn(|c| Self::channel(a[c], g[c]));
        let distance = |p: &[f32; 3]| (0..3).map(|c| (seen[c] - p[c]).powi(2)).sum::<f32>();
        least(0..colours.len(), |&i| distance(&colours[i])).unwrap_or((0, f32::INFINITY))
    }

    /// The total cost of gain `g`.
    pub(super) fn cost(&self, g: [f32; 3]) -> f32 {
        let plate = self.plate.map_or(0.0, |p| {
            Self::nearest_of(&self.plates, &p, g).1.min(self.cap)
        });
        self.data_cost(self.albedos.iter().copied(), g) + plate + self.prior_cost(g)
    }

    /// The prior's cost of log gain `g`.
    fn prior_cost(&self, g: [f32; 3]) -> f32 {
        let g = Vec3::from_array(g);
        g.dot(self.prior * g)
    }

    /// The capped distances of `albedos` under gain `g` to their nearest palette colours.
    pub(super) fn data_cost(&self, albedos: impl Iterator<Item = [f32; 3]>, g: [f32; 3]) -> f32 {
        albedos.map(|a| self.nearest(&a, g).1.min(self.cap)).sum()
    }

    /// The alternation from `start` until the colours stop changing.
    fn settle(&self, start: [f32; 3]) -> [f32; 3] {
        let mut g = start;
        let mut colours: Option<(Vec<usize>, Option<usize>)> = None;
        for _ in 0..ROUNDS {
            let bricks: Vec<usize> = self.albedos.iter().map(|a| self.nearest(a, g).0).collect();
            let plate = self.plate.map(|p| Self::nearest_of(&self.plates, &p, g).0);
            let now = Some((bricks, plate));
            if now == colours {
                break;
            }
            colours = now;
            let (bricks, plate) = colours.as_ref().expect("just set");
            for c in 0..3 {
                g[c] = self.channel_gain(c, g, bricks, *plate);
            }
        }
        g
    }

    /// The best log gain of channel `c`, the others as in `g`, for the albedos taken as
    /// `colours` and the plate as `plate`.
    fn channel_gain(&self, c: usize, g: [f32; 3], colours: &[usize], plate: Option<usize>) -> f32 {
        let with = |v: f32| {
            let mut g = g;
            g[c] = v;
            self.prior_cost(g)
        };
        let off = |a: f32, g: f32, to: f32| (Self::channel(a, g) - to).powi(2).min(self.cap);
        let cost = |g: &f32| -> f32 {
            let data: f32 = self
                .albedos
                .iter()
                .zip(colours)
                .map(|(a, &k)| off(a[c], *g, self.palette[k][c]))
                .sum();
            let plate = self
                .plate
                .zip(plate)
                .map_or(0.0, |(p, k)| off(p[c], *g, self.plates[k][c]));
            data + plate + with(*g)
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

/// The prior's weight per squared log gain: [`READ_SD`]² times the inverse of
/// [`GAIN_SECOND_MOMENT`].
fn gain_prior() -> Mat3 {
    let m = GAIN_SECOND_MOMENT;
    let moment = Mat3::from_cols_array_2d(&m);
    moment.inverse() * (READ_SD * READ_SD)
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

    /// [`GAIN_SECOND_MOMENT`] is what the `randomized` world's rooms show: over 200 of them,
    /// the second moment of the log ratio per channel of the plate's colour found at the first
    /// keyframe to its true albedo (the room's light and camera against the twin's nominal
    /// light). Rooms whose plate lacks a channel (a blue plate's red) say nothing of it and are
    /// left out. Ignored in the default run (half a minute in release: `cargo test --release
    /// -p learn -- --ignored`).
    #[test]
    #[ignore]
    fn room_gain_prior_is_the_randomized_worlds() {
        let world = World::named("randomized").expect("a named world");
        let plate = Plate::STANDARD;
        let empty = Structure::new(plate, Vec::new());
        let rooms: Vec<[f32; 3]> = (0..200u64)
            .into_par_iter()
            .filter_map(|seed| {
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
                (truth.min_element() > 0.01)
                    .then(|| std::array::from_fn(|c| (found[c] / truth[c]).ln()))
            })
            .collect();
        let mut m = [[0.0f32; 3]; 3];
        for g in &rooms {
            for (i, row) in m.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate() {
                    *v += g[i] * g[j] / rooms.len() as f32;
                }
            }
        }
        for (i, row) in GAIN_SECOND_MOMENT.iter().enumerate() {
            for (j, &stated) in row.iter().enumerate() {
                assert!(
                    (m[i][j] - stated).abs() < 0.005,
                    "measured {m:?} over {} rooms",
                    rooms.len()
                );
            }
        }
    }
}
