//! The plate's outline on its plane: which way its edges run and where they are, from where
//! the plate's top gives way to the table 3.2 mm below.

use glam::{DVec2, DVec3};

use super::plane::Plane;
use crate::camera::Intrinsics;

/// The outline's raster cell holds about this many pixels' footprint on the plane: one
/// pixel's depth is too noisy to tell plate from table at a metre, a few pixels' mean is not.
const PIXELS_PER_CELL: f64 = 4.0;

/// The smallest raster cell, metres.
const MIN_CELL: f64 = 0.002;

/// The raster's cell for a plane at `depth` metres whose normal (camera frame) is `normal`,
/// seen through `k`, metres.
pub(super) fn cell_size(depth: f64, k: &Intrinsics, normal: DVec3) -> f64 {
    let footprint = depth * depth / (k.fx * k.fy * normal.z.abs().max(0.2));
    (PIXELS_PER_CELL * footprint).sqrt().max(MIN_CELL)
}

/// Coordinates on the plate's plane: `origin + s · e1 + t · e2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct PlaneFrame {
    pub(super) origin: DVec3,
    pub(super) e1: DVec3,
    pub(super) e2: DVec3,
}

impl PlaneFrame {
    /// A frame on `plane` with `e1` along the camera's x axis.
    pub(super) fn on(plane: &Plane) -> PlaneFrame {
        let n = plane.normal();
        let e1 = (DVec3::X - n * n.x).normalize();
        PlaneFrame {
            origin: plane.on_axis(),
            e1,
            e2: n.cross(e1),
        }
    }

    /// In-plane coordinates of `p`.
    pub(super) fn coords(&self, p: DVec3) -> DVec2 {
        let d = p - self.origin;
        DVec2::new(d.dot(self.e1), d.dot(self.e2))
    }

    /// The point with in-plane coordinates `q`.
    pub(super) fn point(&self, q: DVec2) -> DVec3 {
        self.origin + self.e1 * q.x + self.e2 * q.y
    }
}

/// The plate's outline: its edges' direction and the extent it covers along them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Outline {
    /// The first edge direction's angle from `e1`, radians, in [0, π/2).
    pub(super) angle: f64,
    /// The plate's low corner along the two edge directions, metres.
    pub(super) corner: DVec2,
    /// How many of its four edges were seen.
    pub(super) edges_seen: usize,
}

/// The two edge directions at `angle` from `e1`.
pub(super) fn axes(angle: f64) -> (DVec2, DVec2) {
    let d1 = DVec2::new(angle.cos(), angle.sin());
    (d1, DVec2::new(-d1.y, d1.x))
}

/// Cells of the raster: where the plate's top is, where the table is, where nothing is known.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Seen {
    Unknown,
    Plate,
    Table,
}

/// Height above the plate's top below which a cell is the table's, metres: half the step.
const STEP_SPLIT: f64 = -0.0016;

/// Finds the outline of a plate `size` metres (along the first and second edge) from the
/// in-plane coordinates of points near its top and the table, each with its height above
/// the top, rastered in cells of `cell` metres; the edges run `along` that angle from `e1`
/// when it is known, else where the border's cells line up best.
pub(super) fn find(
    points: &[(DVec2, f64)],
    size: DVec2,
    cell: f64,
    along: Option<f64>,
) -> Result<Outline, String> {
    let boundary = boundary_points(points, cell);
    let plate: Vec<DVec2> = points
        .iter()
        .filter(|(_, h)| *h > STEP_SPLIT)
        .map(|(p, _)| *p)
        .collect();
    let plate = &plate[..];
    if boundary.len() < 40 {
        return Err(format!(
            "no edge between plate and table is in view ({} edge cells)",
            boundary.len()
        ));
    }
    let angle = match along {
        Some(angle) => angle.rem_euclid(std::f64::consts::FRAC_PI_2),
        None => edges_direction(&boundary, cell),
    };
    let (d1, d2) = axes(angle);
    let (c1, seen1) = low_edge(plate, &boundary, d1, size.x, cell)?;
    let (c2, seen2) = low_edge(plate, &boundary, d2, size.y, cell)?;
    Ok(Outline {
        angle,
        corner: DVec2::new(c1, c2),
        edges_seen: seen1 + seen2,
    })
}

/// Of the angles every half degree in [0, π/2), the one `score` rates highest.
pub(super) fn strongest_half_degree(score: impl Fn(f64) -> f64) -> f64 {
    highest((0..180).map(|i| f64::from(i) * 0.5f64.to_radians()), score)
}

/// Of `angles`, the one `score` rates highest (the last of equals), each scored once.
fn highest(angles: impl Iterator<Item = f64>, score: impl Fn(f64) -> f64) -> f64 {
    angles
        .map(|a| (a, score(a)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("angles")
        .0
}

/// The angle from `e1` in [0, π/2) along which the border's cells line up best.
fn edges_direction(boundary: &[DVec2], cell: f64) -> f64 {
    let score = |angle: f64| {
        let (d1, d2) = axes(angle);
        peakiness(boundary, d1, cell) + peakiness(boundary, d2, cell)
    };
    let coarse = strongest_half_degree(score);
    let fine = (-25..=25).map(|i| coarse + f64::from(i) * 0.02f64.to_radians());
    highest(fine, score).rem_euclid(std::f64::consts::FRAC_PI_2)
}

/// Where plate cells border table cells: the mean position of each such cell's points. A
/// cell is the plate's when its points' mean height is above half the step (one point's
/// depth is too noisy to tell far from the camera; a cell's mean is not).
fn boundary_points(points: &[(DVec2, f64)], cell: f64) -> Vec<DVec2> {
    let (lo, hi) = points.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), (p, _)| (lo.min(*p), hi.max(*p)),
    );
    if !lo.is_finite() {
        return Vec::new();
    }
    let dims = ((hi - lo) / cell).ceil().as_uvec2() + 1;
    let (w, h) = (dims.x as usize, dims.y as usize);
    if w * h > 4_000_000 {
        return Vec::new();
    }
    let mut counts = vec![0u32; w * h];
    let mut sums = vec![DVec2::ZERO; w * h];
    let mut heights = vec![0.0f64; w * h];
    for (p, height) in points {
        let q = ((*p - lo) / cell).as_uvec2();
        let i = q.y as usize * w + q.x as usize;
        counts[i] += 1;
        sums[i] += *p;
        heights[i] += height;
    }
    let seen: Vec<Seen> = counts
        .iter()
        .zip(&heights)
        .map(|(&n, &sum)| match n {
            0 => Seen::Unknown,
            n if sum / f64::from(n) > STEP_SPLIT => Seen::Plate,
            _ => Seen::Table,
        })
        .collect();
    let seen = majority(&seen, w, h);
    let plate_cells = largest_region(&seen, w, h);
    let mut out = Vec::new();
    for i in plate_cells {
        let (x, y) = (i % w, i / w);
        if x == 0 || y == 0 || x + 1 == w || y + 1 == h || counts[i] == 0 {
            continue;
        }
        // The mean of the cell's points, not the cell's centre: the raster's own
        // rows and diagonals would otherwise pull the edges' direction onto them.
        if [i - 1, i + 1, i - w, i + w]
            .iter()
            .any(|&j| seen[j] == Seen::Table)
        {
            out.push(sums[i] / f64::from(counts[i]));
        }
    }
    out
}

/// Each known cell takes the label most of its 3x3 neighbourhood has: noise that reads a
/// table point as the plate's (or back) leaves no false edges.
fn majority(seen: &[Seen], w: usize, h: usize) -> Vec<Seen> {
    let mut out = seen.to_vec();
    for y in 1..h.saturating_sub(1) {
        for x in 1..w.saturating_sub(1) {
            let i = y * w + x;
            if seen[i] == Seen::Unknown {
                continue;
            }
            let (mut plate, mut table) = (0, 0);
            for j in [
                i - w - 1,
                i - w,
                i - w + 1,
                i - 1,
                i,
                i + 1,
                i + w - 1,
                i + w,
                i + w + 1,
            ] {
                match seen[j] {
                    Seen::Plate => plate += 1,
                    Seen::Table => table += 1,
                    Seen::Unknown => {}
                }
            }
            out[i] = if plate > table {
                Seen::Plate
            } else if table > plate {
                Seen::Table
            } else {
                seen[i]
            };
        }
    }
    out
}

/// The cells of the largest 4-connected region of plate cells: the plate, without stray
/// cells on the table.
fn largest_region(seen: &[Seen], w: usize, h: usize) -> Vec<usize> {
    let mut region = vec![u32::MAX; seen.len()];
    let mut best: Vec<usize> = Vec::new();
    for start in 0..seen.len() {
        if seen[start] != Seen::Plate || region[start] != u32::MAX {
            continue;
        }
        let mut cells = vec![start];
        region[start] = start as u32;
        let mut next = 0;
        while next < cells.len() {
            let i = cells[next];
            next += 1;
            let (x, y) = (i % w, i / w);
            let neighbours = [
                (x > 0).then(|| i - 1),
                (x + 1 < w).then(|| i + 1),
                (y > 0).then(|| i - w),
                (y + 1 < h).then(|| i + w),
            ];
            for j in neighbours.into_iter().flatten() {
                if seen[j] == Seen::Plate && region[j] == u32::MAX {
                    region[j] = start as u32;
                    cells.push(j);
                }
            }
        }
        if cells.len() > best.len() {
            best = cells;
        }
    }
    best
}

/// How sharply `points` pile up along `direction` (sum of squared counts per bin): an edge
/// seen along it makes a tall bin.
fn peakiness(points: &[DVec2], direction: DVec2, cell: f64) -> f64 {
    let mut bins = std::collections::HashMap::<i64, u32>::new();
    for p in points {
        *bins
            .entry((p.dot(direction) / cell).floor() as i64)
            .or_default() += 1;
    }
    bins.values().map(|&c| f64::from(c) * f64::from(c)).sum()
}

/// The plate's low edge along `direction`: where boundary cells pile up in a line (an edge),
/// paired with the opposite edge `length` away when that shows too, else told apart from it by
/// which side the plate's top lies on. Returns it and how many of the two edges were seen.
fn low_edge(
    plate: &[DVec2],
    boundary: &[DVec2],
    direction: DVec2,
    length: f64,
    cell: f64,
) -> Result<(f64, usize), String> {
    let along: Vec<f64> = boundary.iter().map(|p| p.dot(direction)).collect();
    let min = along.iter().copied().fold(f64::INFINITY, f64::min);
    let bins =
        ((along.iter().copied().fold(f64::NEG_INFINITY, f64::max) - min) / cell) as usize + 1;
    let mut counts = vec![0u32; bins + 2];
    along
        .iter()
        .for_each(|s| counts[((s - min) / cell) as usize + 1] += 1);
    let smooth: Vec<u32> = (0..bins)
        .map(|i| counts[i] + counts[i + 1] + counts[i + 2])
        .collect();
    let enough = (0.15 * length / cell) as u32;
    let mut peaks: Vec<(u32, f64)> = (0..bins)
        .filter(|&i| {
            let c = smooth[i];
            c >= enough && (i == 0 || smooth[i - 1] <= c) && (i + 1 == bins || smooth[i + 1] < c)
        })
        .map(|i| {
            let centre = min + (i as f64 + 0.5) * cell;
            let near: Vec<f64> = along
                .iter()
                .copied()
                .filter(|s| (s - centre).abs() < 1.5 * cell)
                .collect();
            (
                smooth[i],
                near.iter().sum::<f64>() / near.len().max(1) as f64,
            )
        })
        .collect();
    peaks.sort_by_key(|p| std::cmp::Reverse(p.0));
    peaks.truncate(6);
    let pair = peaks
        .iter()
        .flat_map(|a| peaks.iter().map(move |b| (a, b)))
        .filter(|(a, b)| ((b.1 - a.1) - length).abs() < 0.012)
        .max_by_key(|(a, b)| a.0 + b.0);
    if let Some((low, high)) = pair {
        // Boundary cells lie half a cell inside the plate on both sides.
        let estimate = ((low.1 - cell / 2.0) + (high.1 + cell / 2.0 - length)) / 2.0;
        return Ok((estimate, 2));
    }
    let Some(&(_, edge)) = peaks.first() else {
        return Err(
            "neither edge of the plate along one of its directions is in view (two adjacent \
             sides of the plate must show their border with the table)"
                .into(),
        );
    };
    let on_side = |lo: f64, hi: f64| {
        plate
            .iter()
            .filter(|p| (lo..hi).contains(&p.dot(direction)))
            .count()
    };
    if on_side(edge, edge + length) >= on_side(edge - length, edge) {
        Ok((edge - cell / 2.0, 1))
    } else {
        Ok((edge + cell / 2.0 - length, 1))
    }
}
