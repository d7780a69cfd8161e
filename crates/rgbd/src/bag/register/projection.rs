//! Where each depth pixel's point lands in the colour sensor's image.

use glam::DVec3;

use super::ColourSensor;
use crate::camera::{DEPTH_UNIT_M, Intrinsics};

/// Where the pixels of a depth image land in a colour sensor's image (colour pixels).
///
/// A pixel is registered through the mean of the depth returns around it (5 x 5): through its
/// own return, a dropout or a flying pixel at a brick's edge would move its colour by the
/// parallax between the edge's two sides, by another amount each frame, which reads as motion.
/// A pixel with no return around it takes the depth of the nearest one to its left in its row
/// (or the frame's mean depth), so the plate's colour stays where depth drops out.
pub(super) struct Projection<'a> {
    sensor: &'a ColourSensor,
    depth_k: &'a Intrinsics,
    /// Per pixel, the depth it is registered through (0: none near it), metres.
    steady: Vec<f64>,
    /// The frame's mean return, metres.
    mean: f64,
    /// A depth pixel's point is z (x_n, y_n, 1), so in the colour sensor it is
    /// z (x_n R₀ + y_n R₁ + R₂) + t: per column x_n R₀.
    columns: Vec<DVec3>,
}

impl Projection<'_> {
    /// The projection of `depth` (a depth image of `depth_k` intrinsics) into `sensor`.
    pub(super) fn new<'a>(
        sensor: &'a ColourSensor,
        depth: &[u16],
        depth_k: &'a Intrinsics,
    ) -> Projection<'a> {
        let w = depth_k.width as usize;
        Projection {
            sensor,
            depth_k,
            steady: mean_of_neighbours(depth, w, depth_k.height as usize),
            mean: mean_return(depth),
            columns: (0..w)
                .map(|u| sensor.rotation.x_axis * ((u as f64 - depth_k.cx) / depth_k.fx))
                .collect(),
        }
    }

    /// Where row `v`'s pixels land: `each` hears of every pixel's column and its point, but
    /// for a point behind the colour sensor.
    pub(super) fn row(&self, v: usize, mut each: impl FnMut(usize, [f64; 2])) {
        let (sensor, w) = (self.sensor, self.columns.len());
        // Per row: y_n R₁ + R₂.
        let row = sensor.rotation.y_axis * ((v as f64 - self.depth_k.cy) / self.depth_k.fy)
            + sensor.rotation.z_axis;
        let mut last = self.mean;
        for (u, (&z, column)) in self.steady[v * w..(v + 1) * w]
            .iter()
            .zip(&self.columns)
            .enumerate()
        {
            if z > 0.0 {
                last = z;
            }
            if let Some(centre) = sensor.pixel_of((row + *column) * last + sensor.translation) {
                each(u, centre);
            }
        }
    }
}

/// How far around a pixel the depth it is registered through is averaged, pixels (a 5 x 5
/// window).
const DEPTH_WINDOW_RADIUS: usize = 2;

/// Per pixel, the mean of the depth returns (non-zero counts) within [`DEPTH_WINDOW_RADIUS`]
/// of it, metres; 0 where none returns. Over a plane the mean is the centre's depth; across a
/// step it lies between the two sides and moves by a share of the step when one return drops
/// out, where a median or a nearest return jumps from one side to the other.
fn mean_of_neighbours(depth: &[u16], w: usize, h: usize) -> Vec<f64> {
    // Summed-area tables of the returns' counts and their number, one row and column of zeros
    // first.
    let mut sums = vec![0u64; (w + 1) * (h + 1)];
    let mut returns = vec![0u32; (w + 1) * (h + 1)];
    for v in 0..h {
        let (mut row_sum, mut row_returns) = (0u64, 0u32);
        for u in 0..w {
            let d = depth[v * w + u];
            row_sum += u64::from(d);
            row_returns += u32::from(d > 0);
            let i = (v + 1) * (w + 1) + u + 1;
            sums[i] = sums[i - w - 1] + row_sum;
            returns[i] = returns[i - w - 1] + row_returns;
        }
    }
    let r = DEPTH_WINDOW_RADIUS;
    let mut out = vec![0.0; w * h];
    for v in 0..h {
        let (y0, y1) = (v.saturating_sub(r), (v + r + 1).min(h));
        for u in 0..w {
            let (x0, x1) = (u.saturating_sub(r), (u + r + 1).min(w));
            let corners = [
                y1 * (w + 1) + x1,
                y0 * (w + 1) + x0,
                y0 * (w + 1) + x1,
                y1 * (w + 1) + x0,
            ];
            let n = returns[corners[0]] + returns[corners[1]]
                - returns[corners[2]]
                - returns[corners[3]];
            if n > 0 {
                let sum = sums[corners[0]] + sums[corners[1]] - sums[corners[2]] - sums[corners[3]];
                out[v * w + u] = sum as f64 / f64::from(n) * DEPTH_UNIT_M;
            }
        }
    }
    out
}

fn mean_return(depth: &[u16]) -> f64 {
    let (sum, n) = depth
        .iter()
        .filter(|&&d| d > 0)
        .fold((0u64, 0u64), |(s, n), &d| (s + u64::from(d), n + 1));
    if n == 0 {
        1.0
    } else {
        sum as f64 / n as f64 * DEPTH_UNIT_M
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn over_a_plane_the_mean_is_the_pixels_own_depth() {
        let (w, h) = (12, 9);
        let depth: Vec<u16> = (0..w * h)
            .map(|i| (2000 + 7 * (i % w) + 3 * (i / w)) as u16)
            .collect();
        let mean = mean_of_neighbours(&depth, w, h);
        for v in 2..h - 2 {
            for u in 2..w - 2 {
                let own = f64::from(depth[v * w + u]) * DEPTH_UNIT_M;
                assert!((mean[v * w + u] - own).abs() < 1e-9, "({u}, {v})");
            }
        }
    }

    #[test]
    fn across_a_step_a_dropout_moves_the_depth_by_a_share_of_the_step() {
        // A 3-layer step (29 mm) between columns 5 and 6.
        let (w, h) = (12, 9);
        let step: Vec<u16> = (0..w * h)
            .map(|i| if i % w < 6 { 1820 } else { 1936 })
            .collect();
        let mut dropped = step.clone();
        dropped[4 * w + 5] = 0;
        let (a, b) = (
            mean_of_neighbours(&step, w, h),
            mean_of_neighbours(&dropped, w, h),
        );
        let step_m = 116.0 * DEPTH_UNIT_M;
        for u in 3..9 {
            let i = 4 * w + u;
            assert!((a[i] - b[i]).abs() < step_m / 10.0, "column {u}");
        }
    }
}
