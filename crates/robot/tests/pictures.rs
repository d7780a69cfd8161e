//! The workcell drawn by the twin: bricks land where the workcell's poses put them, the arm's tool
//! is seen at the brick it handles, and the stocked-storage picture shows the storage.

use glam::DVec3;
use lego::{Brick, BrickKind, Colour, Orientation, Plate, Structure};
use nalgebra::Point3;
use robot::RobotError;
use robot::dh::ToolFrame;
use robot::kinematics::forward;
use robot::picture::{storage_camera, storage_picture, story, workcell_camera};
use robot::program::{Options, Programs, build};
use robot::scene::{ArmPart, TwinFrame, arm_parts, scene};
use robot::simulate::World;
use robot::storage::{paper_workcell, stock, stored_bricks};
use robot::timeline::{Moment, Timeline};
use robot::workcell::Workcell;
use twin::{Surface, render};

fn plan() -> Structure {
    Structure::new(
        Plate::STANDARD,
        vec![
            Brick::new(BrickKind::B2x4, Colour::Red, 20, 20, 1, Orientation::AlongX),
            Brick::new(
                BrickKind::B2x2,
                Colour::Blue,
                20,
                20,
                2,
                Orientation::AlongY,
            ),
        ],
    )
}

fn programs(workcell: &Workcell) -> Programs {
    build(&plan(), workcell, &Options::default()).unwrap()
}

fn start(workcell: &Workcell, programs: &Programs) -> World {
    World {
        built: Vec::new(),
        stored: stored_bricks(workcell, &programs.plan, &programs.slots),
    }
}

/// The centre of a brick's body in the robot base frame.
fn body_centre(plate: &robot::workcell::PlatePose, brick: &Brick) -> nalgebra::Vector3<f64> {
    let h = lego::catalogue::BRICK_HEIGHT;
    (plate.brick_frame(brick) * Point3::new(0.0, 0.0, -h / 2.0)).coords
}

#[test]
fn bricks_on_both_plates_are_drawn_where_the_workcell_puts_them() {
    let workcell = paper_workcell();
    let frame = TwinFrame::of(&workcell.assembly);
    let built = plan().bricks;
    let world = World {
        built: built.clone(),
        stored: workcell.stored_bricks(),
    };
    let scene = scene(&workcell, &world, None).unwrap();
    let on = |plate, brick: &Brick, drawn: &twin::BrickInstance| {
        let centre = ((drawn.body.min + drawn.body.max) / 2.0).as_dvec3();
        let expected = frame.point(&body_centre(plate, brick));
        assert!(
            (centre - expected).length() < 1e-6,
            "{brick}: drawn at {centre:?}, the workcell says {expected:?}"
        );
    };
    for (i, brick) in built.iter().enumerate() {
        on(&workcell.assembly, brick, &scene.bricks[i]);
    }
    for (i, brick) in world.stored.iter().enumerate() {
        on(&workcell.storage, brick, &scene.bricks[built.len() + i]);
    }
    assert_eq!(scene.bricks.len(), built.len() + world.stored.len());
}

#[test]
fn a_storage_plate_turned_against_the_build_plate_is_refused_by_name() {
    let mut workcell = paper_workcell();
    workcell.storage.rpy[2] = 0.2;
    let world = World {
        built: Vec::new(),
        stored: Vec::new(),
    };
    match scene(&workcell, &world, None) {
        Err(RobotError::Picture { reason }) => assert!(reason.contains("turned 11.5°"), "{reason}"),
        other => panic!("expected a refusal, got {other:?}"),
    }
}

/// How many pixels within `radius` of where `p` projects show a part of the arm of `kind`.
fn arm_pixels_near(
    workcell: &Workcell,
    moment: &Moment,
    p: DVec3,
    radius: f64,
    kind: ArmPart,
) -> usize {
    let camera = workcell_camera(workcell, 320, 180);
    let scene = scene(workcell, &moment.world, Some(&moment.arm)).unwrap();
    let frame = TwinFrame::of(&workcell.assembly);
    let parts = arm_parts(&frame, scene.table_height(), Some(&moment.arm));
    assert_eq!(parts.len(), scene.extras.len(), "the extras are the arm");
    let g = render(&scene, &camera);
    let (u, v, _) = camera.project(p).expect("in front of the camera");
    let mut n = 0;
    for y in 0..g.height {
        for x in 0..g.width {
            let near = (f64::from(x) - u).hypot(f64::from(y) - v) <= radius;
            if let Surface::Extra(i) = g.at(x, y).surface()
                && near
                && parts[i as usize].0 == kind
            {
                n += 1;
            }
        }
    }
    n
}

#[test]
fn the_tool_is_seen_at_the_brick_it_places_and_the_held_brick_moves_with_it() {
    let workcell = paper_workcell();
    let programs = programs(&workcell);
    let timeline =
        Timeline::new(&programs.assembly, &workcell, start(&workcell, &programs)).unwrap();
    let moments = story(&timeline, 2).unwrap();
    let names: Vec<&str> = moments.iter().map(|(n, _)| *n).collect();
    assert_eq!(names, ["pick", "carry", "place", "built"]);
    let frame = TwinFrame::of(&workcell.assembly);
    let target = &programs.plan.bricks[1];
    let at_target = frame.point(&workcell.assembly.brick_frame(target).translation.vector);

    let place = &moments[2].1;
    assert!(place.world.built.iter().any(|b| b.same_placement(target)));
    let seen = arm_pixels_near(&workcell, place, at_target, 6.0, ArmPart::Tool);
    assert!(seen >= 3, "{seen} tool pixels near the placed brick");
    // At the end the arm is home, away from the brick.
    let built = &moments[3].1;
    assert_eq!(
        arm_pixels_near(&workcell, built, at_target, 6.0, ArmPart::Tool),
        0
    );

    // Carried: the brick hangs from the tool tip, halfway between storage and the build plate.
    let carry = &moments[1].1;
    let held = carry.arm.held.expect("carrying");
    let tool = forward(&carry.arm.q, ToolFrame::Tool);
    let parts = arm_parts(&frame, -0.0032, Some(&carry.arm));
    let (_, box_part) = parts
        .iter()
        .find(|(k, _)| *k == ArmPart::Held)
        .expect("the held brick is drawn");
    let twin::geometry::Shape::Box(b) = box_part.shape else {
        panic!("a box");
    };
    let expected = held.brick_frame(&tool) * Point3::new(0.0, 0.0, -0.0048);
    assert!((b.centre.as_dvec3() - frame.point(&expected.coords)).length() < 1e-6);
    let tip = frame.point(&tool.translation.vector);
    assert!(
        (b.centre.as_dvec3() - tip).length() < 0.03,
        "next to the tip"
    );
    let seen = arm_pixels_near(&workcell, carry, tip, 6.0, ArmPart::Held);
    assert!(seen >= 1, "the carried brick is visible at the tip");
}

#[test]
fn the_stocked_storage_picture_shows_the_stored_bricks() {
    let workcell = stock(&plan(), &paper_workcell()).unwrap();
    let image = storage_picture(&workcell, 320, 180).unwrap();
    assert_eq!(image.dimensions(), (320, 180));
    // Each stored brick's top centre shows that brick's colour (more red than blue for the red
    // 2x4, the other way round for the blue 2x2).
    let camera = storage_camera(&workcell, 320, 180).unwrap();
    let frame = TwinFrame::of(&workcell.assembly);
    for (slot, brick) in workcell.slots.iter().zip(workcell.stored_bricks()) {
        let top = frame.point(&workcell.storage.brick_frame(&brick).translation.vector);
        let (u, v, _) = camera.project(top).unwrap();
        let [r, _, b] = image.get_pixel(u.round() as u32, v.round() as u32).0;
        match slot.colour {
            Some(Colour::Red) => assert!(r > b + 60, "{}: {r} {b}", slot.name),
            Some(Colour::Blue) => assert!(b > r + 60, "{}: {r} {b}", slot.name),
            other => panic!("unexpected {other:?}"),
        }
    }
}
