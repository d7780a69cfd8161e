//! How often a top reads its own colour, per world: the colour stage alone, each brick read
//! through the camera that recorded it (or through the calibration registered on the frame, as
//! the pipeline reads), in a still frame after it was placed, against the twin's view of the
//! plan so far with the brick in a wrong colour, the room's light read from the plate and the
//! bricks before it as the pipeline does.

use lego::Structure;
use lego::generate::{GenerateOptions, random_plan_between};
use rayon::prelude::*;
use twin::demo::Phase;
use twin::{DemoOptions, Demonstration, Renderer, World};
use vision::patch::{PATCH_STUDS, Surroundings, render_twin, twin_crop};

use super::colour::read;
use super::room_light::RoomLight;
use super::top_pixels::Sight;

/// Tops counted.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
struct Tally {
    /// Bricks placed.
    tops: usize,
    /// Tops seen well enough to read.
    read: usize,
    /// Tops read in their own colour.
    right: usize,
}

impl std::ops::Add for Tally {
    type Output = Tally;
    fn add(self, other: Tally) -> Tally {
        Tally {
            tops: self.tops + other.tops,
            read: self.read + other.read,
            right: self.right + other.right,
        }
    }
}

/// The camera the tops are read through.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Through {
    /// The one that recorded each frame, the twin rendering through it too: the colour stage
    /// alone.
    Truth,
    /// The recording's stated calibration registered on each frame against the twin's render
    /// of the empty plate through it, the twin rendering through the stated calibration: as
    /// the pipeline reads a step.
    Registration,
}

/// The tops of random plan `plan_seed` (8 to 20 bricks) demonstrated in `world` with
/// `demo_seed`, read in turn `through` a camera.
fn reads(world: &World, plan_seed: u64, demo_seed: u64, through: Through) -> Tally {
    let options = GenerateOptions {
        max_layers: 7,
        ..GenerateOptions::default()
    };
    let plan = random_plan_between(plan_seed, 8..=20, &options).expect("a random plan");
    let demo = Demonstration::new(
        &plan,
        DemoOptions {
            seed: demo_seed,
            world: world.clone(),
            ..DemoOptions::new(plan.plate)
        },
    );
    let mut renderer = Renderer::new();
    let empty = Structure::new(plan.plate, Vec::new());
    let twin_camera = |i: usize| match through {
        Through::Truth => *demo.camera_at(i),
        Through::Registration => *demo.calibration(),
    };
    let twin_empty = render_twin(
        &empty,
        &twin_camera(0),
        &Surroundings::default(),
        &mut renderer,
    );
    let observing = |i: usize, frame: &rgbd::RgbdFrame| match through {
        Through::Truth => *demo.camera_at(i),
        Through::Registration => {
            let stated = demo.calibration();
            vision::patch::register(frame, &twin_empty, stated, plan.plate, None).corrected(stated)
        }
    };
    let first = demo.frame(0).rgbd;
    let surroundings = Surroundings::seen(&first, &twin_empty, &observing(0, &first), plan.plate);
    let mut light = RoomLight::default();
    light.set_plate(surroundings.plate_albedo);
    let mut tally = Tally::default();
    for (k, brick) in plan.bricks.iter().enumerate() {
        tally.tops += 1;
        let Some(still) = (0..demo.len()).rev().find(|&i| {
            let moment = demo.moment(i);
            moment.placed == k + 1 && moment.phase == Phase::Still
        }) else {
            continue;
        };
        let window = |start: u32, extent: u32| {
            let side = PATCH_STUDS as u32;
            (start + extent / 2)
                .saturating_sub(side / 2)
                .min(plan.plate.width.min(plan.plate.depth) - side)
        };
        let origin = [
            window(brick.x, brick.extent_x()),
            window(brick.y, brick.extent_y()),
        ];
        let frame = demo.frame(still).rgbd;
        let camera = observing(still, &frame);
        let observed = Sight::whole(&frame, &camera);
        let mut so_far = Structure::new(plan.plate, plan.bricks[..=k].to_vec());
        so_far.bricks[k].colour = wrong(brick.colour);
        let rendering = twin_camera(still);
        let (rendered, crop) = twin_crop(&so_far, &rendering, &surroundings, origin, &mut renderer);
        let twin = Sight {
            frame: &rendered,
            crop,
            camera: &rendering,
        };
        let camera_at = rendering.pose.translation.as_vec3();
        if let Some((colour, top)) = read(&observed, &twin, &so_far.bricks[k], camera_at, &light) {
            light.record(top);
            tally.read += 1;
            tally.right += usize::from(colour == brick.colour);
        }
    }
    tally
}

/// A colour other than `colour` for the twin to show the brick in.
fn wrong(colour: lego::Colour) -> lego::Colour {
    use lego::Colour;
    if colour == Colour::DarkBluishGrey {
        Colour::LightBluishGrey
    } else {
        Colour::DarkBluishGrey
    }
}

/// The tops of 200 random plans demonstrated in `world`, plans and demonstrations from
/// `seeds`.
fn measured(world: &str, seeds: (u64, u64)) -> Tally {
    let world = World::named(world).expect("a named world");
    (0..200u64)
        .into_par_iter()
        .map(|i| reads(&world, seeds.0 + i, seeds.1 + i, Through::Truth))
        .reduce(Tally::default, |a, b| a + b)
}

/// Over 200 random plans a world, the share of tops read and of those read right: at least
/// 99.5 % in `default`; at least 89 % in `randomized`'s rooms (lamps from warm to daylight,
/// white balance off, glossy tops), as measured; `heldout` is reported. Ignored in the default
/// run (a few minutes in release: `cargo test --release -p learn -- --ignored tops_read`).
#[test]
#[ignore]
fn tops_read_their_own_colour_in_every_world() {
    let seeds = (8_400_000, 84_000);
    for (world, at_least) in [
        ("default", Some(0.995)),
        ("randomized", Some(0.89)),
        ("heldout", None),
    ] {
        let tally = measured(world, seeds);
        let share = tally.right as f64 / tally.read.max(1) as f64;
        println!(
            "{world}: {} tops, {} read, {} right ({:.1} % of those read)",
            tally.tops,
            tally.read,
            tally.right,
            100.0 * share
        );
        if let Some(at_least) = at_least {
            assert!(share >= at_least, "{world}: {tally:?}");
        }
    }
}

/// A part of `heldout` and how to set it back to `randomized`'s ranges (`to`).
type Factor = (&'static str, fn(&mut World, &World));

/// `heldout`'s parts, each of which [`heldout_tops_one_part_at_a_time`] sets back in turn.
const HELDOUT_PARTS: [Factor; 8] = [
    ("camera placement", |w, to| w.camera = to.camera.clone()),
    ("colour-to-depth registration", |w, to| {
        w.capture.registration_px = to.capture.registration_px
    }),
    ("lights", |w, to| w.light = to.light.clone()),
    ("gloss and colour variation", |w, to| {
        w.bricks = to.bricks.clone()
    }),
    ("exposure steps", |w, to| {
        w.capture.exposure_steps = to.capture.exposure_steps;
        w.capture.exposure_step = to.capture.exposure_step;
    }),
    ("JPEG", |w, to| {
        w.capture.jpeg_probability = to.capture.jpeg_probability;
        w.capture.jpeg_quality = to.capture.jpeg_quality;
    }),
    ("lens distortion", |w, to| {
        w.capture.distortion_k1 = to.capture.distortion_k1;
        w.capture.distortion_k2 = to.capture.distortion_k2;
        w.capture.distortion_p = to.capture.distortion_p;
    }),
    ("plate colours", |w, to| w.plate = to.plate.clone()),
];

/// What makes `heldout`'s tops hard to read: over 60 random plans, `heldout` as it is and with
/// each of its parts in turn set back to `randomized`'s ranges. The camera's placement (farther
/// and more tilted: a top is a few pixels) is the part that costs most. Ignored in the
/// default run (about ten minutes in release: `cargo test --release -p learn --lib --
/// --ignored heldout_tops --nocapture`).
#[test]
#[ignore]
fn heldout_tops_one_part_at_a_time() {
    let (heldout, randomized) = (
        World::named("heldout").expect("heldout"),
        World::named("randomized").expect("randomized"),
    );
    let tally = |world: &World| sixty_plans(world, Through::Truth);
    let right = |t: Tally| t.right as f64 / t.tops as f64;
    let as_is = tally(&heldout);
    println!("heldout: {as_is:?}");
    let mut gains = Vec::new();
    for (part, set_back) in HELDOUT_PARTS {
        let mut world = heldout.clone();
        set_back(&mut world, &randomized);
        let t = tally(&world);
        println!("with randomized's {part}: {t:?}");
        gains.push((right(t) - right(as_is), part));
    }
    let most = gains.iter().max_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(most.map(|g| g.1), Some("camera placement"), "{gains:?}");
}

/// The tops of 60 random plans (8,600,000 on) demonstrated in `world`, read `through` a camera.
fn sixty_plans(world: &World, through: Through) -> Tally {
    (0..60u64)
        .into_par_iter()
        .map(|i| reads(world, 8_600_000 + i, 86_000 + i, through))
        .reduce(Tally::default, |a, b| a + b)
}

/// Colour sitting 2–3 px off depth (`heldout`'s registration) costs the tops read through the
/// camera that recorded them a sixth of their right reads, but through the calibration
/// registered on each frame, as the pipeline reads, little: the registration aligns the colour
/// image's edges with the twin's, which takes most of the offset out. Over 60 random plans in
/// `heldout`, with and without the offset: under a tenth of the tops. Ignored in the default run
/// (`cargo test --release -p learn --lib -- --ignored through_the_registration --nocapture`).
#[test]
#[ignore]
fn heldout_tops_through_the_registration_lose_little_to_colour_off_depth() {
    let heldout = World::named("heldout").expect("heldout");
    let mut aligned = heldout.clone();
    aligned.capture.registration_px = World::named("randomized")
        .expect("randomized")
        .capture
        .registration_px;
    let (off, on) = (
        sixty_plans(&heldout, Through::Registration),
        sixty_plans(&aligned, Through::Registration),
    );
    println!("heldout through the registration: {off:?}; colour on depth: {on:?}");
    assert!(
        on.right.saturating_sub(off.right) * 10 < off.tops,
        "{off:?} {on:?}"
    );
}
