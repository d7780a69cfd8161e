//! The colour of the brick a step placed, read off its top in the observation against the
//! twin's render of it.
//!
//! The verifier network tells near colours apart poorly (yellow from medium lime, light from
//! dark bluish grey), while the twin knows how its light falls: it shades Lambertian surfaces, so a
//! pixel's linear colour is the surface's albedo times the irradiance there, and under the
//! twin's nominal (white) light the render of the brick gives that irradiance pixel by pixel,
//! shadows included. The room differs from the twin by the light's intensity, ambient and tint
//! and by the camera's exposure and white balance: a gain per channel, the median ratio of
//! observed to rendered colour over the plate's pixels around the brick where the plan so far
//! and the observation agree, takes them out (the plate, not the bricks' tops, which may carry a
//! highlight the twin does not draw). The twin draws the plate in the colour the recording's
//! first keyframe shows ([`vision::patch::Surroundings`]), so the gain is how far the light and
//! the camera moved since then. Each pixel of the brick's top then estimates its albedo under
//! the first keyframe's light (pixels of the image, not of a plate view:
//! [`super::top_pixels`]); the per-channel median over them is the brick's. Over that albedo,
//! the room's light and the lamp's highlight as the plate and the bricks read so far show them
//! ([`super::room_light`]) leave the palette colour nearest in log space (ratios, as light
//! scales colours). The brick a step takes gets that colour ([`recoloured`]).

use glam::Vec3;
use lego::catalogue::BRICK_HEIGHT;
use lego::{Brick, Colour};
use rgbd::colour::{LUMA, srgb_to_linear_rgb};
use vision::statistics;

use super::context::StepContext;
use super::highlight::TopGeometry;
use super::room_light::{RoomLight, TopReading};
use super::top_pixels::{self, Place, Sight};
use super::verify::{Observed, Scored, TwinVerifier, scored};
use crate::learned::CandidateRecord;

/// Pixels of the brick's top, both seen and away from its edges, below which the observation
/// says nothing of the colour (the top is hidden, or a dark brick lost its depth there).
const MIN_TOP_PIXELS: usize = 6;
/// Pixels agreeing between the twin and the observation below which no gain is estimated
/// (taken as one).
const MIN_REFERENCE_PIXELS: usize = 32;
/// A pixel's twin and observed heights agree within this many layers, for the gain.
const SAME_HEIGHT: f32 = 0.3;
/// The twin's pixels below this height (layers) show the plate: the gain is read there, as
/// bricks' tops may carry a highlight the twin does not draw.
const PLATE_LEVEL: f32 = 0.3;
/// A pixel shows the brick's top in the twin's render when its height is within these layers
/// of the top (its studs read up to 0.17 over it) ...
const TWIN_TOP: [f32; 2] = [-0.25, 0.5];
/// ... and in the observation within these (each brick reads with its own depth offset of up
/// to 0.4 layers, on what the calibration's error leaves; see [`super::rise`]).
const OBSERVED_TOP: [f32; 2] = [-0.6, 0.8];

/// The palette colour of `brick`'s top as `observed` shows it, judged against `twin`, the
/// twin's render of the same window with `brick` placed (in whatever colour), seen from
/// `camera_at` (plate frame, metres), under the room's `light` as the bricks read so far show
/// it; and the top as read. `None` when too little of its top is seen.
pub fn read(
    observed: &Sight,
    twin: &Sight,
    brick: &Brick,
    camera_at: Vec3,
    light: &RoomLight,
) -> Option<(Colour, TopReading)> {
    let (albedo, irradiance) = albedo_seen(observed, twin, brick)?;
    let [x, y, z] = brick.centre_m().map(|v| v as f32);
    let top = Vec3::new(x, y, z + BRICK_HEIGHT as f32 / 2.0);
    let reading = TopReading {
        albedo,
        geometry: TopGeometry {
            view: (camera_at - top).normalize_or_zero(),
            irradiance,
        },
    };
    Some((light.colour(&reading), reading))
}

/// The linear albedo `observed` shows over `brick`'s top (median per channel), the gain since
/// the first keyframe taken out, and the light falling there in the twin's render (median);
/// `None` with fewer than [`MIN_TOP_PIXELS`] top pixels.
fn albedo_seen(observed: &Sight, twin: &Sight, brick: &Brick) -> Option<(Vec3, f32)> {
    let top = brick.z as f32;
    let within = |h: f32, [below, above]: [f32; 2]| h > top + below && h < top + above;
    let mut reference = Vec::new();
    let mut samples = Vec::new();
    let mut irradiances = Vec::new();
    let brick_luma = srgb_to_linear_rgb(brick.colour.rgb()).dot(LUMA);
    for (place, pair) in top_pixels::paired(observed, twin, brick) {
        let (o, t) = (pair.seen, pair.rendered);
        match place {
            Place::OnTop => {
                if within(pair.rendered_height, TWIN_TOP) && within(pair.seen_height, OBSERVED_TOP)
                {
                    // Irradiance under the twin's white light: the render's light over the
                    // albedo's.
                    let irradiance = t.dot(LUMA) / brick_luma.max(1e-4);
                    if irradiance > 0.05 {
                        samples.push(o / irradiance);
                        irradiances.push(irradiance);
                    }
                }
            }
            Place::Around => {
                if pair.rendered_height < PLATE_LEVEL
                    && (pair.seen_height - pair.rendered_height).abs() < SAME_HEIGHT
                    && t.min_element() > 0.005
                {
                    reference.push(o / t);
                }
            }
        }
    }
    if samples.len() < MIN_TOP_PIXELS {
        return None;
    }
    let gain = if reference.len() < MIN_REFERENCE_PIXELS {
        Vec3::ONE
    } else {
        median(&mut reference)
    };
    let irradiance = statistics::median(&mut irradiances)?;
    Some((median(&mut samples) / gain, irradiance))
}

/// The per-channel median of `values`.
fn median(values: &mut [Vec3]) -> Vec3 {
    let middle = values.len() / 2;
    Vec3::from_array([0, 1, 2].map(|c| {
        values.select_nth_unstable_by(middle, |a, b| a[c].total_cmp(&b[c]));
        values[middle][c]
    }))
}

/// The palette colour of `brick`'s top as `observed` shows it against `twin` ([`read`]), seen
/// from `camera_at`: under the room's `light` as the bricks read so far show it, the top then
/// recorded among them, or with `room_light` off under the first keyframe's light. `None` when
/// too little of its top is seen.
pub(crate) fn top_colour(
    (observed, twin): (&Sight, &Sight),
    brick: &Brick,
    camera_at: Vec3,
    light: &mut RoomLight,
    room_light: bool,
) -> Option<Colour> {
    if !room_light {
        return Some(RoomLight::unfitted_colour(
            albedo_seen(observed, twin, brick)?.0,
        ));
    }
    let (colour, reading) = read(observed, twin, brick, camera_at, light)?;
    light.record(reading);
    Some(colour)
}

/// The candidate `chosen` in the colour its top shows ([`read`]) and that one's
/// verification score, when that colour is another: among `candidates` (scored now if it was
/// not verified), or added to them.
pub(crate) fn recoloured(
    verifier: &mut TwinVerifier,
    candidates: &mut Vec<CandidateRecord>,
    chosen: usize,
    context: &StepContext,
    (observed, seen): (&Observed, &Sight),
) -> Option<Scored> {
    let taken = &candidates[chosen];
    let (frame, crop) = verifier.crop(context.plan, &taken.brick, observed.origin());
    let twin_camera = *verifier.camera();
    let twin = Sight {
        frame: &frame,
        crop,
        camera: &twin_camera,
    };
    let camera_at = twin_camera.pose.translation.as_vec3();
    let colour = top_colour(
        (seen, &twin),
        &taken.brick,
        camera_at,
        verifier.light_mut(),
        context.options.rules.room_light,
    )?;
    if colour == taken.brick.colour {
        return None;
    }
    let brick = Brick {
        colour,
        ..taken.brick.clone()
    };
    Some(scored(
        verifier, candidates, brick, chosen, context, observed,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use lego::{BrickKind, Orientation, Plate, Structure};
    use twin::world::{PlateLook, Rgb};
    use twin::{DemoOptions, Demonstration, Renderer, World};
    use vision::patch::{Surroundings, render_twin, twin_crop};

    /// Four bricks on the plate, each in a colour the verifier confuses with the one beside it
    /// in the palette.
    fn plan() -> Structure {
        let brick = |kind, colour, x, y| Brick::new(kind, colour, x, y, 1, Orientation::AlongY);
        Structure::new(
            Plate::STANDARD,
            vec![
                brick(BrickKind::B2x4, Colour::LightBluishGrey, 20, 20),
                brick(BrickKind::B2x2, Colour::Yellow, 24, 20),
                brick(BrickKind::B1x4, Colour::MediumLime, 20, 25),
                brick(BrickKind::B2x2, Colour::DarkBluishGrey, 24, 25),
            ],
        )
    }

    /// The colour confused with `colour`.
    fn confused(colour: Colour) -> Colour {
        match colour {
            Colour::LightBluishGrey => Colour::DarkBluishGrey,
            Colour::DarkBluishGrey => Colour::LightBluishGrey,
            Colour::Yellow => Colour::MediumLime,
            _ => Colour::Yellow,
        }
    }

    #[test]
    fn a_top_reads_its_own_colour_under_the_rooms_light_not_the_twins_near_one() {
        reads_every_colour(&World::default(), 1..=3);
    }

    #[test]
    fn a_top_reads_its_own_colour_under_a_rooms_lamps_from_warm_to_daylight() {
        // 2,700 to 6,500 K, the white balance 10 % off, 0.7 to 1.4 times the twin's light.
        let world = World {
            light: World::named("randomized").and_then(|w| w.light),
            ..World::default()
        };
        reads_every_colour(&world, 1..=8);
    }

    #[test]
    fn a_top_reads_its_own_colour_on_a_plate_of_another_colour_than_the_twins() {
        for plate in [0xF4F4F4, 0x0055BF] {
            let world = World {
                plate: PlateLook {
                    colours: vec![Rgb::hex(plate)],
                },
                ..World::default()
            };
            reads_every_colour(&world, 1..=2);
        }
    }

    /// Every brick of [`plan`] demonstrated in `world` with each of `seeds` reads its own
    /// colour, though the twin shows it in the one [`confused`] with it, the room's light
    /// read from the bricks before it as the pipeline does.
    fn reads_every_colour(world: &World, seeds: std::ops::RangeInclusive<u64>) {
        let plan = plan();
        let mut renderer = Renderer::new();
        for seed in seeds {
            // Each demonstration has its own light, exposure, white balance and calibration
            // error; the pipeline's registration against the twin takes out the last.
            let demo = Demonstration::new(
                &plan,
                DemoOptions {
                    seed,
                    world: world.clone(),
                    ..DemoOptions::new(plan.plate)
                },
            );
            let calibration = *demo.calibration();
            let empty = Structure::new(plan.plate, Vec::new());
            // As the pipeline does at the first keyframe: the calibration registered, and the
            // plate's colour seen through it.
            let first = demo.frame(0).rgbd;
            let twin_empty = render_twin(
                &empty,
                &calibration,
                &Surroundings::default(),
                &mut renderer,
            );
            let observing =
                vision::patch::register(&first, &twin_empty, &calibration, plan.plate, None)
                    .corrected(&calibration);
            let surroundings = Surroundings::seen(&first, &twin_empty, &observing, plan.plate);
            let last = demo.frame(demo.len() - 1).rgbd;
            let origin = [16, 16];
            let observed = Sight::whole(&last, &observing);
            let mut light = RoomLight::default();
            light.set_plate(surroundings.plate_albedo);
            for (i, truth) in plan.bricks.iter().enumerate() {
                let mut wrong = plan.clone();
                wrong.bricks[i].colour = confused(truth.colour);
                let (rendered, crop) =
                    twin_crop(&wrong, &calibration, &surroundings, origin, &mut renderer);
                let twin = Sight {
                    frame: &rendered,
                    crop,
                    camera: &calibration,
                };
                let camera_at = calibration.pose.translation.as_vec3();
                let found = read(&observed, &twin, &wrong.bricks[i], camera_at, &light);
                if let Some((_, reading)) = found {
                    light.record(reading);
                }
                assert_eq!(
                    found.map(|(colour, _)| colour),
                    Some(truth.colour),
                    "world plate {:?}, seed {seed}, brick {i}",
                    world.plate.colours
                );
            }
        }
    }

    #[test]
    fn a_top_out_of_sight_reads_nothing() {
        let plan = plan();
        let mut renderer = Renderer::new();
        let camera = *Demonstration::new(&plan, DemoOptions::new(plan.plate)).calibration();
        let (rendered, crop) = twin_crop(
            &plan,
            &camera,
            &Surroundings::default(),
            [16, 16],
            &mut renderer,
        );
        let twin = Sight {
            frame: &rendered,
            crop,
            camera: &camera,
        };
        let mut no_depth = rendered.clone();
        no_depth.depth.iter_mut().for_each(|d| *d = 0);
        let unseen = Sight {
            frame: &no_depth,
            ..twin
        };
        let read_of = |observed: &Sight| {
            read(
                observed,
                &twin,
                &plan.bricks[1],
                Vec3::Z,
                &RoomLight::default(),
            )
            .map(|r| r.0)
        };
        assert_eq!(read_of(&unseen), None);
        assert_eq!(read_of(&twin), Some(Colour::Yellow));
    }
}
