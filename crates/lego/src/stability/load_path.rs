//! A proof that a new brick leaves a standing state standing, without solving the state's whole
//! force problem again.
//!
//! The force problem is linear. When the state before a step stands, some force distribution
//! within capacity balances it; adding a distribution that balances the new brick's weight alone,
//! made of pushes at contact points and of pulls no brick's bound lacks room for, gives one that
//! balances the new state within capacity: it stands too. Such an increment is found in two ways:
//! - **pushes**, from the top down: a brick with a load from above (a force at a point, the
//!   resultant of what reaches it) passes it on to the bodies below as pushes at its contact
//!   points, spread as a linearly varying pressure, when the point lies in the convex hull of
//!   those points; the plate takes whatever reaches it;
//! - **a programme over a region**: where a load lands outside a brick's hull (an overhang, a
//!   cantilever), the bricks it is stuck at and everything under them form a region, and the
//!   force problem of that region alone, loaded with what reaches it and bounded by what each of
//!   its bricks has left of its capacity, is solved.
//!
//! Each brick's utilisation in the distribution being built on is kept (from the last state
//! solved in full, plus what regions added; pushes add none). When neither way proves the step,
//! the caller solves the state in full, which alone can say that a state falls.
//!
//! Each brick's contact points are kept between steps: a brick's supports change only when a
//! brick is placed under it.

use std::collections::{BinaryHeap, HashMap, HashSet};
use std::rc::Rc;

use super::Analysis;
use super::model::{Contacts, Support, contact_points, convex_hull, footprint_centre};
use super::physics::{KNOB_CAPACITY_N, STANDARD_GRAVITY};
use super::solve::{OuterLoad, solve_increment};
use crate::{Brick, Occupancy};

/// Rounds of growing the region solved by a programme before the whole state is solved instead.
const REGION_ROUNDS: usize = 4;

/// How far outside a triangle (in barycentric share) a load point may lie and still count as in
/// it: the rounding of the load resultants, not a margin.
const INSIDE: f64 = 1e-9;

/// Rounds of dropping the contact points a linear pressure would pull at.
const PRESSURE_ROUNDS: usize = 6;

/// A vertical load on a brick from above: its total and its first moments about the plate origin.
#[derive(Clone, Copy, Default)]
struct Load {
    force: f64,
    moment_x: f64,
    moment_y: f64,
}

impl Load {
    fn add(&mut self, force: f64, [x, y]: [f64; 2]) {
        self.force += force;
        self.moment_x += force * x;
        self.moment_y += force * y;
    }

    /// The point the load's resultant acts at.
    fn centre(&self) -> [f64; 2] {
        [self.moment_x / self.force, self.moment_y / self.force]
    }
}

/// A contact point of a brick with a body below, and that body.
type Contact = ([f64; 2], Support);

/// Where a brick rests: its contact points with every body below, and the corners of their convex
/// hull, counter-clockwise.
struct Supports {
    points: Vec<Contact>,
    hull: Vec<Contact>,
}

impl Supports {
    /// Pushes at the contact points whose sum is the load `force` at `centre`: spread as a
    /// pressure varying linearly across the points (as under a rigid footing), over all of them
    /// or, where that would pull at some, over those left once the pulling ones are dropped (a
    /// few rounds); failing that, over the corners of a triangle of the hull. `None` when the
    /// centre lies outside the hull.
    fn pushes(&self, force: f64, centre: [f64; 2]) -> Option<Vec<(Contact, f64)>> {
        let mut pressed: Vec<Contact> = self.points.clone();
        for _ in 0..PRESSURE_ROUNDS {
            let Some(shares) = linear_pressure(&pressed, centre) else {
                break;
            };
            if shares.iter().all(|&share| share >= 0.0) {
                return Some(
                    pressed
                        .into_iter()
                        .zip(shares.into_iter().map(|s| force * s))
                        .collect(),
                );
            }
            pressed = pressed
                .into_iter()
                .zip(shares)
                .filter(|&(_, share)| share > 0.0)
                .map(|(contact, _)| contact)
                .collect();
        }
        let shares = barycentric(&self.hull, centre)?;
        Some(
            shares
                .into_iter()
                .map(|(corner, share)| (self.hull[corner], force * share))
                .collect(),
        )
    }

    /// `force` spread evenly over the contact points, whatever its centre.
    fn even(&self, force: f64) -> Vec<(Contact, f64)> {
        let share = force / self.points.len().max(1) as f64;
        self.points
            .iter()
            .map(|&contact| (contact, share))
            .collect()
    }
}

/// The proof along a plan: each brick's supports once known, and per brick the utilisation of
/// a distribution within capacity that balances the last state proven to stand.
pub(crate) struct LoadPaths {
    supports: Vec<Option<Rc<Supports>>>,
    scores: Vec<f64>,
}

/// What a sweep of pushes down from a new brick found.
struct Sweep {
    /// The loads that reached the bricks of the region, which pass them on by the programme.
    absorbed: HashMap<usize, Load>,
    /// The bricks outside the region that cannot pass their load on by pushes.
    stuck: Vec<usize>,
}

impl LoadPaths {
    /// A prover for a plan of `bricks` bricks.
    pub fn new(bricks: usize) -> Self {
        LoadPaths {
            supports: vec![None; bricks],
            scores: vec![0.0; bricks],
        }
    }

    /// Takes the utilisations of a state solved in full as the distribution to build on.
    pub fn solved(&mut self, analysis: &Analysis) {
        for (score, brick) in self.scores.iter_mut().zip(&analysis.bricks) {
            *score = brick.score;
        }
    }

    /// Whether the state of `bricks[..=k]` stands given that the state of `bricks[..k]` did:
    /// true when pushes, and where those do not do, a programme over the bricks under the ones
    /// they fail at, carry the weight of brick `k` to the plate within what the bricks have left.
    /// `occupancy` indexes the bricks up to `k`. False also for a brick placed under earlier
    /// bricks or into a filled cell (their contacts change; the full programme settles those).
    pub fn carries(&mut self, bricks: &[Brick], occupancy: &Occupancy, k: usize) -> bool {
        let brick = &bricks[k];
        let above = occupancy.in_footprint(brick, brick.z + 1);
        for &i in &above {
            self.supports[i] = None;
        }
        self.scores[k] = 0.0;
        let owns_every_cell = brick
            .cells()
            .all(|(x, y)| occupancy.at(x, y, brick.z) == Some(k));
        if !above.is_empty() || !owns_every_cell {
            return false;
        }
        let mut region: Vec<usize> = Vec::new();
        for _ in 0..REGION_ROUNDS {
            let sweep = self.sweep(bricks, occupancy, k, &region);
            if sweep.stuck.is_empty() {
                return region.is_empty() || self.solve_region(bricks, occupancy, &region, &sweep);
            }
            let grown = self.below_and_including(bricks, occupancy, &region, &sweep.stuck);
            if grown.len() == region.len() {
                return false;
            }
            region = grown;
        }
        false
    }

    /// Passes the weight of brick `k` down, layer by layer, as pushes, except through the bricks
    /// of `region` (sorted), which keep what reaches them. A brick that cannot pass its load on
    /// by pushes is noted, and its load spread over its supports evenly, to find what lies
    /// under it.
    fn sweep(
        &mut self,
        bricks: &[Brick],
        occupancy: &Occupancy,
        k: usize,
        region: &[usize],
    ) -> Sweep {
        let mut loads: HashMap<usize, Load> = HashMap::new();
        let mut pending = BinaryHeap::new();
        let mut weight = Load::default();
        weight.add(
            weight_in_capacities(&bricks[k]),
            footprint_centre(&bricks[k]),
        );
        loads.insert(k, weight);
        pending.push((bricks[k].z, k));
        let mut sweep = Sweep {
            absorbed: HashMap::new(),
            stuck: Vec::new(),
        };
        while let Some((_, i)) = pending.pop() {
            let load = loads.remove(&i).expect("a pending brick has a load");
            if load.force <= 0.0 {
                continue;
            }
            if region.binary_search(&i).is_ok() {
                sweep.absorbed.insert(i, load);
                continue;
            }
            let supports = self.supports(bricks, occupancy, i);
            let pushes = supports
                .pushes(load.force, load.centre())
                .unwrap_or_else(|| {
                    sweep.stuck.push(i);
                    supports.even(load.force)
                });
            for ((point, support), push) in pushes {
                if let Support::Brick(j) = support {
                    let entry = loads.entry(j).or_insert_with(|| {
                        pending.push((bricks[j].z, j));
                        Load::default()
                    });
                    entry.add(push, point);
                }
            }
        }
        sweep
    }

    /// `region` with the bricks `from` and every brick under them down to the plate, sorted.
    fn below_and_including(
        &mut self,
        bricks: &[Brick],
        occupancy: &Occupancy,
        region: &[usize],
        from: &[usize],
    ) -> Vec<usize> {
        let mut found: HashSet<usize> = region.iter().copied().collect();
        let mut queue: Vec<usize> = from.to_vec();
        while let Some(i) = queue.pop() {
            if !found.insert(i) {
                continue;
            }
            for (_, support) in &self.supports(bricks, occupancy, i).points {
                if let Support::Brick(j) = *support
                    && !found.contains(&j)
                {
                    queue.push(j);
                }
            }
        }
        let mut found: Vec<usize> = found.into_iter().collect();
        found.sort_unstable();
        found
    }

    /// Solves the programme of `region` for the loads the sweep left with its bricks, within
    /// what each has left of its capacity; on success the region's utilisations grow by what it
    /// added.
    fn solve_region(
        &mut self,
        bricks: &[Brick],
        occupancy: &Occupancy,
        region: &[usize],
        sweep: &Sweep,
    ) -> bool {
        let contacts = Contacts::among(bricks, occupancy, region);
        let loads: Vec<OuterLoad> = region
            .iter()
            .map(|&i| {
                let load = sweep.absorbed.get(&i).copied().unwrap_or_default();
                let [cx, cy] = footprint_centre(&bricks[i]);
                [
                    load.force,
                    load.moment_y - cy * load.force,
                    -(load.moment_x - cx * load.force),
                ]
            })
            .collect();
        let slack: Vec<f64> = region
            .iter()
            .map(|&i| (1.0 - self.scores[i]).max(0.0))
            .collect();
        match solve_increment(bricks, region, &contacts, &loads, &slack) {
            Ok(added) => {
                for (&i, added) in region.iter().zip(added) {
                    self.scores[i] += added;
                }
                true
            }
            Err(_) => false,
        }
    }

    /// Where brick `i` rests, found on first use.
    fn supports(&mut self, bricks: &[Brick], occupancy: &Occupancy, i: usize) -> Rc<Supports> {
        self.supports[i]
            .get_or_insert_with(|| Rc::new(supports(&bricks[i], occupancy)))
            .clone()
    }
}

/// A brick's weight in units of the knob capacity, as the programme counts it.
fn weight_in_capacities(brick: &Brick) -> f64 {
    brick.kind.mass_kg() * STANDARD_GRAVITY / KNOB_CAPACITY_N
}

/// The contact points of `brick` with every body below it, and their hull.
fn supports(brick: &Brick, occupancy: &Occupancy) -> Supports {
    let mut points = Vec::new();
    for cell @ (x, y) in brick.cells() {
        let support = match brick.z {
            1 => Some(Support::Plate),
            z => occupancy.at(x, y, z - 1).map(Support::Brick),
        };
        if let Some(support) = support {
            points.extend(
                contact_points(brick, cell)
                    .into_iter()
                    .map(|p| (p, support)),
            );
        }
    }
    let corners: Vec<[f64; 2]> = points.iter().map(|&(p, _)| p).collect();
    let hull = convex_hull(&corners)
        .into_iter()
        .map(|corner| {
            *points
                .iter()
                .find(|(p, _)| *p == corner)
                .expect("a hull corner is a contact point")
        })
        .collect();
    Supports { points, hull }
}

/// The shares `a + b·(x − x̄) + c·(y − ȳ)` of `points` that sum to 1 with their resultant at
/// `centre` (least squares over the points: a linear pressure); `None` when the points span no
/// area.
fn linear_pressure(points: &[Contact], centre: [f64; 2]) -> Option<Vec<f64>> {
    let n = points.len() as f64;
    let mean = points
        .iter()
        .fold([0.0, 0.0], |[x, y], (p, _)| [x + p[0] / n, y + p[1] / n]);
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for ([x, y], _) in points {
        let (dx, dy) = (x - mean[0], y - mean[1]);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    // The resultant's offset from the mean is Σ share·d = [sxx sxy; sxy syy]·(b, c), a = 1/n.
    let det = sxx * syy - sxy * sxy;
    if det <= 1e-12 * (sxx + syy).powi(2) {
        return None;
    }
    let (ox, oy) = (centre[0] - mean[0], centre[1] - mean[1]);
    let b = (syy * ox - sxy * oy) / det;
    let c = (sxx * oy - sxy * ox) / det;
    Some(
        points
            .iter()
            .map(|([x, y], _)| 1.0 / n + b * (x - mean[0]) + c * (y - mean[1]))
            .collect(),
    )
}

/// The shares of the corners of a triangle of `hull` (fanned from its first corner) whose
/// weighted sum is `point`; `None` when the point lies outside the hull or the hull has no area.
fn barycentric(hull: &[Contact], point: [f64; 2]) -> Option<[(usize, f64); 3]> {
    let [px, py] = point;
    let [ax, ay] = hull.first()?.0;
    (1..hull.len().saturating_sub(1)).find_map(|i| {
        let ([bx, by], [cx, cy]) = (hull[i].0, hull[i + 1].0);
        let area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
        let beta = ((px - ax) * (cy - ay) - (py - ay) * (cx - ax)) / area;
        let gamma = ((bx - ax) * (py - ay) - (by - ay) * (px - ax)) / area;
        let alpha = 1.0 - beta - gamma;
        (area > 0.0 && alpha >= -INSIDE && beta >= -INSIDE && gamma >= -INSIDE).then(|| {
            let [a, b, c] = [alpha, beta, gamma].map(|s| s.max(0.0));
            let total = a + b + c;
            [(0, a / total), (i, b / total), (i + 1, c / total)]
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BrickKind, Colour, Orientation, Plate, Structure};

    fn brick(kind: BrickKind, x: u32, y: u32, z: u32) -> Brick {
        Brick::new(kind, Colour::Red, x, y, z, Orientation::AlongX)
    }

    /// Whether the last brick of `bricks` is carried by pushes.
    fn last_carried(bricks: Vec<Brick>) -> bool {
        let n = bricks.len();
        let structure = Structure::new(Plate::STANDARD, bricks);
        let occupancy = Occupancy::of(&structure);
        LoadPaths::new(n).carries(&structure.bricks, &occupancy, n - 1)
    }

    /// Whether the last brick of `bricks` is carried once the state before it is solved in full.
    fn last_carried_after_solving(bricks: Vec<Brick>) -> bool {
        let n = bricks.len();
        let structure = Structure::new(Plate::STANDARD, bricks);
        let before = Structure::new(Plate::STANDARD, structure.bricks[..n - 1].to_vec());
        let mut paths = LoadPaths::new(n);
        paths.solved(&super::super::analyse(&before).unwrap());
        let occupancy = Occupancy::of(&structure);
        paths.carries(&structure.bricks, &occupancy, n - 1)
    }

    #[test]
    fn a_brick_over_its_supports_is_carried() {
        assert!(last_carried(vec![brick(BrickKind::B2x4, 0, 0, 1)]));
        assert!(last_carried(vec![
            brick(BrickKind::B2x4, 0, 0, 1),
            brick(BrickKind::B2x4, 4, 0, 1),
            brick(BrickKind::B2x4, 2, 0, 2),
        ]));
    }

    #[test]
    fn an_overhang_is_carried_by_its_region_within_capacity_only() {
        let overhang = vec![
            brick(BrickKind::B2x4, 0, 0, 1),
            brick(BrickKind::B2x4, 3, 0, 2),
        ];
        assert!(last_carried(overhang));
        // 1x8 bricks stacked flush on one 1x8 held by a single stud: nine stand, eleven do not
        // (the hand calculation of `tests/stability_examples.rs`).
        let lever = |count: u32| {
            let mut bricks = vec![Brick::new(
                BrickKind::B1x1,
                Colour::Red,
                5,
                5,
                1,
                Orientation::AlongY,
            )];
            bricks.extend((0..count).map(|k| brick(BrickKind::B1x8, 5, 5, 2 + k)));
            bricks
        };
        assert!(last_carried_after_solving(lever(9)));
        assert!(!last_carried_after_solving(lever(11)));
    }

    #[test]
    fn a_brick_under_an_earlier_one_or_floating_proves_nothing() {
        assert!(!last_carried(vec![
            brick(BrickKind::B2x4, 0, 0, 2),
            brick(BrickKind::B2x4, 0, 0, 1),
        ]));
        assert!(!last_carried(vec![brick(BrickKind::B2x4, 0, 0, 2)]));
    }

    #[test]
    fn shares_rebuild_the_point() {
        let hull: Vec<Contact> = [[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]]
            .map(|p| (p, Support::Plate))
            .to_vec();
        let point = [3.0, 1.5];
        let shares = barycentric(&hull, point).unwrap();
        let rebuilt = shares.iter().fold([0.0, 0.0], |[x, y], &(c, s)| {
            [x + s * hull[c].0[0], y + s * hull[c].0[1]]
        });
        assert!((rebuilt[0] - 3.0).abs() < 1e-12 && (rebuilt[1] - 1.5).abs() < 1e-12);
        assert!(barycentric(&hull, [4.5, 1.0]).is_none());
    }
}
