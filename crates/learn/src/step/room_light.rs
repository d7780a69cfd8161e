//! The room's light against the twin's, from the plate and the bricks read so far.
//!
//! A brick's top gives its albedo times the room's gain (light and camera) relative to the
//! first keyframe's, which the twin's plate was taken from ([`vision::patch::Surroundings`]).
//! One surface cannot tell its colour from the light on it: a dark grey brick under a bright
//! lamp reads as a light grey one under a dim lamp. But every brick is one of the palette's
//! colours and the plate one of the colours baseplates come in, so the gain that puts them
//! nearest to those colours is the room's ([`super::palette_fit`]). The last [`EVIDENCE`]
//! bricks read are the evidence, so a step costs the same in any plan.
//!
//! Glossy tops under the key light's mirror image read paler than their colour: the lamp's
//! highlight ([`super::highlight`]) is searched for where the bricks come nearest to palette
//! colours with it taken out, and kept only when it lowers the cost by more than its
//! parameters' worth (the Bayesian information criterion over the bricks' three channels
//! each: a highlight of four parameters is not bought with one brick's misreading), and only
//! once two bricks are read (one alone cannot tell its colour from a highlight).

use glam::Vec3;
use lego::Colour;

use super::highlight::{Highlight, TopGeometry};
use super::palette_fit::{DARK, Fit, READ_SD, least};

/// The bricks read last that the gain is fitted to: three numbers need few, and a step's cost
/// stays the same however big the plan grows.
const EVIDENCE: usize = 64;
/// The highlight's parameters: the lamp's direction (two), the lobe's sharpness and strength.
const HIGHLIGHT_PARAMETERS: usize = 4;
/// Rounds of searching the highlight under the gain, then fitting the gain without it.
const HIGHLIGHT_ROUNDS: usize = 2;

/// A brick's top as read: its albedo under the first keyframe's light and where it lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopReading {
    /// The linear albedo read, under the first keyframe's light.
    pub albedo: Vec3,
    /// Where the top lies for the lamp's highlight.
    pub geometry: TopGeometry,
}

/// The bricks' tops read so far, for the room's light.
#[derive(Debug, Clone, Default)]
pub struct RoomLight {
    readings: Vec<TopReading>,
    /// The plate's linear albedo as the first keyframe shows it, once seen.
    plate: Option<Vec3>,
}

impl RoomLight {
    /// Takes the plate's colour as the first keyframe shows it into the evidence.
    pub fn set_plate(&mut self, albedo: Vec3) {
        self.plate = Some(albedo);
    }

    /// Remembers a brick's top as read.
    pub fn record(&mut self, reading: TopReading) {
        self.readings.push(reading);
    }

    /// The palette colour of a brick whose top reads `reading`, under the room's light and
    /// highlight as the bricks read so far and this one show them.
    pub fn colour(&self, reading: &TopReading) -> Colour {
        let recent = self.readings.len().saturating_sub(EVIDENCE - 1);
        let readings: Vec<TopReading> = self.readings[recent..]
            .iter()
            .chain(std::iter::once(reading))
            .copied()
            .collect();
        let (fit, gain) = solve(&readings, self.plate);
        let last = fit.albedos.last().expect("the reading itself");
        Colour::ALL[fit.nearest(last, gain).0]
    }

    /// The palette colour nearest to `albedo` under the first keyframe's light, the room's
    /// light not fitted (what the fit buys, in an ablation).
    pub fn unfitted_colour(albedo: Vec3) -> Colour {
        let fit = Fit::new(Vec::new());
        Colour::ALL[fit.nearest(&albedo.to_array(), [0.0; 3]).0]
    }
}

/// The fit of the room's gain to `readings` (their albedos with the highlight taken out, where
/// one pays for itself) and that gain. The highlight is searched under the gain the matte fit
/// gives, each taking its colours anew: a lamp whose lobe covers the plate pales every brick,
/// and the matte fit alone takes the paler colours. The plate, `plate` where seen, is matte.
fn solve(readings: &[TopReading], plate: Option<Vec3>) -> (Fit, [f32; 3]) {
    let matte = Fit::new(readings.iter().map(|r| r.albedo.to_array()).collect()).with_plate(plate);
    let gain = matte.best();
    let matte_cost = matte.cost(gain);
    if readings.len() < 2 {
        return (matte, gain);
    }
    let observations = 3.0 * readings.len() as f32;
    let penalty = HIGHLIGHT_PARAMETERS as f32 * observations.ln() * READ_SD * READ_SD;
    let mut best = (matte_cost, matte, gain);
    let mut under = gain;
    for _ in 0..HIGHLIGHT_ROUNDS {
        let scale = Vec3::from_array(under.map(f32::exp));
        let without = |lamp: Highlight| {
            readings.iter().map(move |r| {
                (r.albedo - scale * lamp.on(&r.geometry))
                    .max(Vec3::splat(DARK / 10.0))
                    .to_array()
            })
        };
        let cost = |lamp: &Highlight| best.1.data_cost(without(*lamp), under);
        let Some((coarse, _)) = least(Highlight::searched(), cost) else {
            break;
        };
        let lamp = least(coarse.around().chain([coarse]), cost).map_or(coarse, |(l, _)| l);
        let lit = Fit::new(without(lamp).collect()).with_plate(plate);
        under = lit.best();
        let cost = lit.cost(under) + penalty;
        if cost < best.0 {
            best = (cost, lit, under);
        }
    }
    (best.1, best.2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rgbd::colour::srgb_to_linear_rgb;

    fn albedo(colour: Colour) -> Vec3 {
        srgb_to_linear_rgb(colour.rgb())
    }

    /// A top at plate position `(x, y)` (metres) reading `albedo`, seen by a camera above the
    /// plate's near edge.
    fn reading(albedo: Vec3, x: f32, y: f32) -> TopReading {
        let camera = Vec3::new(0.19, -0.35, 0.55);
        TopReading {
            albedo,
            geometry: TopGeometry {
                view: (camera - Vec3::new(x, y, 0.01)).normalize(),
                irradiance: 0.8,
            },
        }
    }

    /// The colours of a plan of 16 bricks.
    const COLOURS: [Colour; 16] = [
        Colour::Red,
        Colour::Yellow,
        Colour::Blue,
        Colour::White,
        Colour::Black,
        Colour::Green,
        Colour::DarkBluishGrey,
        Colour::LightBluishGrey,
        Colour::Orange,
        Colour::Pink,
        Colour::MediumLime,
        Colour::Red,
        Colour::Blue,
        Colour::Black,
        Colour::White,
        Colour::Yellow,
    ];

    #[test]
    fn bricks_of_several_colours_give_the_rooms_gain() {
        let room = Vec3::new(1.45, 1.3, 1.1);
        let readings: Vec<TopReading> = [
            Colour::Red,
            Colour::Yellow,
            Colour::Blue,
            Colour::White,
            Colour::DarkBluishGrey,
        ]
        .iter()
        .enumerate()
        .map(|(i, &c)| reading(albedo(c) * room, 0.05 * i as f32, 0.1))
        .collect();
        let found = Vec3::from_array(solve(&readings, None).1).exp();
        let off = (found / room).to_array().map(|r| r.ln().abs());
        assert!(off.iter().all(|&d| d < 0.08), "found {found}, room {room}");
    }

    #[test]
    fn one_brick_keeps_the_gain_near_one() {
        // The brick is dark bluish grey under a brighter light or something nearby under the
        // first keyframe's: the prior takes the light as it was.
        let read =
            RoomLight::default().colour(&reading(albedo(Colour::DarkBluishGrey) * 1.2, 0.2, 0.2));
        assert_eq!(read, Colour::DarkBluishGrey);
    }

    /// Each of [`COLOURS`] placed in turn over the plate under `room`'s gain and `highlight`,
    /// read as the pipeline does: the colours found.
    fn read_in_turn(room: Vec3, highlight: &Highlight) -> Vec<Colour> {
        let mut light = RoomLight::default();
        seen_tops(room, highlight)
            .into_iter()
            .map(|top| {
                let found = light.colour(&top);
                light.record(top);
                found
            })
            .collect()
    }

    /// The tops of [`COLOURS`] on a 4 x 4 grid over the plate as `room`'s gain and
    /// `highlight` show them.
    fn seen_tops(room: Vec3, highlight: &Highlight) -> Vec<TopReading> {
        COLOURS
            .iter()
            .enumerate()
            .map(|(i, &colour)| {
                let (x, y) = (0.05 + 0.09 * (i % 4) as f32, 0.05 + 0.09 * (i / 4) as f32);
                let geometry = reading(Vec3::ZERO, x, y).geometry;
                let seen = (albedo(colour) + Vec3::splat(highlight.on(&geometry))) * room;
                reading(seen, x, y)
            })
            .collect()
    }

    #[test]
    fn matte_bricks_are_read_without_a_highlight() {
        let found = read_in_turn(
            Vec3::new(1.3, 1.1, 0.8),
            &Highlight::of_lamp(Vec3::Z, 1.0, 0.0),
        );
        assert_eq!(found, COLOURS);
    }

    #[test]
    fn a_lamps_highlight_is_taken_out_once_the_bricks_show_it() {
        // The lamp's mirror image falls on the middle of the plate: tops there read paler.
        let room = Vec3::new(1.2, 1.0, 0.9);
        let lamp = Highlight::of_lamp(Vec3::new(0.0, 0.6, 0.8), 128.0, 0.3);
        let found = read_in_turn(room, &lamp);
        // Twice as many bricks as the highlight has parameters show it.
        let shown = 2 * HIGHLIGHT_PARAMETERS;
        assert_eq!(found[shown..], COLOURS[shown..], "{found:?}");
        // The same tops fitted as matte: the gain alone cannot take the highlight out.
        let matte = Fit::new(
            seen_tops(room, &lamp)
                .iter()
                .map(|r| r.albedo.to_array())
                .collect(),
        );
        let gain = matte.best();
        let matte_wrong = matte
            .albedos
            .iter()
            .zip(COLOURS)
            .skip(shown)
            .filter(|(a, c)| Colour::ALL[matte.nearest(a, gain).0] != *c)
            .count();
        assert!(matte_wrong >= 3, "matte misreads {matte_wrong}");
    }
}
