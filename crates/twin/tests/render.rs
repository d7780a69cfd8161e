//! The renderer's geometry and colour against the brick catalogue.

use glam::{DVec3, Vec3};
use lego::catalogue::{BRICK_HEIGHT, STUD_HEIGHT, STUD_PITCH};
use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
use rgbd::{Camera, Intrinsics, Pose};
use twin::render::cast;
use twin::{Scene, Surface, render};

fn brick(kind: BrickKind, colour: Colour, x: u32, y: u32, z: u32) -> Brick {
    Brick::new(kind, colour, x, y, z, Orientation::AlongY)
}

/// A camera `height` metres straight above `target`, image up along +y.
fn looking_down(target: DVec3, height: f64) -> Camera {
    Camera {
        intrinsics: Intrinsics::l515(640, 480),
        pose: Pose::look_at(target + DVec3::new(0.0, 0.0, height), target, DVec3::Y),
    }
}

#[test]
fn depth_at_a_brick_top_between_studs_gives_its_metric_height() {
    let structure = Structure::new(
        Plate::STANDARD,
        vec![
            brick(BrickKind::B2x4, Colour::Red, 10, 10, 1),
            brick(BrickKind::B2x2, Colour::Blue, 10, 11, 2),
        ],
    );
    let scene = Scene::of_structure(&structure);
    // The point between the four studs of the 2x2 on layer 2.
    let corner = DVec3::new(11.0 * STUD_PITCH, 12.0 * STUD_PITCH, 2.0 * BRICK_HEIGHT);
    let camera = looking_down(corner + DVec3::new(0.01, -0.02, 0.0), 0.4);
    let frame = render(&scene, &camera).to_rgbd();
    let (u, v, _) = camera.project(corner).unwrap();
    let (u, v) = (u.round() as u32, v.round() as u32);
    let depth = frame.depth_m(u, v);
    let p = camera.unproject(f64::from(u), f64::from(v), depth);
    assert!(
        (p.z - 2.0 * BRICK_HEIGHT).abs() < 0.0005,
        "top at {} m",
        p.z
    );
    assert!((p.x - corner.x).abs() < 0.002 && (p.y - corner.y).abs() < 0.002);
}

#[test]
fn a_ray_through_a_stud_stops_1_7_mm_higher_and_one_through_the_gap_reaches_the_plate() {
    let structure = Structure::new(
        Plate::STANDARD,
        vec![
            brick(BrickKind::B1x2, Colour::Red, 4, 4, 1),
            brick(BrickKind::B1x2, Colour::Yellow, 5, 4, 1),
        ],
    );
    let scene = Scene::of_structure(&structure);
    let down = Vec3::new(0.0, 0.0, -1.0);
    let height = |x: f64, y: f64| {
        let origin = Vec3::new(x as f32, y as f32, 0.5);
        let (hit, surface) = cast(&scene, origin, down).unwrap();
        (0.5 - f64::from(hit.t), surface)
    };
    let pitch = STUD_PITCH;
    let (stud, on) = height(4.5 * pitch, 4.5 * pitch);
    let (top, on_top) = height(4.5 * pitch, 5.0 * pitch);
    let (gap, in_gap) = height(5.0 * pitch, 4.5 * pitch);
    assert_eq!((on, on_top), (Surface::Brick(0), Surface::Brick(0)));
    assert_eq!(in_gap, Surface::Plate);
    assert!(
        (stud - (BRICK_HEIGHT + STUD_HEIGHT)).abs() < 1e-6,
        "stud top {stud}"
    );
    assert!((top - BRICK_HEIGHT).abs() < 1e-6, "brick top {top}");
    assert!(gap.abs() < 1e-6, "gap floor {gap}");
    // A plate stud next to the bricks.
    let (plate_stud, on_plate) = height(6.5 * pitch, 4.5 * pitch);
    assert_eq!(on_plate, Surface::Plate);
    assert!((plate_stud - STUD_HEIGHT).abs() < 1e-6);
}

#[test]
fn a_brick_top_shows_its_palette_colour_under_nominal_light() {
    let colours = Colour::ALL;
    let bricks = colours
        .iter()
        .enumerate()
        .map(|(i, &c)| brick(BrickKind::B2x2, c, 4 * i as u32, 20, 1))
        .collect();
    let scene = Scene::of_structure(&Structure::new(Plate::STANDARD, bricks));
    let camera = Camera::default_for(Plate::STANDARD);
    let frame = render(&scene, &camera).to_rgbd();
    for (i, colour) in colours.iter().enumerate() {
        let corner = DVec3::new(
            (4 * i + 1) as f64 * STUD_PITCH,
            21.0 * STUD_PITCH,
            BRICK_HEIGHT,
        );
        let (u, v, _) = camera.project(corner).unwrap();
        let got = frame.colour_at(u.round() as u32, v.round() as u32);
        let want = colour.rgb();
        for (g, w) in got.iter().zip(want) {
            assert!(g.abs_diff(w) <= 2, "{colour}: got {got:?}, want {want:?}");
        }
    }
}

#[test]
fn shadows_darken_the_plate_beside_a_tower_on_the_side_away_from_the_light() {
    let tower = (1..=6)
        .map(|z| brick(BrickKind::B2x2, Colour::White, 20, 20, z))
        .collect();
    let mut scene = Scene::of_structure(&Structure::new(Plate::STANDARD, tower));
    let camera = Camera::default_for(Plate::STANDARD);
    let light = scene.lighting.sun_direction;
    // A plate point between studs, just past the tower on the far side from the light.
    let foot = DVec3::new(22.0 * STUD_PITCH, 22.0 * STUD_PITCH, 0.0);
    let away = DVec3::new(-f64::from(light.x), -f64::from(light.y), 0.0).normalize();
    let shaded = foot + away * 0.008;
    let (u, v, _) = camera.project(shaded).unwrap();
    let (u, v) = (u.round() as u32, v.round() as u32);
    let with_shadow = render(&scene, &camera).at(u, v).colour[1];
    scene.lighting.shadows = false;
    let without = render(&scene, &camera).at(u, v).colour[1];
    assert!(with_shadow < 0.6 * without, "{with_shadow} vs {without}");
}

#[test]
fn the_storage_plate_and_its_bricks_are_drawn_where_placed() {
    use glam::Vec2;
    use twin::BrickInstance;
    use twin::scene::Baseplate;
    let mut scene = Scene::empty(Plate::STANDARD);
    let origin = Vec2::new(0.4, 0.0);
    scene.storage = Some(Baseplate::dark_grey(Plate::STANDARD, origin));
    let stored = brick(BrickKind::B2x2, Colour::Green, 3, 3, 1);
    scene
        .bricks
        .push(BrickInstance::placed_on(&stored, origin, 0));
    let down = Vec3::new(0.0, 0.0, -1.0);
    let height = |x: f32, y: f32| {
        let (hit, surface) = cast(&scene, Vec3::new(x, y, 0.5), down).unwrap();
        (0.5 - hit.t, surface)
    };
    let pitch = STUD_PITCH as f32;
    let (h, s) = height(0.4 + 0.5 * pitch, 0.5 * pitch);
    assert_eq!(s, Surface::Storage);
    assert!((f64::from(h) - STUD_HEIGHT).abs() < 1e-6);
    let (h, s) = height(0.4 + 4.0 * pitch, 4.0 * pitch);
    assert_eq!(s, Surface::Brick(0));
    assert!((f64::from(h) - BRICK_HEIGHT).abs() < 1e-6);
    let (_, s) = height(0.39, 0.1);
    assert_eq!(s, Surface::Table);
}
