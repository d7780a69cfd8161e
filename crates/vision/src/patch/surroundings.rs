//! What the twin draws around the plan: the baseplate, in the colour the room's shows.
//!
//! The twin's own plate is dark bluish grey; a user's may be green, tan, white or blue. Drawn
//! grey under a room's white plate, every comparison of the twin with the observation disagrees
//! over the whole plate: the verifier sees a difference where none is, and a colour gain
//! measured on the plate darkens every brick read on it. So the twin takes its plate's colour
//! from the recording's first keyframe ([`Surroundings::seen`]): per channel, the median ratio
//! of observed to rendered linear colour over the plate's pixels, times the twin's own albedo.
//!
//! One surface of unknown colour cannot tell its albedo from the light falling on it, so the
//! plate's colour holds the room's light and the camera's gain as they were at the first
//! keyframe, and the twin's light stays nominal: a later keyframe's plate, compared with the
//! twin's, gives how far exposure and white balance moved since, and bricks are read under the
//! first keyframe's light taken as white (the camera's white balance is trusted).

use glam::Vec3;
use lego::{Colour, Plate, Structure};
use rgbd::colour::{srgb_to_linear_rgb, srgb_unit_to_linear};
use rgbd::{Camera, RgbdFrame};
use twin::Scene;

use super::view::PlateView;
use crate::statistics::median;

/// Pixels per stud of the plate-wide views the plate's colour is measured on.
const PIXELS_PER_STUD: usize = 2;
/// A twin pixel this many layers above the plate shows a brick (every brick is a layer tall;
/// the plate's studs reach 0.17), not the plate.
const ON_A_BRICK: f32 = 0.5;
/// An observed pixel shows what the twin draws there when their heights agree within this many
/// layers (a hand or an unplanned brick does not).
const SAME_HEIGHT: f32 = 0.3;
/// A rendered channel darker than this (a deep shadow) gives no ratio worth taking.
const DARKEST_RENDERED: f32 = 0.005;
/// The share of the plate's pixels that must show it for its colour to be measured.
const MIN_SHARE: f32 = 0.1;

/// What the twin draws around the plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surroundings {
    /// The baseplate's linear albedo.
    pub plate_albedo: Vec3,
}

impl Default for Surroundings {
    /// The twin's own: a dark bluish grey plate.
    fn default() -> Surroundings {
        Surroundings {
            plate_albedo: srgb_to_linear_rgb(Colour::DarkBluishGrey.rgb()),
        }
    }
}

impl Surroundings {
    /// The twin's scene of `structure` in these surroundings.
    pub fn scene(&self, structure: &Structure) -> Scene {
        let mut scene = Scene::of_structure(structure);
        if let Some(plate) = &mut scene.baseplate {
            plate.albedo = self.plate_albedo;
        }
        scene
    }

    /// The surroundings `observed` shows through `camera` (registered), judged against `twin`,
    /// the twin's render of the same state in the default surroundings; the default where too
    /// little of the plate is seen.
    pub fn seen(observed: &RgbdFrame, twin: &RgbdFrame, camera: &Camera, plate: Plate) -> Self {
        let default = Surroundings::default();
        let studs = plate.width.max(plate.depth) as usize;
        let view = |frame| PlateView::of(frame, camera, [0, 0], studs, PIXELS_PER_STUD);
        let (seen, drawn) = (view(observed), view(twin));
        let n = seen.size();
        let on_plate = |i: usize| {
            let (x, y) = (i % n, i / n);
            x < plate.width as usize * PIXELS_PER_STUD && y < plate.depth as usize * PIXELS_PER_STUD
        };
        let linear =
            |view: &PlateView, c: usize, i: usize| srgb_unit_to_linear(view.colour[c * n * n + i]);
        let mut ratios: [Vec<f32>; 3] = Default::default();
        for i in (0..n * n).filter(|&i| on_plate(i)) {
            let (Some(o), Some(t)) = (seen.top[i], drawn.top[i]) else {
                continue;
            };
            if t > ON_A_BRICK || (o - t).abs() > SAME_HEIGHT {
                continue;
            }
            let rendered = [0, 1, 2].map(|c| linear(&drawn, c, i));
            if rendered.iter().any(|&v| v < DARKEST_RENDERED) {
                continue;
            }
            for (c, ratio) in ratios.iter_mut().enumerate() {
                ratio.push(linear(&seen, c, i) / rendered[c]);
            }
        }
        let plate_pixels = (plate.width * plate.depth) as usize * PIXELS_PER_STUD.pow(2);
        if (ratios[0].len() as f32) < MIN_SHARE * plate_pixels as f32 {
            return default;
        }
        let gain = ratios.map(|mut r| median(&mut r).unwrap_or(1.0));
        Surroundings {
            plate_albedo: (default.plate_albedo * Vec3::from_array(gain))
                .clamp(Vec3::splat(0.002), Vec3::ONE),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::patch::render_twin;
    use twin::world::{PlateLook, Rgb};
    use twin::{DemoOptions, Demonstration, Renderer, World};

    /// The plate colour measured on the first frame of a demonstration in a world whose plate
    /// is `hex`, under its default light.
    fn measured(hex: u32, seed: u64) -> Vec3 {
        let plate = Plate::STANDARD;
        let world = World {
            plate: PlateLook {
                colours: vec![Rgb::hex(hex)],
            },
            ..World::default()
        };
        let empty = Structure::new(plate, Vec::new());
        let demo = Demonstration::new(
            &empty,
            DemoOptions {
                seed,
                world,
                ..DemoOptions::new(plate)
            },
        );
        let calibration = *demo.calibration();
        let twin = render_twin(
            &empty,
            &calibration,
            &Surroundings::default(),
            &mut Renderer::new(),
        );
        let observed = demo.frame(0).rgbd;
        let camera = crate::patch::register(&observed, &twin, &calibration, plate, None)
            .corrected(&calibration);
        Surroundings::seen(&observed, &twin, &camera, plate).plate_albedo
    }

    #[test]
    fn the_plate_takes_the_colour_the_room_shows() {
        for (hex, seed) in [(0xF4F4F4, 1), (0x0055BF, 2), (0x6C6E68, 3)] {
            let truth = srgb_to_linear_rgb(Rgb::hex(hex).0);
            let found = measured(hex, seed);
            // The default world's light and exposure are near the twin's nominal ones.
            let dark = Vec3::splat(0.02);
            let off = ((found + dark) / (truth + dark))
                .to_array()
                .map(|r| r.ln().abs());
            assert!(
                off.iter().all(|&d| d < 0.15),
                "plate #{hex:06X}: found {found}, truth {truth}"
            );
        }
    }
}
