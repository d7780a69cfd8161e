//! Refining the calibration against the twin.
//!
//! A recording's calibration is off by a few millimetres and a fraction of a degree (a real
//! camera's is too), which at 0.5 m moves the rectified view by up to a stud: as much as the
//! difference between a candidate and its neighbour. So before reading any step the observed
//! view of a known state (the first keyframe: the plate as the plan so far has it) is
//! registered against the twin's render of that state through the calibration: both are
//! rectified over the plate and its surroundings, and the shift that best aligns their
//! luminance (zero-mean normalised cross-correlation over ±[`SEARCH_STUDS`] studs, refined to
//! sub-pixel by a parabola through the peak) is the part of the error that matters on the plate.
//! The corrected camera ([`Registration::corrected`]) is the calibration moved by minus that
//! shift: unprojecting through it puts what the camera saw where the twin would draw it.
//!
//! The baseplate's dark edge against the light table anchors the shift (its studs alone repeat
//! every stud).

use glam::DVec3;
use lego::Plate;
use lego::catalogue::STUD_PITCH;
use twin::{Camera, RgbdFrame};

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
/// same state through `calibration`).
pub fn register(
    observed: &RgbdFrame,
    twin: &RgbdFrame,
    calibration: &Camera,
    plate: Plate,
) -> Registration {
    let side = (f64::from(plate.width.max(plate.depth)) + 2.0 * MARGIN_STUDS) as usize;
    let grid = Grid {
        min: [-MARGIN_STUDS, -MARGIN_STUDS],
        side: side * PIXELS_PER_STUD,
        pixels_per_stud: PIXELS_PER_STUD,
    };
    let luminance = |frame: &RgbdFrame| {
        let (colour, ..) = grid.splat(frame, Crop::default(), calibration);
        standardised(&colour, grid.side)
    };
    let (o, t) = (luminance(observed), luminance(twin));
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

/// The luminance of a `[3, n, n]` colour grid, shifted and scaled to mean 0 and variance 1.
fn standardised(colour: &[f32], n: usize) -> Vec<f32> {
    let plane = n * n;
    let mut l: Vec<f32> = (0..plane)
        .map(|i| 0.299 * colour[i] + 0.587 * colour[plane + i] + 0.114 * colour[2 * plane + i])
        .collect();
    let mean = l.iter().sum::<f32>() / plane as f32;
    let var = l.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / plane as f32;
    let scale = 1.0 / var.sqrt().max(1e-6);
    l.iter_mut().for_each(|v| *v = (*v - mean) * scale);
    l
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::{Moment, observe, render_twin};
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

    #[test]
    fn registration_removes_most_of_the_calibration_error() {
        let plate = Plate::STANDARD;
        let calibration = Camera::default_for(plate);
        let profile = SensorProfile::default();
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
            let real = SimToReal::sample(&profile, &calibration, &Lighting::nominal(), seed);
            let sensor = SensorModel::new(profile.clone(), seed);
            let start = Moment {
                index: 0,
                time_s: 0.0,
            };
            let observed = observe(&structure, &real, &sensor, start, &mut renderer, &mut g);
            let twin = render_twin(&structure, &calibration, &mut renderer);
            let corrected = register(&observed, &twin, &calibration, plate).corrected(&calibration);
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
}
