//! The calibration refined against the plate itself: the depth a camera would read of a
//! baseplate (its top, and a stud of 4.8 mm across and 1.7 mm tall on every cell) at the found
//! pose and focal length, compared pixel by pixel with the still depth, and the pose and focal
//! length moved to where they agree best.
//!
//! The lattice's phase sums the heights wherever the camera sees them. Seen obliquely, a stud
//! hides the top behind it and shows its near side: the heights are sampled unevenly and the
//! phase leans towards the camera, by up to 2 mm at 50° of tilt. Comparing each pixel
//! with what that pixel would see has no such lean.

use glam::{DMat3, DVec3};
use lego::Plate;
use lego::catalogue::{STUD_DIAMETER, STUD_HEIGHT, STUD_PITCH};
use rayon::prelude::*;

use super::lattice::climb;
use crate::camera::{Camera, Pose, plate_centre};

/// Pixels compared, at most (every n-th pixel of the plate's, evenly).
const MAX_PIXELS: usize = 60_000;

/// Residuals beyond this many noise deviations count as this many (a hand, a flying pixel).
const TRUNCATE_SIGMAS: f64 = 3.0;

/// One pixel with depth: its ray in the camera frame at unit focal scale, and the depth read.
#[derive(Clone, Copy)]
struct Pixel {
    /// `((u − cx) / fx, (v − cy) / fy)` through the camera the search starts from.
    ray: (f64, f64),
    depth: f64,
}

/// A small change of the camera: the plate frame moved by `offset` and turned by `turn` (a
/// rotation vector, plate frame, about the plate's centre), the focal length scaled.
#[derive(Clone, Copy, Debug, Default)]
struct Change {
    offset: DVec3,
    turn: DVec3,
    focal_log: f64,
}

impl Change {
    const PARAMETERS: usize = 7;

    fn get(&self, i: usize) -> f64 {
        match i {
            0..=2 => self.offset[i],
            3..=5 => self.turn[i - 3],
            _ => self.focal_log,
        }
    }

    fn with(mut self, i: usize, value: f64) -> Change {
        match i {
            0..=2 => self.offset[i] = value,
            3..=5 => self.turn[i - 3] = value,
            _ => self.focal_log = value,
        }
        self
    }

    /// The first and the finest step of parameter `i` in the search.
    fn steps(i: usize) -> (f64, f64) {
        match i {
            0..=2 => (4e-4, 5e-6),
            3..=5 => (8e-4, 2e-6),
            _ => (2e-3, 2e-6),
        }
    }

    /// The camera this change makes of `camera`, for a plate with its centre at `centre`.
    fn applied(&self, camera: &Camera, centre: DVec3) -> Camera {
        let angle = self.turn.length();
        let turn = if angle > 0.0 {
            DMat3::from_axis_angle(self.turn / angle, angle)
        } else {
            DMat3::IDENTITY
        };
        let scale = self.focal_log.exp();
        let mut changed = *camera;
        changed.pose = Pose {
            rotation: turn * camera.pose.rotation,
            translation: turn * (camera.pose.translation - centre) + centre + self.offset,
        };
        changed.intrinsics.fx *= scale;
        changed.intrinsics.fy *= scale;
        changed
    }
}

/// The camera whose view of a plate agrees best with `depth` (metres per pixel, 0 where none),
/// near `found`; with the truncated RMS of the depth's disagreement (mm).
pub(super) fn refined(depth: &[f64], found: &Camera, plate: Plate) -> (Camera, f64) {
    let centre = plate_centre(plate);
    let pixels = plate_pixels(depth, found, plate);
    if pixels.len() < 1000 {
        return (*found, f64::NAN);
    }
    let limit = TRUNCATE_SIGMAS * robust_sigma(&pixels, found, plate);
    let cost = |c: &Change| {
        let camera = c.applied(found, centre);
        disagreement(&pixels, &camera, c.focal_log.exp(), plate, limit)
    };
    let mut best = Change::default();
    for _ in 0..3 {
        for i in 0..Change::PARAMETERS {
            let (first, finest) = Change::steps(i);
            let value = climb(best.get(i), first, finest, |v| -cost(&best.with(i, v)));
            best = best.with(i, value);
        }
    }
    let rms = (cost(&best) / pixels.len() as f64).sqrt() * 1e3;
    (best.applied(found, centre), rms)
}

/// The pixels whose depth `camera` puts on the plate's top at least a pitch inside its edges
/// (the edges' own drop is not modelled), at most [`MAX_PIXELS`] of them.
fn plate_pixels(depth: &[f64], camera: &Camera, plate: Plate) -> Vec<Pixel> {
    let k = &camera.intrinsics;
    let width = k.width as usize;
    let (w, d) = (
        f64::from(plate.width) * STUD_PITCH,
        f64::from(plate.depth) * STUD_PITCH,
    );
    let inner = |p: DVec3| {
        (STUD_PITCH..w - STUD_PITCH).contains(&p.x)
            && (STUD_PITCH..d - STUD_PITCH).contains(&p.y)
            && (-0.005..STUD_HEIGHT + 0.005).contains(&p.z)
    };
    let all: Vec<Pixel> = depth
        .iter()
        .enumerate()
        .filter(|(_, z)| **z > 0.0)
        .filter_map(|(i, &z)| {
            let (u, v) = ((i % width) as f64, (i / width) as f64);
            inner(camera.unproject(u, v, z)).then_some(Pixel {
                ray: ((u - k.cx) / k.fx, (v - k.cy) / k.fy),
                depth: z,
            })
        })
        .collect();
    let stride = all.len().div_ceil(MAX_PIXELS).max(1);
    all.into_iter().step_by(stride).collect()
}

/// How much deeper `pixel` reads than what `camera` would read of the plate there, metres
/// (negative: shallower); `scale` is the camera's focal length against the one the pixel's
/// ray was taken with.
fn residual(pixel: &Pixel, camera: &Camera, scale: f64, plate: Plate) -> f64 {
    // The ray in the plate frame, its camera-frame depth component 1.
    let d = DVec3::new(pixel.ray.0 / scale, pixel.ray.1 / scale, 1.0);
    let hit = plate_hit(camera.pose.translation, camera.pose.rotation * d, plate);
    pixel.depth - hit
}

/// The sum over `pixels` of the squared disagreement between their depth and what `camera`
/// would read of the plate, each capped at `limit`; `scale` is the camera's focal length
/// against the one the pixels' rays were taken with.
fn disagreement(pixels: &[Pixel], camera: &Camera, scale: f64, plate: Plate, limit: f64) -> f64 {
    pixels
        .par_iter()
        .map(|p| residual(p, camera, scale, plate).abs().min(limit).powi(2))
        .sum()
}

/// The depth noise of the still depth about the found plate: 1.48 × the median absolute
/// disagreement (the noise's deviation for Gaussian noise), at least 0.2 mm.
fn robust_sigma(pixels: &[Pixel], camera: &Camera, plate: Plate) -> f64 {
    let mut deviations: Vec<f64> = pixels
        .iter()
        .map(|p| residual(p, camera, 1.0, plate).abs())
        .collect();
    let middle = deviations.len() / 2;
    let (_, median, _) = deviations.select_nth_unstable_by(middle, f64::total_cmp);
    (1.4826 * *median).max(2e-4)
}

/// The depth (the ray's parameter; `d` has unit depth component) at which the ray `o + t d`
/// (plate frame) first meets the plate: a stud's top or side, or the top between the studs.
fn plate_hit(o: DVec3, d: DVec3, plate: Plate) -> f64 {
    let base = -o.z / d.z;
    let top = (STUD_HEIGHT - o.z) / d.z;
    let (enter, leave) = (o + d * top, o + d * base);
    let r = STUD_DIAMETER / 2.0;
    let cells = |a: f64, b: f64, n: u32| {
        let low = ((a.min(b) - r) / STUD_PITCH).floor().max(0.0) as i64;
        let high = ((a.max(b) + r) / STUD_PITCH)
            .floor()
            .min(f64::from(n) - 1.0) as i64;
        low..=high
    };
    let mut hit = base;
    for i in cells(enter.x, leave.x, plate.width) {
        for j in cells(enter.y, leave.y, plate.depth) {
            let centre = ((i as f64 + 0.5) * STUD_PITCH, (j as f64 + 0.5) * STUD_PITCH);
            hit = hit.min(stud_hit(o, d, centre, r, top, base));
        }
    }
    hit
}

/// Where the ray meets the stud centred at `c` (plate frame, metres) of radius `r` between the
/// ray's parameters `top` (the studs' top height) and `base` (the plate's top): its top disc,
/// or its side; `base` when it misses.
fn stud_hit(o: DVec3, d: DVec3, c: (f64, f64), r: f64, top: f64, base: f64) -> f64 {
    let (px, py) = (o.x - c.0, o.y - c.1);
    let at_top = (px + d.x * top, py + d.y * top);
    if at_top.0.powi(2) + at_top.1.powi(2) <= r * r {
        return top;
    }
    let a = d.x * d.x + d.y * d.y;
    let b = 2.0 * (px * d.x + py * d.y);
    let cc = px * px + py * py - r * r;
    let disc = b * b - 4.0 * a * cc;
    if a < 1e-18 || disc < 0.0 {
        return base;
    }
    let side = (-b - disc.sqrt()) / (2.0 * a);
    if (top..base).contains(&side) {
        side
    } else {
        base
    }
}
