//! The plate's plane in the camera frame: a robust fit of the still depth.

use glam::{DMat3, DVec3};

/// A plane in the camera frame, written as depth over the image plane: `z = a x + b y + c`
/// (a plate seen from above is never edge-on, so depth is a function of x and y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Plane {
    a: f64,
    b: f64,
    c: f64,
}

impl Plane {
    /// The plane through three points, if they span one that is not edge-on.
    fn through(p: DVec3, q: DVec3, r: DVec3) -> Option<Plane> {
        let n = (q - p).cross(r - p);
        if n.z.abs() < 1e-9 || n.length() < 1e-9 {
            return None;
        }
        let (a, b) = (-n.x / n.z, -n.y / n.z);
        Some(Plane {
            a,
            b,
            c: p.z - a * p.x - b * p.y,
        })
    }

    /// The least-squares plane through `points`, if they span one.
    pub(super) fn fit<'a>(points: impl Iterator<Item = &'a DVec3>) -> Option<Plane> {
        let (mut m, mut rhs, mut n) = (DMat3::ZERO, DVec3::ZERO, 0usize);
        for p in points {
            let row = DVec3::new(p.x, p.y, 1.0);
            m += DMat3::from_cols(row * row.x, row * row.y, row * row.z);
            rhs += row * p.z;
            n += 1;
        }
        if n < 3 || m.determinant().abs() < 1e-18 {
            return None;
        }
        let [a, b, c] = (m.inverse() * rhs).to_array();
        Some(Plane { a, b, c })
    }

    /// The unit normal pointing towards the camera.
    pub(super) fn normal(&self) -> DVec3 {
        DVec3::new(self.a, self.b, -1.0).normalize()
    }

    /// Height of `p` above the plane (towards the camera), metres.
    pub(super) fn height(&self, p: DVec3) -> f64 {
        (self.a * p.x + self.b * p.y + self.c - p.z)
            / (self.a * self.a + self.b * self.b + 1.0).sqrt()
    }

    /// The point of the plane on the camera's optical axis.
    pub(super) fn on_axis(&self) -> DVec3 {
        DVec3::new(0.0, 0.0, self.c)
    }
}

/// A small counter-based generator, so that a fit is the same every time.
struct Draws(u64);

impl Draws {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) % n as u64) as usize
    }
}

/// The plane most of `points` lie on (RANSAC over `iterations` triples, inliers within
/// `threshold` metres), refined by least squares on its inliers.
pub(super) fn dominant(points: &[DVec3], threshold: f64, iterations: usize) -> Option<Plane> {
    if points.len() < 3 {
        return None;
    }
    let mut draws = Draws(0x5EED);
    let sample: Vec<&DVec3> = points
        .iter()
        .step_by((points.len() / 4000).max(1))
        .collect();
    let mut best: Option<(usize, Plane)> = None;
    for _ in 0..iterations {
        let [p, q, r] = [(); 3].map(|_| *sample[draws.below(sample.len())]);
        let Some(plane) = Plane::through(p, q, r) else {
            continue;
        };
        let inliers = sample
            .iter()
            .filter(|s| plane.height(***s).abs() < threshold)
            .count();
        if best.is_none_or(|(n, _)| inliers > n) {
            best = Some((inliers, plane));
        }
    }
    let (_, mut plane) = best?;
    for band in [threshold, threshold * 0.6] {
        plane = Plane::fit(points.iter().filter(|p| plane.height(**p).abs() < band))?;
    }
    Some(plane)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tilted_plane_is_found_among_outliers() {
        let truth = Plane {
            a: 0.3,
            b: -0.2,
            c: 0.5,
        };
        let mut points = Vec::new();
        for i in 0..60 {
            for j in 0..60 {
                let (x, y) = (i as f64 * 0.005 - 0.15, j as f64 * 0.005 - 0.15);
                let z = 0.3 * x - 0.2 * y + 0.5;
                points.push(DVec3::new(
                    x,
                    y,
                    if (i * j) % 7 == 0 { z - 0.05 } else { z },
                ));
            }
        }
        let found = dominant(&points, 0.003, 100).unwrap();
        assert!((found.normal() - truth.normal()).length() < 1e-6);
        assert!(
            (found.height(DVec3::new(0.0, 0.0, 0.49)) - 0.01 * truth.normal().z.abs()).abs() < 1e-3
        );
    }
}
