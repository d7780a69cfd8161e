//! Calibration from the recording itself: the camera → plate pose found in the still frames
//! at a recording's start, from depth alone.
//!
//! 1. **Still depth**: per pixel the median of the first frames' returns.
//! 2. **Plane**: the dominant plane of the points (RANSAC, then least squares); the plate's
//!    top is the upper of the two planes there, the table 3.2 mm below it.
//! 3. **Outline**: where the plate's top gives way to the table: the edges' direction and the
//!    plate's corner to about a millimetre (two adjacent edges must be in view).
//! 4. **Lattice**: the studs' 8 mm repetition in the heights over the top places the grid to a
//!    fraction of a millimetre and turns it to a fraction of a degree; the top's plane is
//!    refitted between the studs.
//! 5. **Refinement**: the depth a camera would read of the plate and its studs, pixel by
//!    pixel, against the still depth: pose and focal length moved to where they agree best.
//! 6. **Origin**: a square plate looks the same from four corners; the corner of stud cell
//!    (0, 0) is the one [`Corner`] names as seen in the image.

mod lattice;
mod outline;
mod plane;
mod refine;

use std::str::FromStr;

use glam::{DMat3, DVec2, DVec3};
use lego::Plate;
use lego::catalogue::STUD_PITCH;

use crate::camera::{Camera, Intrinsics, Pose};
use crate::frame::RgbdFrame;
use lattice::Sample;
use outline::PlaneFrame;
use plane::Plane;

/// The share of points by the plate's border that must read plate inside it and table outside
/// it for the studs to be counted from the border.
const SNAP_AGREEMENT: f64 = 0.7;

/// The studs' contrast below which they do not show (noise alone sums to about 0.01).
const MIN_CONTRAST: f64 = 0.05;

/// Points on each side of an edge for the edge to be judged when the studs are counted.
const SNAP_POINTS: usize = 50;

/// Still frames at a recording's start calibration reads, unless told otherwise: a second at
/// 10 frames/s, a third of one at 30 (the median of that many returns is steady).
pub const STILL_FRAMES: usize = 10;

/// The baseplate's thickness: the step from its top down to the table, metres.
const PLATE_STEP_M: f64 = 0.0032;

/// A corner of the plate as the image shows it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    /// Nearest the image's top-left.
    TopLeft,
    /// Nearest the image's top-right (the twin's default set-up puts cell (0, 0) there).
    TopRight,
    /// Nearest the image's bottom-left.
    BottomLeft,
    /// Nearest the image's bottom-right.
    BottomRight,
}

impl Corner {
    /// Every corner.
    pub const ALL: [Corner; 4] = [
        Corner::TopLeft,
        Corner::TopRight,
        Corner::BottomLeft,
        Corner::BottomRight,
    ];

    /// How far towards this image corner a pixel lies (larger is nearer).
    fn towards(self, (u, v): (f64, f64)) -> f64 {
        match self {
            Corner::TopLeft => -u - v,
            Corner::TopRight => u - v,
            Corner::BottomLeft => -u + v,
            Corner::BottomRight => u + v,
        }
    }
}

impl FromStr for Corner {
    type Err = String;

    fn from_str(s: &str) -> Result<Corner, String> {
        match s {
            "top-left" => Ok(Corner::TopLeft),
            "top-right" => Ok(Corner::TopRight),
            "bottom-left" => Ok(Corner::BottomLeft),
            "bottom-right" => Ok(Corner::BottomRight),
            _ => Err(format!(
                "`{s}` is no corner: top-left, top-right, bottom-left or bottom-right"
            )),
        }
    }
}

/// What calibration needs besides the frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CalibrateOptions {
    /// The plate's size.
    pub plate: Plate,
    /// The corner of stud cell (0, 0), as the image shows it.
    pub origin: Corner,
}

/// The calibration found, with how well it fits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibration {
    /// The camera, with the found pose and focal length.
    pub camera: Camera,
    /// The found focal length relative to the stated one.
    pub focal_scale: f64,
    /// RMS height of the points between the studs about the plate's plane, mm (depth noise
    /// and any warp of the plate).
    pub plane_rms_mm: f64,
    /// RMS disagreement between the still depth and the depth the found camera would read of
    /// the plate and its studs, mm, each pixel's counted up to three noise deviations: how well
    /// the lattice fits.
    pub lattice_rms_mm: f64,
    /// How clearly the studs repeat (0: not seen; about 0.5 for clean depth).
    pub lattice_contrast: f64,
    /// How many of the plate's four edges were in view.
    pub edges_seen: usize,
    /// Points on the plate's top that were used.
    pub plate_points: usize,
}

/// Per pixel, the median of the frames' depth returns (metres; 0 where fewer than a quarter
/// of the frames, or fewer than two of several, have one).
pub fn still_depth(frames: &[RgbdFrame], depth_unit_m: f64) -> Vec<f64> {
    let Some(first) = frames.first() else {
        return Vec::new();
    };
    let mut values = Vec::with_capacity(frames.len());
    (0..first.depth.len())
        .map(|i| {
            values.clear();
            values.extend(frames.iter().map(|f| f.depth[i]).filter(|&d| d > 0));
            // A dark table returns in some frames only; a quarter of them (two at least, of
            // several frames) still make a median steadier than one frame's return.
            if values.len() < frames.len().div_ceil(4).max(frames.len().min(2)) {
                return 0.0;
            }
            values.sort_unstable();
            let n = values.len();
            // An even count's median is the middle pair's mean: the upper one alone reads
            // every pixel deeper by half the gap between them, a bias the size of the noise
            // over the count.
            let middle = (f64::from(values[(n - 1) / 2]) + f64::from(values[n / 2])) / 2.0;
            middle * depth_unit_m
        })
        .collect()
}

/// Finds the camera → plate pose from still frames at the recording's start (the plate in
/// view, nothing moving), or says why not.
pub fn calibrate(
    frames: &[RgbdFrame],
    intrinsics: &Intrinsics,
    depth_unit_m: f64,
    options: &CalibrateOptions,
) -> Result<Calibration, String> {
    let depth = still_depth(frames, depth_unit_m);
    let mut k = *intrinsics;
    let mut found = fit(&depth, &k, options)?;
    // A focal length that is off scales the plate's points across the view: the studs'
    // period shows it; scale the focal length by it and fit again.
    for _ in 0..6 {
        if (found.1 - 1.0).abs() < 1e-4 {
            break;
        }
        k.fx *= found.1;
        k.fy *= found.1;
        found = fit(&depth, &k, options)?;
    }
    let (mut calibration, _) = found;
    let (camera, lattice_rms_mm) = refine::refined(&depth, &calibration.camera, options.plate);
    calibration.camera = camera;
    calibration.lattice_rms_mm = lattice_rms_mm;
    calibration.focal_scale = camera.intrinsics.fx / intrinsics.fx;
    Ok(calibration)
}

/// One fit of the still depth through intrinsics `k`, with the studs' period relative to a
/// pitch.
fn fit(
    depth: &[f64],
    k: &Intrinsics,
    options: &CalibrateOptions,
) -> Result<(Calibration, f64), String> {
    let points = camera_points(depth, k);
    if points.len() < 1000 {
        return Err(format!(
            "only {} pixels have depth in the still frames: is the plate in view?",
            points.len()
        ));
    }
    let typical_depth = median_depth(&points);
    let noise = 0.0015 + 0.004 * typical_depth.powi(2);
    let dominant = plane::dominant(&points, (2.0 * noise).max(0.003), 300)
        .ok_or("no plane in the depth: is the plate in view?")?;
    let top = plate_top(&points, dominant)?;
    let frame = PlaneFrame::on(&top);
    let size = DVec2::new(
        f64::from(options.plate.width),
        f64::from(options.plate.depth),
    ) * STUD_PITCH;
    let reach = size.length();
    let cell = outline::cell_size(typical_depth, k, top.normal());
    let near = near_top(&points, &top, &frame, reach);
    let placed = |outline: &outline::Outline| {
        let (d1, d2) = outline::axes(outline.angle);
        let corner = d1 * outline.corner.x + d2 * outline.corner.y;
        let samples = inside(&points, &top, &frame, outline.angle, corner, size);
        lattice::place(&samples, outline.angle, corner, 0.5f64.to_radians())
    };
    let first = outline::find(&near, size, cell, None).map(|outline| (outline, placed(&outline)));
    let (outline, coarse) = match first {
        Ok((outline, grid)) if grid.contrast >= MIN_CONTRAST => (outline, grid),
        _ => {
            // Where the view cuts the plate, the border's lines can mislead; the studs' own
            // repetition tells the edges' direction as well.
            let on_top: Vec<Sample> = near
                .iter()
                .filter(|(_, height)| *height > -PLATE_STEP_M / 2.0)
                .map(|&(at, height)| Sample { at, height })
                .collect();
            let angle = lattice::direction(&on_top);
            let outline = outline::find(&near, size, cell, Some(angle))?;
            (outline, placed(&outline))
        }
    };
    let (top, plane_rms_mm) = between_studs(&points, &top, &frame, &coarse, size)?;
    let frame = PlaneFrame::on(&top);
    let samples = inside(&points, &top, &frame, coarse.angle, coarse.corner, size);
    let grid = lattice::place(&samples, coarse.angle, coarse.corner, 0.1f64.to_radians());
    if grid.contrast < MIN_CONTRAST {
        return Err(format!(
            "the studs do not show in the depth (contrast {:.2}): the plate is too far or the depth too noisy",
            grid.contrast
        ));
    }
    let scale = lattice::pitch_scale(&samples, &grid);
    let grid = snap_to_edges(grid, &near_top(&points, &top, &frame, reach), size)?;
    let pose = origin_pose(&frame, &grid, size, k, options.origin);
    let calibration = Calibration {
        camera: Camera {
            intrinsics: *k,
            pose,
        },
        plane_rms_mm,
        lattice_rms_mm: f64::NAN,
        lattice_contrast: grid.contrast,
        edges_seen: outline.edges_seen,
        plate_points: samples.len(),
        focal_scale: 1.0,
    };
    Ok((calibration, scale))
}

/// The pose for each corner as the origin, in turns of a quarter anticlockwise from the
/// found one (for judging a calibration against a known camera whatever corner it was told).
pub fn corner_poses(calibration: &Calibration, plate: Plate) -> Vec<Pose> {
    let size = DVec2::new(f64::from(plate.width), f64::from(plate.depth)) * STUD_PITCH;
    corner_candidates(&calibration.camera.pose, size)
}

/// How far the `found` camera puts what the `truth` camera sees of the plate: for the plate's
/// centre and corners, the point the found camera reads from the pixel and depth the true
/// camera sees it at, against the point itself. The largest such displacement (mm, how far a
/// brick would be misplaced) and the angle between the two poses (degrees).
pub fn misplacement(found: &Camera, truth: &Camera, plate: Plate) -> (f64, f64) {
    let size = DVec2::new(f64::from(plate.width), f64::from(plate.depth)) * STUD_PITCH;
    let worst = [[0.5, 0.5], [0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]
        .iter()
        .filter_map(|[x, y]| {
            let p = DVec3::new(x * size.x, y * size.y, 0.0);
            let (u, v, depth) = truth.project(p)?;
            Some((found.unproject(u, v, depth) - p).length())
        })
        .fold(0.0, f64::max);
    (worst * 1e3, found.pose.angle_to(&truth.pose).to_degrees())
}

/// [`misplacement`] of the calibration's nearest corner pose to `truth` (the corner is the
/// user's choice: a square plate looks the same from all four).
pub fn misplacement_up_to_corner(
    calibration: &Calibration,
    truth: &Camera,
    plate: Plate,
) -> (f64, f64) {
    corner_poses(calibration, plate)
        .into_iter()
        .map(|pose| {
            let found = Camera {
                pose,
                ..calibration.camera
            };
            misplacement(&found, truth, plate)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("four corners")
}

/// The four poses of a square plate's frame with its origin at each corner, starting with
/// `base`'s own.
fn corner_candidates(base: &Pose, size: DVec2) -> Vec<Pose> {
    (0..4)
        .map(|quarter| {
            let (o, x, y) = turned_corner(quarter, size);
            let direction = |d: DVec3| base.rotation.transpose() * d;
            frame_pose(base.to_camera(o), direction(x), direction(y))
        })
        .collect()
}

/// The plate-frame origin and axes of the frame whose origin is the corner `quarter` turns
/// (anticlockwise from the plate's own) away, for a square plate of `size`.
fn turned_corner(quarter: usize, size: DVec2) -> (DVec3, DVec3, DVec3) {
    match quarter {
        0 => (DVec3::ZERO, DVec3::X, DVec3::Y),
        1 => (DVec3::new(size.x, 0.0, 0.0), DVec3::Y, -DVec3::X),
        2 => (DVec3::new(size.x, size.y, 0.0), -DVec3::X, -DVec3::Y),
        _ => (DVec3::new(0.0, size.y, 0.0), -DVec3::Y, DVec3::X),
    }
}

/// The camera → plate pose of a plate frame whose origin and axes are `origin`, `x`, `y` in
/// the camera frame.
fn frame_pose(origin: DVec3, x: DVec3, y: DVec3) -> Pose {
    let to_camera = DMat3::from_cols(x, y, x.cross(y));
    let rotation = to_camera.transpose();
    Pose {
        rotation,
        translation: -(rotation * origin),
    }
}

/// The camera-frame points of every pixel with depth.
fn camera_points(depth: &[f64], k: &Intrinsics) -> Vec<DVec3> {
    let width = k.width as usize;
    depth
        .iter()
        .enumerate()
        .filter(|(_, z)| **z > 0.0)
        .map(|(i, &z)| {
            let (u, v) = ((i % width) as f64, (i / width) as f64);
            DVec3::new((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z)
        })
        .collect()
}

fn median_depth(points: &[DVec3]) -> f64 {
    let mut z: Vec<f64> = points.iter().step_by(97).map(|p| p.z).collect();
    z.sort_by(f64::total_cmp);
    z[z.len() / 2]
}

/// The plate's top: the dominant plane if the table shows below it, else the plane the step
/// above it.
fn plate_top(points: &[DVec3], dominant: Plane) -> Result<Plane, String> {
    let count = |lo: f64, hi: f64| {
        points
            .iter()
            .filter(|p| (lo..hi).contains(&dominant.height(**p)))
            .count()
    };
    let above = count(0.0022, 0.0055);
    let below = count(-0.0045, -0.0022);
    if above <= below {
        return Ok(dominant);
    }
    Plane::fit(points.iter().filter(|p| {
        let h = dominant.height(**p);
        (PLATE_STEP_M - 0.0015..PLATE_STEP_M + 0.0025).contains(&h)
    }))
    .ok_or_else(|| "the plate's top could not be fitted".to_string())
}

/// The in-plane coordinates and heights of the points on the plate's top (its studs
/// included) and on the table around it: within `reach` of the plate's points' median (a
/// camera tilted far sees the table to the horizon).
fn near_top(points: &[DVec3], top: &Plane, frame: &PlaneFrame, reach: f64) -> Vec<(DVec2, f64)> {
    let near: Vec<(DVec2, f64)> = points
        .iter()
        .map(|p| (frame.coords(*p), top.height(*p)))
        .filter(|(_, h)| (-PLATE_STEP_M - 0.002..0.0036).contains(h))
        .collect();
    let mut on_top: Vec<DVec2> = near
        .iter()
        .filter(|(_, h)| *h > -PLATE_STEP_M / 2.0)
        .map(|(p, _)| *p)
        .collect();
    if on_top.is_empty() {
        return near;
    }
    let middle = |values: &mut Vec<f64>| {
        values.sort_by(f64::total_cmp);
        values[values.len() / 2]
    };
    let centre = DVec2::new(
        middle(&mut on_top.iter().map(|p| p.x).collect()),
        middle(&mut on_top.iter().map(|p| p.y).collect()),
    );
    on_top.clear();
    near.into_iter()
        .filter(|(p, _)| p.distance(centre) < reach)
        .collect()
}

/// The lattice moved by the whole number of pitches (up to a plate's length) along each edge
/// direction that best puts the plate's top inside its outline and the table outside, judged
/// at the edges whose both sides are in view: the phase places the grid only modulo a pitch,
/// an edge seen at a slant can be a few millimetres off, and where only one edge along a
/// direction shows, the outline can take its far side for its near one.
fn snap_to_edges(
    mut grid: lattice::Lattice,
    near: &[(DVec2, f64)],
    size: DVec2,
) -> Result<lattice::Lattice, String> {
    let (d1, d2) = outline::axes(grid.angle);
    let split = -PLATE_STEP_M / 2.0;
    for (d, across, length, width) in [(d1, d2, size.x, size.y), (d2, d1, size.y, size.x)] {
        let score = |k: i32| {
            let low = f64::from(k) * STUD_PITCH;
            let high = low + length;
            // Per edge: points a pitch inside it and two outside (the plate's far edge hides
            // the table behind it for up to a pitch), how many of each, and how many read as
            // the plate's top inside and as the table outside.
            let mut edges = [[0usize; 4]; 2];
            let beyond = 2.0 * STUD_PITCH;
            for (p, h) in near {
                let rel = *p - grid.corner;
                let (a, b) = (rel.dot(d), rel.dot(across));
                if !(0.0..width).contains(&b) {
                    continue;
                }
                let band = [
                    (
                        (low..low + STUD_PITCH).contains(&a),
                        (low - beyond..low).contains(&a),
                    ),
                    (
                        (high - STUD_PITCH..high).contains(&a),
                        (high..high + beyond).contains(&a),
                    ),
                ];
                for (edge, (inside, outside)) in edges.iter_mut().zip(band) {
                    if inside || outside {
                        let side = usize::from(outside);
                        edge[side] += 1;
                        edge[2 + side] += usize::from((*h > split) == inside);
                    }
                }
            }
            // An edge is judged only where both its sides are in view (where the view cuts
            // the plate, the inside alone would agree with any count), each side counting
            // the same however many points it has.
            let judged: Vec<f64> = edges
                .iter()
                .filter(|[inside, outside, ..]| *inside >= SNAP_POINTS && *outside >= SNAP_POINTS)
                .map(|[inside, outside, right_in, right_out]| {
                    (*right_in as f64 / *inside as f64 + *right_out as f64 / *outside as f64) / 2.0
                })
                .collect();
            judged.iter().sum::<f64>() / judged.len().max(1) as f64
        };
        let pitches = (length / STUD_PITCH).round() as i32;
        let (best, agreement) = (-pitches..=pitches)
            .map(|k| (k, score(k)))
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.abs().cmp(&a.0.abs())))
            .unwrap_or((0, 0.0));
        // Half the labels agree by chance; an edge seen agrees nine in ten.
        if agreement < SNAP_AGREEMENT {
            return Err(format!(
                "the plate's border and its studs disagree along one edge ({:.0} % of the \
                 points there agree): the studs cannot be counted from the edge",
                agreement * 100.0
            ));
        }
        grid.corner += d * (f64::from(best) * STUD_PITCH);
    }
    Ok(grid)
}

/// The points on the plate's top at least a stud pitch inside its outline.
fn inside(
    points: &[DVec3],
    top: &Plane,
    frame: &PlaneFrame,
    angle: f64,
    corner: DVec2,
    size: DVec2,
) -> Vec<Sample> {
    let (d1, d2) = outline::axes(angle);
    points
        .iter()
        .filter_map(|p| {
            let height = top.height(*p);
            let at = frame.coords(*p);
            let rel = at - corner;
            let (a, b) = (rel.dot(d1), rel.dot(d2));
            let inner = (STUD_PITCH..size.x - STUD_PITCH).contains(&a)
                && (STUD_PITCH..size.y - STUD_PITCH).contains(&b)
                && (-0.004..0.005).contains(&height);
            inner.then_some(Sample { at, height })
        })
        .collect()
}

/// The plate's top refitted through the points between the studs, and their RMS height
/// about it (mm).
fn between_studs(
    points: &[DVec3],
    top: &Plane,
    frame: &PlaneFrame,
    grid: &lattice::Lattice,
    size: DVec2,
) -> Result<(Plane, f64), String> {
    let (d1, d2) = outline::axes(grid.angle);
    let clear = |p: &DVec3| {
        let rel = frame.coords(*p) - grid.corner;
        let (a, b) = (rel.dot(d1), rel.dot(d2));
        let inside = (0.0..size.x).contains(&a) && (0.0..size.y).contains(&b);
        let to_stud = |s: f64| (s.rem_euclid(STUD_PITCH) - STUD_PITCH / 2.0).abs();
        let far = to_stud(a).hypot(to_stud(b)) > 0.0032;
        inside && far && (-0.004..0.004).contains(&top.height(*p))
    };
    let between: Vec<DVec3> = points.iter().filter(|p| clear(p)).copied().collect();
    let refitted = Plane::fit(between.iter()).ok_or("no plate top between the studs")?;
    let rms = (between
        .iter()
        .map(|p| refitted.height(*p).powi(2))
        .sum::<f64>()
        / between.len().max(1) as f64)
        .sqrt();
    Ok((refitted, rms * 1e3))
}

/// The pose whose plate frame has its origin at the image corner `origin` names.
fn origin_pose(
    frame: &PlaneFrame,
    grid: &lattice::Lattice,
    size: DVec2,
    k: &Intrinsics,
    origin: Corner,
) -> Pose {
    let (d1, d2) = outline::axes(grid.angle);
    let axis = |d: DVec2| frame.e1 * d.x + frame.e2 * d.y;
    let base = frame_pose(frame.point(grid.corner), axis(d1), axis(d2));
    let candidates = corner_candidates(&base, size);
    let pixel = |pose: &Pose| {
        let c = pose.to_camera(DVec3::ZERO);
        (k.fx * c.x / c.z + k.cx, k.fy * c.y / c.z + k.cy)
    };
    candidates
        .into_iter()
        .max_by(|a, b| {
            origin
                .towards(pixel(a))
                .total_cmp(&origin.towards(pixel(b)))
        })
        .expect("four corners")
}
