//! The edges the plate-wide registration correlates, over the cells of its grid that the
//! colour sensor sees.

use glam::DVec3;
use lego::catalogue::STUD_PITCH;
use rgbd::Camera;
use rgbd::bag::ColourSensor;

use super::view::Grid;

/// Cells of the registration's grid this far from what the colour sensor does not see are
/// left out too: a cell's edge reads the cells two either side of it (the blur and the
/// gradient), and the calibration places the view's border within half a stud.
const UNSEEN_MARGIN_CELLS: usize = 2;

/// Per cell of `grid`, whether `sensor` sees the plate point there through `calibration`,
/// with [`UNSEEN_MARGIN_CELLS`] of margin.
pub(super) fn seen_cells(grid: &Grid, calibration: &Camera, sensor: &ColourSensor) -> Vec<bool> {
    let n = grid.side;
    let metres = STUD_PITCH / grid.pixels_per_stud as f64;
    let sees: Vec<bool> = (0..n * n)
        .map(|i| {
            let cell = [i % n, i / n].map(|c| c as f64 + 0.5);
            let p = DVec3::new(
                grid.min[0] * STUD_PITCH + cell[0] * metres,
                grid.min[1] * STUD_PITCH + cell[1] * metres,
                0.0,
            );
            sensor.sees(calibration.pose.to_camera(p))
        })
        .collect();
    let r = UNSEEN_MARGIN_CELLS;
    (0..n * n)
        .map(|i| {
            let (x, y) = (i % n, i / n);
            let rows = y.saturating_sub(r)..(y + r + 1).min(n);
            let columns = x.saturating_sub(r)..(x + r + 1).min(n);
            rows.into_iter()
                .all(|yy| columns.clone().all(|xx| sees[yy * n + xx]))
        })
        .collect()
}

/// The edges of a `[3, n, n]` colour grid: the magnitude of its luminance's gradient (central
/// differences after a 3x3 box blur, which keeps the sensor's pixel noise from reading as
/// edges; 0 on the border), shifted and scaled to mean 0 and variance 1 over the cells `seen`
/// (all where `None`), and 0 on the others, which then weigh nothing in a correlation.
pub(super) fn standardised_edges(colour: &[f32], n: usize, seen: Option<&[bool]>) -> Vec<f32> {
    let plane = n * n;
    let luma: Vec<f32> = (0..plane)
        .map(|i| 0.299 * colour[i] + 0.587 * colour[plane + i] + 0.114 * colour[2 * plane + i])
        .collect();
    let border = |i: usize| {
        let (x, y) = (i % n, i / n);
        x == 0 || y == 0 || x + 1 == n || y + 1 == n
    };
    let l: Vec<f32> = (0..plane)
        .map(|i| {
            if border(i) {
                return luma[i];
            }
            let row = |j: usize| luma[j - 1] + luma[j] + luma[j + 1];
            (row(i - n) + row(i) + row(i + n)) / 9.0
        })
        .collect();
    let mut edges: Vec<f32> = (0..plane)
        .map(|i| {
            if border(i) {
                return 0.0;
            }
            let (gx, gy) = (l[i + 1] - l[i - 1], l[i + n] - l[i - n]);
            (gx * gx + gy * gy).sqrt()
        })
        .collect();
    let seen = |i: usize| seen.is_none_or(|s| s[i]);
    let counted = (0..plane).filter(|&i| seen(i)).count().max(1) as f32;
    let mean = (0..plane)
        .filter(|&i| seen(i))
        .map(|i| edges[i])
        .sum::<f32>()
        / counted;
    let var = (0..plane)
        .filter(|&i| seen(i))
        .map(|i| (edges[i] - mean).powi(2))
        .sum::<f32>()
        / counted;
    let scale = 1.0 / var.sqrt().max(1e-6);
    for (i, v) in edges.iter_mut().enumerate() {
        *v = if seen(i) { (*v - mean) * scale } else { 0.0 };
    }
    edges
}
