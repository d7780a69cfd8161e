//! Pictures of the workcell for people, rendered with the twin ([`crate::scene`]): the stocked
//! storage plate (so a person can stock the real plate to match) and frames of the arm at work.
//!
//! Both are supersampled colour renders without sensor noise, written as PNG.
//!
//! - [`storage_camera`] looks down at 60° on the part of the storage plate that holds bricks, from
//!   the robot's side: the plate's edge nearest the robot (stud column x = 0) runs along the
//!   bottom of the image and row y = 0 is on the right, as a person standing at the robot sees
//!   it, so a slot's stud row and column can be counted from the plate's edges.
//! - [`workcell_camera`] looks at the robot's base and both plates from the side (the build
//!   plate's −y side), 25° above them, the same for every frame.
//! - [`story`] picks four moments of one step of a program: the tool pressing on the stored brick
//!   (`pick`), the brick carried halfway across (`carry`: the tool tip as far from the pick as from
//!   the place), the tool pressing it onto the build
//!   plate (`place`), and the end of the program (`built`); [`evenly`] picks moments evenly spaced
//!   in time.

use glam::DVec3;
use image::RgbImage;
use lego::catalogue::{BRICK_HEIGHT, STUD_PITCH};
use rgbd::Camera;
use twin::{GBuffer, RenderOptions, Renderer, Scene};

use crate::dh::ToolFrame;
use crate::error::RobotError;
use crate::kinematics::forward;
use crate::motion::Stage;
use crate::scene::{TwinFrame, plate_corners, scene};
use crate::simulate::World;
use crate::timeline::{Moment, Timeline};
use crate::workcell::Workcell;

/// Samples per pixel along each axis of a picture.
pub const SUPERSAMPLE: u32 = 2;

/// Renders `scene` as `camera` sees it, averaging [`SUPERSAMPLE`]² rays per pixel.
pub fn render(scene: &Scene, camera: &Camera) -> RgbImage {
    let k = camera.intrinsics;
    let fine = Camera {
        intrinsics: k.scaled(k.width * SUPERSAMPLE, k.height * SUPERSAMPLE),
        pose: camera.pose,
    };
    let mut g = GBuffer::default();
    Renderer::new().render_into(scene, &fine, &mut g, RenderOptions::default());
    g.downsampled(SUPERSAMPLE)
}

/// The image as PNG bytes.
pub fn png_bytes(image: &RgbImage) -> Result<Vec<u8>, RobotError> {
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .map_err(|e| RobotError::Picture {
            reason: format!("PNG encoding failed: {e}"),
        })?;
    Ok(bytes)
}

/// The camera of the stocked-storage picture (see the module notes).
pub fn storage_camera(workcell: &Workcell, width: u32, height: u32) -> Result<Camera, RobotError> {
    let frame = TwinFrame::of(&workcell.assembly);
    let origin = frame.plate_origin(&workcell.storage)?.as_dvec2();
    // The stud columns that hold bricks, with two studs of plate beyond, over the plate's depth.
    let (x_end, top) = workcell.slots.iter().fold((0, 0), |(x, z), s| {
        let b = s.brick(lego::Colour::Black);
        (x.max(b.x_end()), z.max(b.z))
    });
    let columns = f64::from((x_end + 2).min(workcell.storage.width)) * STUD_PITCH;
    let rows = f64::from(workcell.storage.depth) * STUD_PITCH;
    let height_m = f64::from(top) * BRICK_HEIGHT;
    let corners: Vec<DVec3> = [(0.0, 0.0), (columns, 0.0), (0.0, rows), (columns, rows)]
        .into_iter()
        .flat_map(|(x, y)| {
            let p = DVec3::new(origin.x + x, origin.y + y, 0.0);
            [p, p + DVec3::Z * height_m]
        })
        .collect();
    Ok(Camera::fitting(
        &corners,
        width,
        height,
        STORAGE_ELEVATION_DEG,
        180.0,
    ))
}

/// How steeply the stocked-storage picture looks down, degrees.
const STORAGE_ELEVATION_DEG: f64 = 60.0;

/// The camera of the frames of the arm at work (see the module notes).
pub fn workcell_camera(workcell: &Workcell, width: u32, height: u32) -> Camera {
    let frame = TwinFrame::of(&workcell.assembly);
    let mut points: Vec<DVec3> = [&workcell.assembly, &workcell.storage]
        .into_iter()
        .flat_map(|p| plate_corners(&frame, p))
        .collect();
    // The base housing, and the arm up to its elbow's height above the base.
    for (x, y, z) in [(-0.1, -0.1, 0.0), (0.1, 0.1, 0.0), (0.0, 0.0, ARM_HEIGHT)] {
        points.push(frame.point(&nalgebra::Vector3::new(x, y, z)));
    }
    Camera::fitting(&points, width, height, 50.0, -70.0)
}

/// How high above its base the arm reaches in the frames' view, metres (the elbow at home).
const ARM_HEIGHT: f64 = 0.8;

/// A picture of the storage plate stocked as `workcell` says, alone on the table, `width × height`
/// pixels.
pub fn storage_picture(
    workcell: &Workcell,
    width: u32,
    height: u32,
) -> Result<RgbImage, RobotError> {
    let world = World {
        built: Vec::new(),
        stored: workcell.stored_bricks(),
    };
    let mut scene = scene(workcell, &world, None)?;
    // The storage plate alone: the build plate beside it would look like more storage.
    scene.baseplate = None;
    scene.extras.clear();
    Ok(render(&scene, &storage_camera(workcell, width, height)?))
}

/// The picture of one moment as [`workcell_camera`] sees it.
pub fn moment_picture(
    workcell: &Workcell,
    moment: &Moment,
    camera: &Camera,
) -> Result<RgbImage, RobotError> {
    Ok(render(
        &scene(workcell, &moment.world, Some(&moment.arm))?,
        camera,
    ))
}

/// The four moments of step `step` (1-based) named `pick`, `carry`, `place` and `built` (see the
/// module notes); `None` when the program has no such step.
pub fn story(timeline: &Timeline<'_>, step: usize) -> Option<Vec<(&'static str, Moment)>> {
    let pick = timeline.press(step, true)?;
    let place = timeline.press(step, false)?;
    let rise = timeline.next(pick, Stage::Rise)?;
    let cross = timeline.next(rise, Stage::Cross)?;
    let (from, to) = (timeline.arrival(rise)?, timeline.arrival(cross)?);
    Some(vec![
        ("pick", timeline.at(timeline.arrival(pick)?)),
        ("carry", timeline.at(halfway(timeline, from, to))),
        ("place", timeline.at(timeline.arrival(place)?)),
        ("built", timeline.at(timeline.duration())),
    ])
}

/// The time in `[from, to]` when the tool tip is as far from where it was at `from` as from
/// where it will be at `to` (bisection: the first distance grows and the second shrinks along a
/// crossing).
fn halfway(timeline: &Timeline<'_>, from: f64, to: f64) -> f64 {
    let tip = |t: f64| {
        forward(&timeline.at(t).arm.q, ToolFrame::Tool)
            .translation
            .vector
    };
    let (start, end) = (tip(from), tip(to));
    let (mut lo, mut hi) = (from, to);
    for _ in 0..30 {
        let mid = (lo + hi) / 2.0;
        let p = tip(mid);
        if (p - start).norm() < (p - end).norm() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo + hi) / 2.0
}

/// `count` moments evenly spaced from the program's start to its end.
pub fn evenly(timeline: &Timeline<'_>, count: usize) -> Vec<Moment> {
    let last = count.saturating_sub(1).max(1) as f64;
    (0..count)
        .map(|i| timeline.at(timeline.duration() * i as f64 / last))
        .collect()
}
