//! The stud lattice: the plate's studs stand 1.7 mm on an 8 mm grid, so the heights over the
//! plate's top repeat every 8 mm along both edges. The phase of that repetition places the
//! grid to a fraction of a millimetre; its strength, summed over the plate, peaks when the
//! grid's direction is right.

use glam::DVec2;
use lego::catalogue::STUD_PITCH;

use super::outline::{axes, strongest_half_degree};

/// Samples the direction search reads, at most (a sum over this many already peaks sharply).
const DIRECTION_SAMPLES: usize = 20_000;

/// A point on the plate's top: in-plane coordinates and height above the plane, metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Sample {
    pub(super) at: DVec2,
    pub(super) height: f64,
}

/// The grid found: its direction, its low corner, and how well it fits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Lattice {
    /// The first grid direction's angle from `e1`, radians.
    pub(super) angle: f64,
    /// The plate's low corner (in-plane coordinates), metres.
    pub(super) corner: DVec2,
    /// The repetition's amplitude relative to the heights' spread (0: no studs seen, about
    /// 0.5 for clean studs).
    pub(super) contrast: f64,
}

/// The fundamental of the heights along both grid directions at `angle` with period `pitch`,
/// measured from the in-plane point `corner`: complex sums `(re, im)` per direction, and the
/// heights' spread.
fn fundamentals(samples: &[Sample], angle: f64, corner: DVec2, pitch: f64) -> ([DVec2; 2], f64) {
    let (d1, d2) = axes(angle);
    let k = std::f64::consts::TAU / pitch;
    let mean = samples.iter().map(|s| s.height).sum::<f64>() / samples.len().max(1) as f64;
    let mut sums = [DVec2::ZERO; 2];
    let mut spread = 0.0;
    for s in samples {
        let h = s.height - mean;
        let rel = s.at - corner;
        for (sum, d) in sums.iter_mut().zip([d1, d2]) {
            let phase = k * rel.dot(d);
            *sum += DVec2::new(phase.cos(), -phase.sin()) * h;
        }
        spread += h.abs();
    }
    (sums, spread)
}

/// Places the grid near `angle` with its low corner near the in-plane point `corner` (within
/// ±4 mm: the phase tells the offset only modulo one pitch), turning it by up to `search`
/// radians.
pub(super) fn place(samples: &[Sample], angle: f64, corner: DVec2, search: f64) -> Lattice {
    let strength = |a: f64| {
        let ([s1, s2], _) = fundamentals(samples, a, corner, STUD_PITCH);
        s1.length() + s2.length()
    };
    let best = climb(angle, search / 8.0, 1e-5, strength);
    let ([s1, s2], spread) = fundamentals(samples, best, corner, STUD_PITCH);
    let (d1, d2) = axes(best);
    // Studs peak at half a pitch from the corner: the fundamental's phase there is −π.
    let offset = |s: DVec2| {
        let phase = s.y.atan2(s.x);
        let shift = -(phase + std::f64::consts::PI) / std::f64::consts::TAU;
        (shift - shift.round()) * STUD_PITCH
    };
    let corner = corner + d1 * offset(s1) + d2 * offset(s2);
    let n = samples.len().max(1) as f64;
    Lattice {
        angle: best,
        corner,
        contrast: (s1.length() + s2.length()) / 2.0 / n / (spread / n).max(1e-12),
    }
}

/// The grid's direction (angle from `e1` in [0, π/2)) where the studs repeat most strongly,
/// whatever the plate's border says: every half degree, then climbed.
pub(super) fn direction(samples: &[Sample]) -> f64 {
    let stride = samples.len().div_ceil(DIRECTION_SAMPLES).max(1);
    let few: Vec<Sample> = samples.iter().step_by(stride).copied().collect();
    let strength = |a: f64| {
        let ([s1, s2], _) = fundamentals(&few, a, DVec2::ZERO, STUD_PITCH);
        s1.length() + s2.length()
    };
    let coarse = strongest_half_degree(strength);
    climb(coarse, 0.25f64.to_radians(), 1e-4, strength).rem_euclid(std::f64::consts::FRAC_PI_2)
}

/// How much larger the grid's period looks than a stud pitch: the scale the camera's stated
/// focal length is off by, as far as the plate's points show it.
pub(super) fn pitch_scale(samples: &[Sample], lattice: &Lattice) -> f64 {
    let strength = |scale: f64| {
        let ([s1, s2], _) =
            fundamentals(samples, lattice.angle, lattice.corner, STUD_PITCH * scale);
        s1.length() + s2.length()
    };
    climb(1.0, 0.004, 1e-6, strength)
}

/// The value near `start` where `f` peaks: steps of `step`, halved whenever neither
/// neighbour is higher, down to `finest` (each value's `f` read once per step).
pub(super) fn climb(start: f64, mut step: f64, finest: f64, f: impl Fn(f64) -> f64) -> f64 {
    let mut best = (start, f(start));
    while step > finest {
        let higher = [best.0 - step, best.0 + step]
            .into_iter()
            .map(|v| (v, f(v)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("two neighbours");
        if higher.1 > best.1 {
            best = higher;
        } else {
            step /= 2.0;
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::climb;

    #[test]
    fn climbing_finds_a_peak_and_stops_where_nothing_rises() {
        let peak = climb(0.0, 1.0, 1e-6, |v| -(v - 0.3).powi(2));
        assert!((peak - 0.3).abs() < 1e-5, "{peak}");
        // Studs that do not show make every direction equally weak: the search must end.
        assert_eq!(climb(0.5, 1.0, 1e-6, |_| 0.0), 0.5);
    }
}
