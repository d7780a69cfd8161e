//! Candidate ranking: the extractor's heads to a ranked list of candidate bricks.
//!
//! A candidate b = (position p, type, orientation, colour) scores
//!
//! f(b) = f_p(p; μ, Σ) · f_type(type) · f_ori(orientation) · f_colour(colour)
//!
//! where f_type, f_ori and f_colour are the extractor's softmax probabilities and f_p is the
//! paper's 3D Gaussian over the brick's position p = (x, y, z) (its minimum stud corner and layer,
//! as in the task JSON) around the predicted mean μ.
//!
//! # Σ
//! Σ = σ² I with σ = [`RankingConfig::sigma_base`] + ‖μ − round(μ)‖ (the Euclidean norm over
//! the three axes, in studs and layers). A μ on a lattice point is a confident prediction and
//! keeps the Gaussian narrow (σ = 0.25: the neighbours one stud away get e^−8 ≈ 3·10⁻⁴ of the
//! weight); a μ halfway between lattice points says the network cannot decide, and widens it (σ up
//! to 0.25 + √3/2 ≈ 1.12), so that both neighbours stay candidates for verification to decide.
//!
//! # Candidate set
//! Every plate cell within [`RankingConfig::radius_xy`] studs and layer within
//! [`RankingConfig::radius_z`] layers of round(μ) (clamped to the plate and to layer ≥ 1); a
//! candidate's whole footprint must lie on the plate. f_p is normalised over that neighbourhood so that the confidences of all candidates sum
//! to 1. A square brick (1x1, 2x2) has one candidate per position, `ori = 0`, with f_ori = 1: both
//! orientations are the same placement.

use lego::{Brick, BrickKind, Colour, Orientation, Plate};

use crate::extract::HeadOutputs;

/// Parameters of candidate ranking.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RankingConfig {
    /// σ of the position Gaussian when μ sits on a lattice point, in studs and layers.
    pub sigma_base: f32,
    /// Candidate positions reach this many studs from round(μ) along x and y.
    pub radius_xy: u32,
    /// Candidate positions reach this many layers from round(μ).
    pub radius_z: u32,
    /// How many candidates to keep.
    pub top_k: usize,
}

impl Default for RankingConfig {
    /// σ_base 0.25, ±2 studs, ±1 layer, the best 20 candidates.
    fn default() -> Self {
        RankingConfig {
            sigma_base: 0.25,
            radius_xy: 2,
            radius_z: 1,
            top_k: 20,
        }
    }
}

/// A candidate brick and its confidence f(b).
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// The brick (default task keys).
    pub brick: Brick,
    /// f(b); the confidences of all candidates in the neighbourhood sum to 1.
    pub confidence: f32,
}

impl RankingConfig {
    /// σ of the position Gaussian for a mean μ (the rule in the module documentation).
    pub fn sigma(&self, mu: [f32; 3]) -> f32 {
        let offset: f32 = mu.iter().map(|m| (m - m.round()).powi(2)).sum();
        self.sigma_base + offset.sqrt()
    }

    /// The best [`RankingConfig::top_k`] candidates, most confident first.
    ///
    /// `heads.position` is taken in the patch frame: `origin` is the plate cell of the patch's
    /// origin, added to μx and μy.
    pub fn rank(&self, heads: &HeadOutputs, origin: [u32; 2], plate: Plate) -> Vec<Candidate> {
        let mu = [
            heads.position[0] + origin[0] as f32,
            heads.position[1] + origin[1] as f32,
            heads.position[2],
        ];
        let positions = self.positions(mu, plate);
        let mut candidates = Vec::new();
        for (k, &kind) in BrickKind::ALL.iter().enumerate() {
            let orientations: &[(Orientation, f32)] = if kind.is_square() {
                &[(Orientation::AlongY, 1.0)]
            } else {
                &[
                    (Orientation::AlongY, heads.ori[0]),
                    (Orientation::AlongX, heads.ori[1]),
                ]
            };
            for &(ori, f_ori) in orientations {
                for (c, &colour) in Colour::ALL.iter().enumerate() {
                    let f_shape = heads.kind[k] * f_ori * heads.colour[c];
                    for &([x, y, z], f_p) in &positions {
                        let brick = Brick::new(kind, colour, x, y, z, ori);
                        if plate.contains(&brick) {
                            candidates.push(Candidate {
                                brick,
                                confidence: f_p * f_shape,
                            });
                        }
                    }
                }
            }
        }
        let keep = self.top_k.min(candidates.len());
        if keep < candidates.len() {
            candidates.select_nth_unstable_by(keep, |a, b| b.confidence.total_cmp(&a.confidence));
            candidates.truncate(keep);
        }
        candidates.sort_by(|a, b| b.confidence.total_cmp(&a.confidence));
        candidates
    }

    /// The plate cells and layers near round(μ) with the normalised Gaussian weight f_p of each.
    fn positions(&self, mu: [f32; 3], plate: Plate) -> Vec<([u32; 3], f32)> {
        let sigma = self.sigma(mu);
        let span = |centre: f32, radius: u32, lowest: i64, highest: i64| {
            let centre = (centre.round() as i64).clamp(lowest, highest);
            (centre - i64::from(radius)).max(lowest)..=(centre + i64::from(radius)).min(highest)
        };
        let (last_x, last_y) = (i64::from(plate.width) - 1, i64::from(plate.depth) - 1);
        let mut positions = Vec::new();
        for z in span(mu[2], self.radius_z, 1, i64::MAX) {
            for y in span(mu[1], self.radius_xy, 0, last_y) {
                for x in span(mu[0], self.radius_xy, 0, last_x) {
                    let p = [x as f32, y as f32, z as f32];
                    let d2: f32 = p.iter().zip(mu).map(|(a, b)| (a - b).powi(2)).sum();
                    let weight = (-d2 / (2.0 * sigma * sigma)).exp();
                    positions.push(([x as u32, y as u32, z as u32], weight));
                }
            }
        }
        let total: f32 = positions.iter().map(|(_, w)| w).sum();
        if total > 0.0 {
            for (_, w) in &mut positions {
                *w /= total;
            }
        }
        positions
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Heads that are sure of a 2x4 red brick along x, with μ as given.
    fn sure_heads(position: [f32; 3]) -> HeadOutputs {
        let one_hot = |n: usize, i: usize| (0..n).map(|j| if j == i { 1.0 } else { 0.0 }).collect();
        let kind = BrickKind::B2x4.index();
        HeadOutputs {
            kind: one_hot(BrickKind::ALL.len(), kind),
            ori: [0.0, 1.0],
            colour: one_hot(Colour::ALL.len(), Colour::Red.index()),
            position,
        }
    }

    #[test]
    fn sigma_grows_with_the_distance_of_mu_from_the_lattice() {
        let config = RankingConfig::default();
        assert!((config.sigma([3.0, 4.0, 1.0]) - 0.25).abs() < 1e-6);
        assert!((config.sigma([3.5, 4.0, 1.0]) - 0.75).abs() < 1e-6);
        assert!((config.sigma([2.5, 3.5, 1.5]) - (0.25 + 0.75f32.sqrt())).abs() < 1e-6);
    }

    #[test]
    fn a_confident_prediction_ranks_the_true_brick_first() {
        let heads = sure_heads([1.9, 3.1, 2.05]);
        let ranked = RankingConfig::default().rank(&heads, [10, 20], Plate::STANDARD);
        let best = &ranked[0].brick;
        let expected = Brick::new(BrickKind::B2x4, Colour::Red, 12, 23, 2, Orientation::AlongX);
        assert!(best.same_placement(&expected), "{best:?}");
        assert!(ranked[0].confidence > 0.5, "{}", ranked[0].confidence);
        assert!(ranked[0].confidence > 5.0 * ranked[1].confidence);
        assert!(
            ranked
                .windows(2)
                .all(|w| w[0].confidence >= w[1].confidence)
        );
    }

    #[test]
    fn a_halfway_mean_keeps_both_neighbours_close() {
        let heads = sure_heads([2.5, 3.0, 1.0]);
        let ranked = RankingConfig::default().rank(&heads, [0, 0], Plate::STANDARD);
        let xs: Vec<u32> = ranked[..2].iter().map(|c| c.brick.x).collect();
        assert!(xs.contains(&2) && xs.contains(&3), "{xs:?}");
        let ratio = ranked[1].confidence / ranked[0].confidence;
        assert!(ratio > 0.99, "{ratio}");
    }

    #[test]
    fn confidences_sum_to_one_and_candidates_stay_on_the_plate() {
        // Uniform heads near the plate's far corner: many candidates would overhang.
        let heads = HeadOutputs {
            kind: vec![1.0 / 8.0; BrickKind::ALL.len()],
            ori: [0.5, 0.5],
            colour: vec![1.0 / 11.0; Colour::ALL.len()],
            position: [46.2, 45.7, 0.6],
        };
        let config = RankingConfig {
            top_k: usize::MAX,
            ..RankingConfig::default()
        };
        let ranked = config.rank(&heads, [0, 0], Plate::STANDARD);
        assert!(ranked.iter().all(|c| Plate::STANDARD.contains(&c.brick)));
        assert!(ranked.iter().all(|c| c.brick.z >= 1));
        // Bricks that fit everywhere near the corner (1x1, every colour) carry f_type of the total
        // and their positions are all on the plate: their share is exactly f_type.
        let one_by_one: f32 = ranked
            .iter()
            .filter(|c| c.brick.kind == BrickKind::B1x1)
            .map(|c| c.confidence)
            .sum();
        assert!((one_by_one - 1.0 / 8.0).abs() < 1e-4, "{one_by_one}");
        let total: f32 = ranked.iter().map(|c| c.confidence).sum();
        assert!(total < 1.0 + 1e-4);
    }

    #[test]
    fn square_bricks_have_one_orientation() {
        let mut heads = sure_heads([5.0, 5.0, 1.0]);
        heads.kind = BrickKind::ALL
            .iter()
            .map(|&k| if k == BrickKind::B2x2 { 1.0 } else { 0.0 })
            .collect();
        let ranked = RankingConfig::default().rank(&heads, [0, 0], Plate::STANDARD);
        let squares: Vec<&Candidate> = ranked
            .iter()
            .filter(|c| c.brick.kind == BrickKind::B2x2 && c.brick.colour == Colour::Red)
            .filter(|c| (c.brick.x, c.brick.y, c.brick.z) == (5, 5, 1))
            .collect();
        assert_eq!(squares.len(), 1);
        assert_eq!(squares[0].brick.ori, Orientation::AlongY);
        assert!(squares[0].confidence > 0.9);
    }
}
