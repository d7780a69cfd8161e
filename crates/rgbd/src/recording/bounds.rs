//! The ranges a recording's metadata must lie in: what an RGB-D camera looking at a LEGO plate
//! can state. A value outside them is a damaged or mistyped file, refused when the recording is
//! opened rather than learned into an empty or wrong plan. Each message names the field, what it
//! holds and the accepted range.

use std::ops::RangeInclusive;

use glam::{DMat3, DVec3};
use lego::Plate;
use lego::catalogue::STUD_PITCH;

use super::json::RecordingJson;
use crate::camera::{Camera, Intrinsics, Pose, plate_centre};

/// Accepted frame rates, frames per second.
pub(super) const FPS: RangeInclusive<f64> = 1.0..=1000.0;
/// Accepted frame counts: up to over nine hours at 30 fps.
pub(super) const FRAMES: RangeInclusive<usize> = 1..=1_000_000;
/// Accepted plate sizes, studs along either side.
pub(super) const PLATE_STUDS: RangeInclusive<u32> = 1..=256;
/// How far the stated stud pitch may be from LEGO's 8 mm, as a fraction of it: every size and
/// position the learner reads assumes that pitch.
pub(super) const STUD_PITCH_TOLERANCE: f64 = 0.01;
/// Accepted fields of view along either image axis, degrees.
pub(super) const FOV_DEG: RangeInclusive<f64> = 10.0..=170.0;
/// The farthest the camera's optical centre may be from the plate's centre, metres.
pub(super) const MAX_CAMERA_DISTANCE_M: f64 = 3.0;
/// The least share of the plate's top face the calibrated camera must see.
pub(super) const MIN_PLATE_IN_VIEW: f64 = 0.25;

/// The fields of `recording.json` that stand alone: `fps`, `frames`, `depth_unit_m` and the
/// plate's size, stud pitch and pose.
pub(super) fn check_recording(json: &RecordingJson) -> Result<(), String> {
    within("fps", json.fps, &FPS, " frames per second")?;
    within("frames", json.frames, &FRAMES, "")?;
    if !(json.depth_unit_m > 0.0 && json.depth_unit_m < 1.0) {
        return Err(format!(
            "depth_unit_m must be in (0, 1) metres, got {}",
            json.depth_unit_m
        ));
    }
    let plate = &json.plate;
    within("plate.width_studs", plate.width_studs, &PLATE_STUDS, "")?;
    within("plate.depth_studs", plate.depth_studs, &PLATE_STUDS, "")?;
    let (lo, hi) = (
        STUD_PITCH * (1.0 - STUD_PITCH_TOLERANCE),
        STUD_PITCH * (1.0 + STUD_PITCH_TOLERANCE),
    );
    if !(lo..=hi).contains(&plate.stud_pitch_m) {
        return Err(format!(
            "plate.stud_pitch_m must be LEGO's {STUD_PITCH} m (between {lo:.5} and {hi:.5}), \
             got {}",
            plate.stud_pitch_m
        ));
    }
    let pose = plate.pose.pose("plate.pose")?;
    let turned = pose.angle_to(&Pose {
        rotation: DMat3::IDENTITY,
        translation: DVec3::ZERO,
    });
    if turned > 1e-3 || pose.translation.length() > 1e-6 {
        return Err(
            "plate.pose must be the identity (rotation the identity matrix, translation 0): \
             the camera's pose is stated in the plate's frame"
                .into(),
        );
    }
    Ok(())
}

/// Refuses a `value` of `field` outside `range`, naming both (`unit` follows the range).
fn within<T: PartialOrd + std::fmt::Display>(
    field: &str,
    value: T,
    range: &RangeInclusive<T>,
    unit: &str,
) -> Result<(), String> {
    if range.contains(&value) {
        return Ok(());
    }
    Err(format!(
        "{field} must be between {} and {}{unit}, got {value}",
        range.start(),
        range.end()
    ))
}

/// The principal point and focal lengths of `camera_intrinsic.json`.
pub(crate) fn check_intrinsics(k: &Intrinsics) -> Result<(), String> {
    let (w, h) = (f64::from(k.width), f64::from(k.height));
    for (name, value, size) in [("cx", k.cx, w), ("cy", k.cy, h)] {
        if !(-0.5..=size - 0.5).contains(&value) {
            return Err(format!(
                "the principal point's {name} must lie inside the {}x{} image (between -0.5 \
                 and {}), got {value}",
                k.width,
                k.height,
                size - 0.5
            ));
        }
    }
    for (name, focal, size) in [("fx", k.fx, w), ("fy", k.fy, h)] {
        let fov = 2.0 * (size / 2.0 / focal).atan().to_degrees();
        if !FOV_DEG.contains(&fov) {
            let pixels = |deg: f64| size / 2.0 / (deg / 2.0).to_radians().tan();
            return Err(format!(
                "{name} = {focal} gives a field of view of {fov:.1}°; it must be between {}° and \
                 {}° ({name} between {:.1} and {:.1} pixels for this image)",
                FOV_DEG.start(),
                FOV_DEG.end(),
                pixels(*FOV_DEG.end()),
                pixels(*FOV_DEG.start())
            ));
        }
    }
    Ok(())
}

/// That the calibrated camera (`camera` of `recording.json`) is near the plate and looks at it.
pub(super) fn check_view(camera: &Camera, plate: Plate) -> Result<(), String> {
    let centre = plate_centre(plate);
    let distance = (camera.pose.translation - centre).length();
    if distance > MAX_CAMERA_DISTANCE_M {
        return Err(format!(
            "camera.translation puts the camera {distance:.2} m from the plate's centre; it must \
             be within {MAX_CAMERA_DISTANCE_M} m"
        ));
    }
    if !in_image(camera, centre) {
        return Err(
            "camera: the plate's centre is not in the calibrated camera's image (camera.rotation \
             must turn the camera towards the plate)"
                .into(),
        );
    }
    let seen = plate_in_view(camera, plate);
    if seen < MIN_PLATE_IN_VIEW {
        return Err(format!(
            "camera: the calibrated camera sees {:.0}% of the plate; at least {:.0}% must be in \
             view",
            seen * 100.0,
            MIN_PLATE_IN_VIEW * 100.0
        ));
    }
    Ok(())
}

/// Whether `p` (plate frame) is in front of the camera and inside its image.
fn in_image(camera: &Camera, p: DVec3) -> bool {
    let k = &camera.intrinsics;
    camera.project(p).is_some_and(|(u, v, _)| {
        (-0.5..=f64::from(k.width) - 0.5).contains(&u)
            && (-0.5..=f64::from(k.height) - 0.5).contains(&v)
    })
}

/// The share of the plate's stud cells whose centres (on the top face) the camera sees.
fn plate_in_view(camera: &Camera, plate: Plate) -> f64 {
    let cells = (0..plate.width).flat_map(|x| (0..plate.depth).map(move |y| (x, y)));
    let seen = cells
        .filter(|&(x, y)| {
            let centre = DVec3::new(
                (f64::from(x) + 0.5) * STUD_PITCH,
                (f64::from(y) + 0.5) * STUD_PITCH,
                0.0,
            );
            in_image(camera, centre)
        })
        .count();
    seen as f64 / (f64::from(plate.width) * f64::from(plate.depth))
}
