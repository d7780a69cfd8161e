//! Refining the calibration against the twin.
//!
//! A recording's calibration is off by a few millimetres and a fraction of a degree (a real
//! camera's is too), which at 0.5 m moves the rectified view by up to a stud: as much as the
//! difference between a candidate and its neighbour. So before reading any step the observed
//! view of a known state (the first keyframe: the plate as the plan so far has it) is
//! registered against the twin's render of that state through the calibration: both are
//! rectified over the plate and its surroundings, and the shift that best aligns their edges
//! (the magnitude of the luminance gradient after a 3x3 box blur; zero-mean normalised
//! cross-correlation over ±[`SEARCH_STUDS`] studs, refined to sub-pixel by a parabola through
//! the peak) is the part of the error that matters on the plate.
//! The corrected camera ([`Registration::corrected`]) is the calibration moved by minus that
//! shift: unprojecting through it puts what the camera saw where the twin would draw it.
//!
//! The baseplate's edge against the table anchors the shift (its studs alone repeat every
//! stud). Edges and not luminance: the twin draws its own plate and table, and a room's may be
//! lighter where the twin's is darker (a tan plate on a black table), which turns luminance's
//! correlation peak into a trough; an edge is an edge whichever side is lighter.

use glam::DVec3;
use lego::Plate;
use lego::catalogue::STUD_PITCH;
use rgbd::bag::ColourSensor;
use rgbd::{Camera, RgbdFrame};

use super::edges::{seen_cells, standardised_edges};
use super::view::{Crop, Grid};

/// Studs around the plate included in the registration (the table beyond its edge).
const MARGIN_STUDS: f64 = 3.0;
/// Pixels per stud of the registered views.
const PIXELS_PER_STUD: usize = 4;
/// The largest shift searched, studs.
pub const SEARCH_STUDS: usize = 2;

/// The shift between what a camera saw and the twin's render through the calibration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Registration {
    /// Where the observation shows a plate point minus where it is, along x and y, metres.
    pub shift: [f64; 2],
    /// The normalised correlation at the best shift, in [−1, 1].
    pub correlation: f32,
}

impl Registration {
    /// No correction.
    pub const IDENTITY: Registration = Registration {
        shift: [0.0, 0.0],
        correlation: 1.0,
    };

    /// `calibration` moved so that unprojecting through it undoes the shift.
    pub fn corrected(&self, calibration: &Camera) -> Camera {
        let mut camera = *calibration;
        camera.pose.translation -= DVec3::new(self.shift[0], self.shift[1], 0.0);
        camera
    }
}

/// Registers `observed` (a frame of the real camera) against `twin` (the twin's render of the
/// same state through `calibration`). With `colour` (the sensor whose colour was registered to
/// the observation's depth), only what that sensor sees is compared: beyond its view the
/// observation holds the border's colour carried outward, with none of the edges the twin
/// draws there.
pub fn register(
    observed: &RgbdFrame,
    twin: &RgbdFrame,
    calibration: &Camera,
    plate: Plate,
    colour: Option<&ColourSensor>,
) -> Registration {
    let side = (f64::from(plate.width.max(plate.depth)) + 2.0 * MARGIN_STUDS) as usize;
    let grid = Grid {
        min: [-MARGIN_STUDS, -MARGIN_STUDS],
        side: side * PIXELS_PER_STUD,
        pixels_per_stud: PIXELS_PER_STUD,
    };
    let seen = colour.map(|sensor| seen_cells(&grid, calibration, sensor));
    let edges = |frame: &RgbdFrame| {
        let (colour, ..) = grid.splat(frame, Crop::default(), calibration);
        standardised_edges(&colour, grid.side, seen.as_deref())
    };
    let (o, t) = (edges(observed), edges(twin));
    let n = grid.side as i64;
    let reach = (SEARCH_STUDS * PIXELS_PER_STUD) as i64;
    let width = 2 * reach + 1;
    // c[(dy + reach) * width + dx + reach] = mean over the overlap of o(p + d) · t(p).
    let mut c = vec![f32::MIN; (width * width) as usize];
    for dy in -reach..=reach {
        for dx in -reach..=reach {
            let mut sum = 0.0f64;
            let mut count = 0usize;
            for y in (-dy).max(0)..n.min(n - dy) {
                let (row_o, row_t) = (((y + dy) * n) as usize, (y * n) as usize);
                for x in (-dx).max(0)..n.min(n - dx) {
                    sum += f64::from(o[row_o + (x + dx) as usize] * t[row_t + x as usize]);
                    count += 1;
                }
            }
            c[((dy + reach) * width + dx + reach) as usize] = (sum / count.max(1) as f64) as f32;
        }
    }
    let best = (0..c.len())
        .max_by(|&a, &b| c[a].total_cmp(&c[b]))
        .expect("a search window");
    let (bx, by) = ((best as i64 % width), (best as i64 / width));
    let at = |x: i64, y: i64| c[(y * width + x) as usize];
    let refine = |minus: Option<f32>, centre: f32, plus: Option<f32>| match (minus, plus) {
        (Some(m), Some(p)) if m + p - 2.0 * centre < 0.0 => {
            (0.5 * (m - p) / (m + p - 2.0 * centre)).clamp(-0.5, 0.5)
        }
        _ => 0.0,
    };
    let centre = at(bx, by);
    let fx = refine(
        (bx > 0).then(|| at(bx - 1, by)),
        centre,
        (bx + 1 < width).then(|| at(bx + 1, by)),
    );
    let fy = refine(
        (by > 0).then(|| at(bx, by - 1)),
        centre,
        (by + 1 < width).then(|| at(bx, by + 1)),
    );
    let metres = STUD_PITCH / PIXELS_PER_STUD as f64;
    Registration {
        shift: [
            ((bx - reach) as f64 + f64::from(fx)) * metres,
            ((by - reach) as f64 + f64::from(fy)) * metres,
        ],
        correlation: centre,
    }
}

/// Image pixels searched around the guess in [`register_image`].
const IMAGE_REACH: i64 = 3;
/// The least normalised correlation at the best shift that [`register_image`] trusts.
const IMAGE_MIN_CORRELATION: f64 = 0.5;
/// Added to a pixel's sum of 8-bit channels before its chromaticity is taken
/// ([`register_image`]): the hue of a black brick is its noise.
const CHROMA_DARK: f64 = 30.0;

/// Where `observed` (a frame of the real camera, the whole image) shows what `twin` (the
/// twin's render of the same state through the calibration, the part of the image at `crop`)
/// shows, in image pixels: the shift `d` that best aligns their chromaticity (red and green
/// over the sum of the channels; the mean of the two channels' normalised cross-correlations
/// over whole pixels within [`IMAGE_REACH`] of `guess`, refined to sub-pixel by a parabola
/// through the peak), such that the observation shows at `u + d` what the twin shows at `u`.
/// In the image, not on the plate: the sensor reads each brick with its own depth offset,
/// which moves a brick's top on a rectified view but not in the image, and the calibration's
/// error varies over the plate (a turn, the focal length) where a window's part of the image
/// moves nearly as one. `None` where the correlation stays under
/// [`IMAGE_MIN_CORRELATION`] or peaks at the search's edge.
pub fn register_image(
    observed: &RgbdFrame,
    twin: &RgbdFrame,
    crop: Crop,
    guess: [f64; 2],
) -> Option<[f64; 2]> {
    // Chromaticity, not luminance: the room's light falls from another direction than the
    // twin's, and a shadow darkens a surface but leaves its hue; matched on luminance, a
    // tower's shaded top is taken a stud off.
    let chroma = |frame: &RgbdFrame, x: u32, y: u32| {
        let [r, g, b] = frame.colour_at(x, y).map(f64::from);
        let sum = r + g + b + CHROMA_DARK;
        [r / sum, g / sum]
    };
    let (gx, gy) = (guess[0].round() as i64, guess[1].round() as i64);
    let width = 2 * IMAGE_REACH + 1;
    // Each image's chromaticity once, not once per shift: the twin's crop, and the observed
    // pixels any shift reaches (their first column and row, and how many columns).
    let twin_chroma: Vec<[f64; 2]> = (0..twin.height)
        .flat_map(|y| (0..twin.width).map(move |x| (x, y)))
        .map(|(x, y)| chroma(twin, x, y))
        .collect();
    let reach = |offset: u32, guess: i64, size: u32, limit: u32| {
        let from = (i64::from(offset) + guess - IMAGE_REACH).clamp(0, i64::from(limit));
        let to = (i64::from(offset + size) + guess + IMAGE_REACH).clamp(0, i64::from(limit));
        (from, to)
    };
    let (x0, x1) = reach(crop.offset[0], gx, twin.width, observed.width);
    let (y0, y1) = reach(crop.offset[1], gy, twin.height, observed.height);
    let columns = x1 - x0;
    let observed_chroma: Vec<[f64; 2]> = (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| (x, y)))
        .map(|(x, y)| chroma(observed, x as u32, y as u32))
        .collect();
    let mut c = vec![f64::MIN; (width * width) as usize];
    for dy in -IMAGE_REACH..=IMAGE_REACH {
        for dx in -IMAGE_REACH..=IMAGE_REACH {
            let (sx, sy) = (gx + dx, gy + dy);
            let mut acc = [[0.0f64; 6]; 2];
            for y in 0..twin.height {
                let oy = i64::from(y + crop.offset[1]) + sy;
                if !(0..i64::from(observed.height)).contains(&oy) {
                    continue;
                }
                for x in 0..twin.width {
                    let ox = i64::from(x + crop.offset[0]) + sx;
                    if !(0..i64::from(observed.width)).contains(&ox) {
                        continue;
                    }
                    let o = observed_chroma[((oy - y0) * columns + ox - x0) as usize];
                    let t = twin_chroma[(y * twin.width + x) as usize];
                    for k in 0..2 {
                        let (o, t) = (o[k], t[k]);
                        let a = &mut acc[k];
                        a[0] += 1.0;
                        a[1] += o;
                        a[2] += t;
                        a[3] += o * o;
                        a[4] += t * t;
                        a[5] += o * t;
                    }
                }
            }
            let ncc = |a: &[f64; 6]| {
                let [n, so, st, soo, stt, sot] = *a;
                let cov = sot - so * st / n.max(1.0);
                let var = (soo - so * so / n.max(1.0)) * (stt - st * st / n.max(1.0));
                (var > 0.0).then(|| cov / var.sqrt())
            };
            if let (Some(a), Some(b)) = (ncc(&acc[0]), ncc(&acc[1])) {
                c[((dy + IMAGE_REACH) * width + dx + IMAGE_REACH) as usize] = (a + b) / 2.0;
            }
        }
    }
    let best = (0..c.len()).max_by(|&a, &b| c[a].total_cmp(&c[b]))?;
    let (bx, by) = (best as i64 % width, best as i64 / width);
    if c[best] < IMAGE_MIN_CORRELATION || [bx, by].iter().any(|&b| b == 0 || b == width - 1) {
        return None;
    }
    let at = |x: i64, y: i64| c[(y * width + x) as usize];
    let refine = |m: f64, centre: f64, p: f64| {
        let curve = m + p - 2.0 * centre;
        if curve < 0.0 {
            (0.5 * (m - p) / curve).clamp(-0.5, 0.5)
        } else {
            0.0
        }
    };
    let centre = at(bx, by);
    let fx = refine(at(bx - 1, by), centre, at(bx + 1, by));
    let fy = refine(at(bx, by - 1), centre, at(bx, by + 1));
    Some([
        (gx + bx - IMAGE_REACH) as f64 + fx,
        (gy + by - IMAGE_REACH) as f64 + fy,
    ])
}

/// `calibration` with its image moved by `shift` pixels ([`register_image`]): unprojecting the
/// observation through it puts what the camera saw where the twin draws it.
pub fn shifted_image(calibration: &Camera, shift: [f64; 2]) -> Camera {
    let mut camera = *calibration;
    camera.intrinsics.cx += shift[0];
    camera.intrinsics.cy += shift[1];
    camera
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::patch::{Surroundings, render_twin, twin_crop};
    use crate::training::dataset::{Moment, observe};
    use lego::{Brick, BrickKind, Colour, Orientation, Structure};
    use twin::render::{GBuffer, Renderer};
    use twin::{Lighting, SensorModel, SensorProfile, SimToReal};

    /// Where `camera` rectified through `calibration` shows the plate point `p`.
    fn seen_at(p: DVec3, real: &Camera, calibration: &Camera) -> DVec3 {
        let (u, v, depth) = real.project(p).expect("in front");
        let ray = calibration.ray_direction(u, v);
        // Intersect the calibrated ray with the plane z = p.z.
        let t = (p.z - calibration.pose.translation.z) / ray.z;
        let _ = depth;
        calibration.pose.translation + ray * t
    }

    /// The recording camera drawn around `calibration` with `seed` under the default profile,
    /// and its first frame of `structure` in the default world.
    fn observed_by(
        structure: &Structure,
        calibration: &Camera,
        seed: u64,
        renderer: &mut Renderer,
        g: &mut GBuffer,
    ) -> (SimToReal, RgbdFrame) {
        let room = twin::World::default().draw(structure.plate, 0);
        observed_in(&room, structure, calibration, seed, renderer, g)
    }

    /// [`observed_by`] in `room`.
    fn observed_in(
        room: &twin::world::Room,
        structure: &Structure,
        calibration: &Camera,
        seed: u64,
        renderer: &mut Renderer,
        g: &mut GBuffer,
    ) -> (SimToReal, RgbdFrame) {
        let profile = SensorProfile::default();
        let real = SimToReal::sample(&profile, calibration, &Lighting::nominal(), seed);
        let sensor = SensorModel::new(profile, seed);
        let start = Moment {
            index: 0,
            time_s: 0.0,
        };
        let frame = observe(structure, room, &real, &sensor, start, renderer, g);
        (real, frame)
    }

    #[test]
    fn a_window_registered_in_the_image_is_nearer_than_the_plate_wide_registration_leaves_it() {
        let plate = Plate::STANDARD;
        let calibration = Camera::default_for(plate);
        // A window off the plate's middle (a turn of the camera and its focal length move it
        // most there), with bricks in it.
        let origin = [8, 8];
        let brick = |kind, colour, x, y, ori| Brick::new(kind, colour, x, y, 1, ori);
        let structure = Structure::new(
            plate,
            vec![
                brick(BrickKind::B2x4, Colour::Red, 10, 10, Orientation::AlongX),
                brick(BrickKind::B2x2, Colour::Blue, 16, 14, Orientation::AlongY),
                brick(BrickKind::B1x6, Colour::Yellow, 11, 18, Orientation::AlongX),
            ],
        );
        let mut renderer = Renderer::new();
        let mut g = GBuffer::default();
        let (mut plate_wide, mut in_window) = (Vec::new(), Vec::new());
        for seed in 0..6 {
            let (real, observed) =
                observed_by(&structure, &calibration, seed, &mut renderer, &mut g);
            let twin = render_twin(
                &structure,
                &calibration,
                &Surroundings::default(),
                &mut renderer,
            );
            let registered =
                register(&observed, &twin, &calibration, plate, None).corrected(&calibration);
            let (window, crop) = twin_crop(
                &structure,
                &calibration,
                &Surroundings::default(),
                origin,
                &mut renderer,
            );
            let middle = DVec3::new(16.0 * STUD_PITCH, 16.0 * STUD_PITCH, 0.0);
            let (gu, gv, _) = registered.project(middle).unwrap();
            let (tu, tv, _) = calibration.project(middle).unwrap();
            let shift = register_image(&observed, &window, crop, [gu - tu, gv - tv])
                .expect("the window correlates");
            let local = shifted_image(&calibration, shift);
            for (x, y) in [
                (12.0, 12.0),
                (16.0, 16.0),
                (20.0, 12.0),
                (12.0, 20.0),
                (20.0, 20.0),
            ] {
                for layers in [0.0, 4.0] {
                    let p = DVec3::new(x * STUD_PITCH, y * STUD_PITCH, layers * 0.0096);
                    let error = |camera: &Camera| {
                        (seen_at(p, &real.camera, camera) - p).truncate().length()
                    };
                    plate_wide.push(error(&registered));
                    in_window.push(error(&local));
                }
            }
        }
        let worst = |e: &[f64]| e.iter().cloned().fold(0.0, f64::max);
        let mean = |e: &[f64]| e.iter().sum::<f64>() / e.len() as f64;
        let mm = |e: f64| e * 1e3;
        assert!(
            worst(&in_window) < 0.1 * STUD_PITCH && mean(&in_window) < 0.8 * mean(&plate_wide),
            "plate-wide: mean {:.2} mm worst {:.2} mm; in the window: mean {:.2} mm worst {:.2} mm",
            mm(mean(&plate_wide)),
            mm(worst(&plate_wide)),
            mm(mean(&in_window)),
            mm(worst(&in_window))
        );
    }

    #[test]
    fn registration_removes_most_of_the_calibration_error() {
        let room = twin::World::default().draw(Plate::STANDARD, 0);
        assert_registration_removes_most_of_the_calibration_error(&room);
    }

    #[test]
    fn registration_holds_on_a_plate_lighter_than_its_table() {
        // A tan plate on a black table, where the twin draws a dark grey plate on a light one.
        let mut room = twin::World::default().draw(Plate::STANDARD, 0);
        room.plate_albedo = glam::Vec3::new(0.78, 0.61, 0.34);
        room.table_albedo = glam::Vec3::splat(0.01);
        assert_registration_removes_most_of_the_calibration_error(&room);
    }

    /// Over six recording cameras around the calibration, the registered camera unprojects
    /// plate points within 0.3 stud of where they are, and nearer on average than the
    /// calibration does.
    fn assert_registration_removes_most_of_the_calibration_error(room: &twin::world::Room) {
        let plate = Plate::STANDARD;
        let calibration = Camera::default_for(plate);
        let structure = Structure::new(
            plate,
            vec![Brick::new(
                BrickKind::B2x4,
                Colour::Red,
                20,
                20,
                1,
                Orientation::AlongX,
            )],
        );
        let mut renderer = Renderer::new();
        let mut g = GBuffer::default();
        let (mut before, mut after) = (Vec::new(), Vec::new());
        for seed in 0..6 {
            let (real, observed) =
                observed_in(room, &structure, &calibration, seed, &mut renderer, &mut g);
            let twin = render_twin(
                &structure,
                &calibration,
                &Surroundings::default(),
                &mut renderer,
            );
            let corrected =
                register(&observed, &twin, &calibration, plate, None).corrected(&calibration);
            for p in [
                DVec3::new(0.19, 0.19, 0.0),
                DVec3::new(0.08, 0.3, 0.0),
                DVec3::new(0.3, 0.08, 0.0),
            ] {
                before.push(
                    (seen_at(p, &real.camera, &calibration) - p)
                        .truncate()
                        .length(),
                );
                after.push(
                    (seen_at(p, &real.camera, &corrected) - p)
                        .truncate()
                        .length(),
                );
            }
        }
        let worst = |e: &[f64]| e.iter().cloned().fold(0.0, f64::max);
        let mean = |e: &[f64]| e.iter().sum::<f64>() / e.len() as f64;
        assert!(
            worst(&after) < 0.3 * STUD_PITCH && mean(&after) < 0.7 * mean(&before),
            "error before: mean {:.2} mm worst {:.2} mm; after: mean {:.2} mm worst {:.2} mm",
            mean(&before) * 1e3,
            worst(&before) * 1e3,
            mean(&after) * 1e3,
            worst(&after) * 1e3
        );
    }

    #[test]
    fn a_camera_whose_colour_sensor_sees_less_than_depth_is_registered_as_if_aligned() {
        use rgbd::bag::register::register_colour;
        use twin::render::RenderOptions;
        use twin::{DemoOptions, Demonstration};
        let plate = Plate::STANDARD;
        let brick = |x, y| Brick::new(BrickKind::B2x4, Colour::Red, x, y, 1, Orientation::AlongX);
        let structure = Structure::new(plate, vec![brick(20, 20), brick(12, 40)]);
        // An L515's colour view, 12° narrower than its depth view: the plate's far rows and the
        // table beyond them hold the border's colour carried outward.
        let sensor = twin::recording::offset_colour_sensor(1280, 720);
        let mut renderer = Renderer::new();
        let mut g = GBuffer::default();
        let (mut aligned, mut registered) = (Vec::new(), Vec::new());
        for seed in 0..6 {
            let demo = Demonstration::new(
                &structure,
                DemoOptions {
                    seed,
                    ..DemoOptions::new(plate)
                },
            );
            let calibration = *demo.calibration();
            let real = demo.camera_at(0);
            let seen = demo.frame(0).rgbd;
            let colour =
                demo.colour_with(0, &sensor, &mut renderer, &mut g, RenderOptions::default());
            // Registered through the depth sensor's focal length as calibration finds it.
            let unaligned = RgbdFrame {
                colour: register_colour(&colour, &sensor, &seen.depth, &real.intrinsics),
                ..seen.clone()
            };
            let twin = render_twin(
                &structure,
                &calibration,
                &Surroundings::default(),
                &mut renderer,
            );
            for (frame, colour, errors) in [
                (&seen, None, &mut aligned),
                (&unaligned, Some(&sensor), &mut registered),
            ] {
                let corrected =
                    register(frame, &twin, &calibration, plate, colour).corrected(&calibration);
                for p in [
                    [8.0, 8.0],
                    [40.0, 8.0],
                    [24.0, 24.0],
                    [8.0, 40.0],
                    [40.0, 40.0],
                ] {
                    let p = DVec3::new(p[0] * STUD_PITCH, p[1] * STUD_PITCH, 0.0);
                    errors.push((seen_at(p, real, &corrected) - p).truncate().length());
                }
            }
        }
        let worst = |e: &[f64]| e.iter().cloned().fold(0.0, f64::max);
        let mean = |e: &[f64]| e.iter().sum::<f64>() / e.len() as f64;
        // About as well as colour aligned to depth (on average within a tenth of a stud), and
        // nowhere half a stud off, where a stud would be read as its neighbour.
        let (tenth, half) = (0.1 * STUD_PITCH, 0.5 * STUD_PITCH);
        assert!(
            mean(&registered) < mean(&aligned) + tenth && worst(&registered) < half,
            "registered colour: mean {:.2} mm, worst {:.2} mm; aligned: mean {:.2} mm, worst \
             {:.2} mm",
            mean(&registered) * 1e3,
            worst(&registered) * 1e3,
            mean(&aligned) * 1e3,
            worst(&aligned) * 1e3
        );
    }
}
