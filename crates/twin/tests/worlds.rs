//! Worlds: what each draws, that the draws reach the frames, that a seed reproduces them, and
//! that training can never draw the held-out world.

use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
use rgbd::Camera;
use twin::demo::Phase;
use twin::world::{Side, WORLD_NAMES};
use twin::{DemoOptions, Demonstration, Lighting, TrainingWorld, World};

fn plan() -> Structure {
    Structure::new(
        Plate::STANDARD,
        vec![
            Brick::new(BrickKind::B2x4, Colour::Red, 20, 20, 1, Orientation::AlongY),
            Brick::new(
                BrickKind::B1x4,
                Colour::Blue,
                24,
                18,
                1,
                Orientation::AlongX,
            ),
        ],
    )
}

fn options(seed: u64, world: &World) -> DemoOptions {
    DemoOptions {
        seed,
        fps: 4.0,
        calibration: Camera::overhead(Plate::STANDARD, 128, 96),
        world: world.clone(),
        ..DemoOptions::new(Plate::STANDARD)
    }
}

/// The camera's angle from vertical, degrees, and its distance along the view axis from the
/// plate's plane, metres.
fn placement(world: &World, seed: u64) -> (f64, f64) {
    let pose = world
        .draw(Plate::STANDARD, seed)
        .camera
        .expect("the world places the camera");
    let cos = -pose.rotation.z_axis.z;
    (cos.acos().to_degrees(), pose.translation.z / cos)
}

#[test]
fn the_default_world_is_the_twin_as_it_was() {
    let room = World::default().draw(Plate::STANDARD, 7);
    assert_eq!(room.camera, None);
    assert_eq!(room.lighting, Lighting::nominal());
    assert_eq!(room.side, Side::Near);
    assert!(room.optics.is_identity());
    assert_eq!(
        (room.nudge, room.jpeg_quality, room.resting),
        (None, None, None)
    );
    assert!(room.exposure_steps.is_empty() && room.motion_blur_s == 0.0);
    assert!(room.table_pattern.is_plain() && room.gloss == 0.0);
}

#[test]
fn heldout_draws_what_randomized_never_does() {
    let randomized = World::named("randomized").unwrap();
    let heldout = World::named("heldout").unwrap();
    for seed in 0..200 {
        let (tilt, distance) = placement(&randomized, seed);
        assert!(
            tilt <= 45.0 + 1e-6 && (0.35 - 1e-9..=0.8 + 1e-9).contains(&distance),
            "{seed}"
        );
        let (tilt, distance) = placement(&heldout, seed);
        assert!(tilt >= 45.0 - 1e-6 && distance >= 0.8 - 1e-9, "{seed}");
        let [a, b] = [&randomized, &heldout].map(|w| w.draw(Plate::STANDARD, seed).plate_albedo);
        assert_ne!(a, b);
    }
    let plates = |w: &World| w.plate.colours.clone();
    assert!(
        plates(&heldout)
            .iter()
            .all(|c| !plates(&randomized).contains(c))
    );
}

#[test]
fn training_refuses_an_evaluation_only_world() {
    for name in WORLD_NAMES {
        let world = World::named(name).unwrap();
        let training = TrainingWorld::new(world.clone());
        assert_eq!(training.is_err(), world.evaluation_only, "{name}");
    }
    let err = TrainingWorld::new(World::named("heldout").unwrap()).unwrap_err();
    assert!(
        err.contains("heldout") && err.contains("evaluation only"),
        "{err}"
    );
}

#[test]
fn a_randomized_demonstration_is_reproducible_from_its_seed_and_differs_by_seed() {
    let world = World::named("randomized").unwrap();
    let a = Demonstration::new(&plan(), options(11, &world));
    let b = Demonstration::new(&plan(), options(11, &world));
    let c = Demonstration::new(&plan(), options(12, &world));
    assert_eq!(a.room(), b.room());
    assert_ne!(a.room(), c.room());
    for index in [0, a.len() / 3, a.len() / 2] {
        assert_eq!(a.frame(index).rgbd, b.frame(index).rgbd, "frame {index}");
    }
    assert_ne!(a.frame(0).rgbd.colour, c.frame(0).rgbd.colour);
}

#[test]
fn the_world_reaches_the_frame() {
    let default = Demonstration::new(&plan(), options(3, &World::default()));
    let randomized = Demonstration::new(&plan(), options(3, &World::named("randomized").unwrap()));
    assert_ne!(default.calibration().pose, randomized.calibration().pose);
    assert_eq!(
        randomized.calibration().pose,
        randomized.room().camera.unwrap()
    );
    let (f, g) = (default.frame(0).rgbd, randomized.frame(0).rgbd);
    let differing = f
        .colour
        .iter()
        .zip(&g.colour)
        .filter(|(a, b)| a.abs_diff(**b) > 20);
    assert!(differing.count() > f.colour.len() / 4);
}

#[test]
fn the_hand_comes_from_the_side_the_person_stands_on() {
    let plate = Plate::STANDARD;
    let far_edge = plate.width as f32 * lego::catalogue::STUD_PITCH as f32;
    for side in [Side::Near, Side::Far, Side::Left, Side::Right] {
        let world = World {
            people: twin::world::People {
                sides: vec![side],
                ..World::default().people
            },
            ..World::default()
        };
        let demo = Demonstration::new(&plan(), options(5, &world));
        let first = (0..demo.len())
            .map(|i| demo.moment(i))
            .find(|m| m.phase == Phase::Approach && m.hand.is_some())
            .expect("the hand comes");
        let (pinch, _) = first.hand.unwrap();
        let beyond = match side {
            Side::Near => pinch.y < 0.0,
            Side::Far => pinch.y > far_edge,
            Side::Left => pinch.x < 0.0,
            Side::Right => pinch.x > far_edge,
        };
        assert!(beyond, "{side:?}: the hand enters at {pinch}");
    }
}
