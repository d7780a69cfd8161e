//! Random plans as people build them: walls, towers, overhangs and bridges of the paper's seven
//! bricks in every colour, each brick pressed down onto what is under it, every plan buildable
//! top-down by one arm and standing in every state ([`validate`](crate::validate)). The same
//! seed gives the same plan.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::{Brick, BrickKind, Colour, Occupancy, Orientation, Plate, Structure};

/// What to generate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GenerateOptions {
    /// Bricks in the plan (at least 1).
    pub bricks: usize,
    /// The most layers it may reach (at least 1).
    pub max_layers: u32,
    /// The plate.
    pub plate: Plate,
    /// The stud cells a brick may cover, `[x_min, x_end)` on both axes: by default studs 12–35,
    /// where a camera above the plate's centre sees them, as the examples keep to.
    pub area: (u32, u32),
}

impl Default for GenerateOptions {
    fn default() -> Self {
        GenerateOptions {
            bricks: 12,
            max_layers: 10,
            plate: Plate::STANDARD,
            area: (12, 36),
        }
    }
}

/// Why no plan came out.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum GenerateError {
    /// The options ask for nothing or for what does not fit.
    #[error("cannot generate: {0}")]
    Options(String),
    /// No brick could be added that keeps the plan valid.
    #[error(
        "no valid brick could follow step {placed} of {wanted} within the area and layers given"
    )]
    Stuck {
        /// Bricks placed.
        placed: usize,
        /// Bricks asked for.
        wanted: usize,
    },
}

/// How a brick is placed, as a person building goes about it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Move {
    /// Beside the brick before, along its long side, in its layer or pressed down (a wall).
    Continue,
    /// On top of an earlier brick, over it (a tower).
    Stack,
    /// On top of an earlier brick, shifted along its long side (an overhang, a step).
    Overhang,
    /// Anywhere in the area, pressed down onto what is there (a bridge where it spans two).
    Anywhere,
}

/// Candidates tried per brick before giving up.
const ATTEMPTS: usize = 400;

/// The colours drawn: the palette but for BrickGPT's medium lime, which no example uses.
fn colours() -> Vec<Colour> {
    Colour::ALL
        .into_iter()
        .filter(|&c| c != Colour::MediumLime)
        .collect()
}

/// A random valid plan from `seed`.
pub fn random_plan(seed: u64, options: &GenerateOptions) -> Result<Structure, GenerateError> {
    build(&mut ChaCha8Rng::seed_from_u64(seed), options)
}

/// A random valid plan from `seed` whose number of bricks is drawn from `bricks` (inclusive) with
/// the same seed (`options.bricks` is ignored).
pub fn random_plan_between(
    seed: u64,
    bricks: std::ops::RangeInclusive<usize>,
    options: &GenerateOptions,
) -> Result<Structure, GenerateError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    if bricks.is_empty() {
        return Err(GenerateError::Options(format!(
            "the brick range {}..={} is empty",
            bricks.start(),
            bricks.end()
        )));
    }
    let options = GenerateOptions {
        bricks: rng.random_range(bricks),
        ..*options
    };
    build(&mut rng, &options)
}

fn build(rng: &mut ChaCha8Rng, options: &GenerateOptions) -> Result<Structure, GenerateError> {
    check(options)?;
    let palette = colours();
    let mut plan = Structure::new(options.plate, Vec::new());
    let mut occupancy = Occupancy::new(options.plate);
    while plan.len() < options.bricks {
        let next = (0..ATTEMPTS).find_map(|_| {
            let brick = candidate(rng, &plan, &occupancy, options, &palette)?;
            keeps_valid(&plan, &brick).then_some(brick)
        });
        let Some(brick) = next else {
            return Err(GenerateError::Stuck {
                placed: plan.len(),
                wanted: options.bricks,
            });
        };
        occupancy.fill(plan.len(), &brick);
        plan.bricks.push(brick);
    }
    Ok(plan)
}

fn check(options: &GenerateOptions) -> Result<(), GenerateError> {
    let (lo, hi) = options.area;
    let fits = hi <= options.plate.width.min(options.plate.depth) && hi >= lo + 8;
    let problem = if options.bricks == 0 {
        Some("at least one brick is needed".to_string())
    } else if options.max_layers == 0 {
        Some("at least one layer is needed".to_string())
    } else if !fits {
        Some(format!(
            "the area {lo}..{hi} must be at least 8 studs wide and on the {}x{} plate",
            options.plate.width, options.plate.depth
        ))
    } else {
        None
    };
    problem.map_or(Ok(()), |p| Err(GenerateError::Options(p)))
}

/// One candidate brick, pressed down onto what is under it; `None` when it leaves the area or
/// the layers.
fn candidate(
    rng: &mut ChaCha8Rng,
    plan: &Structure,
    occupancy: &Occupancy,
    options: &GenerateOptions,
    palette: &[Colour],
) -> Option<Brick> {
    let kind = BrickKind::PAPER[rng.random_range(0..BrickKind::PAPER.len())];
    let colour = palette[rng.random_range(0..palette.len())];
    let ori = if rng.random_bool(0.5) {
        Orientation::AlongX
    } else {
        Orientation::AlongY
    };
    let (lo, hi) = options.area;
    let moves = [Move::Continue, Move::Stack, Move::Overhang, Move::Anywhere];
    let chosen = match plan.bricks.last() {
        None => Move::Anywhere,
        Some(_) => moves[rng.random_range(0..moves.len())],
    };
    let (x, y) = match chosen {
        Move::Anywhere => (
            Some(rng.random_range(lo..hi)),
            Some(rng.random_range(lo..hi)),
        ),
        Move::Continue => {
            let before = plan.bricks.last()?;
            beside(before)
        }
        Move::Stack | Move::Overhang => {
            let under = &plan.bricks[rng.random_range(0..plan.len())];
            let shift = match chosen {
                Move::Overhang => {
                    rng.random_range(1..=3i32) * if rng.random_bool(0.5) { 1 } else { -1 }
                }
                _ => 0,
            };
            along(under, shift)
        }
    };
    let mut brick = Brick::new(kind, colour, x?, y?, 1, ori);
    brick.z = occupancy.resting_layer(&brick);
    let inside = brick.x >= lo && brick.y >= lo && brick.x_end() <= hi && brick.y_end() <= hi;
    (inside && brick.z <= options.max_layers).then_some(brick)
}

/// The cell just past `brick`'s far end along its long side.
fn beside(brick: &Brick) -> (Option<u32>, Option<u32>) {
    match brick.ori {
        Orientation::AlongX => (Some(brick.x_end()), Some(brick.y)),
        Orientation::AlongY => (Some(brick.x), Some(brick.y_end())),
    }
}

/// `brick`'s corner moved `shift` studs along its long side.
fn along(brick: &Brick, shift: i32) -> (Option<u32>, Option<u32>) {
    match brick.ori {
        Orientation::AlongX => (brick.x.checked_add_signed(shift), Some(brick.y)),
        Orientation::AlongY => (Some(brick.x), brick.y.checked_add_signed(shift)),
    }
}

/// True when `plan` with `brick` after it is buildable and stands in every state.
fn keeps_valid(plan: &Structure, brick: &Brick) -> bool {
    let mut longer = plan.clone();
    longer.bricks.push(brick.clone());
    crate::validate(&longer).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plans_are_valid_reproducible_and_varied() {
        let options = GenerateOptions {
            bricks: 15,
            max_layers: 7,
            ..GenerateOptions::default()
        };
        let plans: Vec<Structure> = (0..6).map(|s| random_plan(s, &options).unwrap()).collect();
        for plan in &plans {
            assert_eq!(plan.len(), 15);
            assert!(crate::validate(plan).is_ok());
            assert!(plan.top_layer() <= 7);
            assert!(plan.bricks.iter().all(|b| b.x >= 12 && b.x_end() <= 36));
        }
        assert_eq!(plans[0], random_plan(0, &options).unwrap());
        assert_ne!(plans[0], plans[1]);
        let layers: Vec<u32> = plans.iter().map(Structure::top_layer).collect();
        assert!(layers.iter().any(|&l| l >= 3), "{layers:?}");
        let kinds: std::collections::HashSet<BrickKind> = plans
            .iter()
            .flat_map(|p| p.bricks.iter().map(|b| b.kind))
            .collect();
        assert_eq!(kinds.len(), 7);
    }

    #[test]
    fn impossible_options_are_refused() {
        let none = GenerateOptions {
            bricks: 0,
            ..GenerateOptions::default()
        };
        assert!(matches!(
            random_plan(1, &none),
            Err(GenerateError::Options(_))
        ));
        let crowded = GenerateOptions {
            bricks: 500,
            max_layers: 1,
            ..GenerateOptions::default()
        };
        assert!(matches!(
            random_plan(1, &crowded),
            Err(GenerateError::Stuck { .. })
        ));
    }
}
