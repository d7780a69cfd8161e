//! Stage 2 (and 3): the networks read the brick placed between two keyframes — the extractor's
//! heads ranked into candidates by vision's ranking, joined by every brick resting where the
//! depth rose ([`crate::explain`]) — and, for SaLfD, each candidate is verified in simulation
//! ([`crate::verify`]), the one taken duels its rivals in shape on the observed depth
//! ([`crate::duel`], [`crate::rivals`]) and gets the colour its top shows ([`crate::top_colour`]).

use std::collections::HashSet;

use burn::tensor::{Tensor, TensorData};
use lego::{Brick, BrickKind, Colour, Orientation, Structure};
use twin::{Camera, RecordingInfo, Renderer};
use vision::extract::ExtractorConfig;
use vision::keyframe::KeyframeNetConfig;
use vision::patch::{PATCH_SIZE, PATCH_STUDS, PIXELS_PER_STUD, PlateView, RGBD_CHANNELS};
use vision::ranking::{Candidate, RankingConfig};
use vision::verify::VerifierConfig;
use vision::weights::{Network, WeightsSource};
use vision::{Extractor, HeadOutputs, KeyframeNet, Verifier};

use crate::error::LearnError;
use crate::explain::{ROSE, Rise, rose, saw_past};
use crate::keyframes::Keyframe;
use crate::pipeline::{CandidateRecord, Method, StepContext, StepExtractor, StepFinding};
use crate::rivals;
use crate::top_colour;
use crate::verify::{Observed, TwinVerifier};

/// The three networks.
#[derive(Clone, Debug)]
pub struct Networks {
    /// Stage 1: is a person operating?
    pub keyframe: KeyframeNet,
    /// Stage 2: which brick went where?
    pub extractor: Extractor,
    /// Stage 3: does the twin's render match the observation?
    pub verifier: Verifier,
}

impl Networks {
    /// The networks with weights from `source`.
    pub fn load(source: &WeightsSource) -> Result<Networks, LearnError> {
        let device = vision::device();
        let weights = |e: vision::weights::WeightsError| LearnError::Weights(e.to_string());
        Ok(Networks {
            keyframe: source
                .load(Network::Keyframe, KeyframeNetConfig::new().init(&device))
                .map_err(weights)?,
            extractor: source
                .load(Network::Extractor, ExtractorConfig::new().init(&device))
                .map_err(weights)?,
            verifier: source
                .load(Network::Verifier, VerifierConfig::new().init(&device))
                .map_err(weights)?,
        })
    }

    /// The networks with freshly initialised (untrained) weights drawn from `seed`: for timing
    /// the pipeline before training, never for results.
    pub fn initial(seed: u64) -> Networks {
        let device = vision::device();
        Networks {
            keyframe: vision::seeded(seed, &device, |d| KeyframeNetConfig::new().init(d)),
            extractor: vision::seeded(seed + 1, &device, |d| ExtractorConfig::new().init(d)),
            verifier: vision::seeded(seed + 2, &device, |d| VerifierConfig::new().init(d)),
        }
    }
}

/// Which candidates a step considers, in the ranking's order: only those that can be placed
/// (neither collide, float nor go under a brick: skipped before counting, so that a wrong layer
/// guess cannot crowd out every feasible one), of the extractor's [`SHAPES`] most likely shapes
/// (type and orientation) and [`COLOURS`] most likely colours, at most [`POSITIONS`] positions of
/// each shape and colour. A confident head otherwise fills the whole list with positions of its
/// one guess, and when that guess is wrong the truth is never verified.
const SHAPES: usize = 4;
/// See [`SHAPES`].
const COLOURS: usize = 3;
/// See [`SHAPES`].
const POSITIONS: usize = 6;
/// A change seen in the depth alone is a brick only where a candidate's footprint rose by at
/// least this many layers (median) between the keyframes: a brick's top is a layer or
/// more above what it covers, while depth noise moves a few scattered stud cells. Less than a
/// layer because a dark brick's top loses depth pixels (a dark 2x4 pressed onto two others rose
/// 0.5 layers in the twin's recording); or by more than a little to over half a layer above
/// the twin's render of the plan so far ([`rose`]).
const MIN_RISE: f32 = 0.4;
/// ... and only when the twin's render of it scores above this (that dark 2x4 scored 0.75; at
/// 0.5 and 0.3 layers one of three pyramid demonstrations came out with a wrong step) and the
/// plan without it scores under [`UNCHANGED_HALF`] of that ...
const DEPTH_ONLY_SCORE: f32 = 0.7;
/// ... or above this while the twin's render of the plan without it scores under
/// [`UNCHANGED_FRACTION`] of its score: the brick explains the observation and nothing else
/// does. The bridge's dark grey 2x4 pressed onto dark grey scored 0.29 against 0.0000017
/// without it (fresh-seed trial 2385856860711135613); phantoms in the slot between its
/// corbels, cells the camera did not see, score as the plan itself does (a 1x1 0.305 against
/// 0.309, another 0.402 against 0.402).
const DEPTH_ONLY_FLOOR: f32 = 0.2;
/// See [`DEPTH_ONLY_FLOOR`].
const UNCHANGED_FRACTION: f32 = 0.01;
/// A brick scoring above [`DEPTH_ONLY_SCORE`] is taken only while the plan without it scores
/// under this fraction of its score: between two keyframes of the same state (a hand passing
/// over between them), a white 1x1 in the deep slot beside the human's hand scored 0.907, and so
/// did the plan without it (fresh-seed human trial 2602484207314938741); bricks pressed onto
/// their own colour score over 0.9 against under 0.0001 for the plan without them.
const UNCHANGED_HALF: f32 = 0.5;
/// Candidates that could not be placed kept for the report, at most.
const SKIPPED_KEPT: usize = 20;
/// Candidates that explain where the depth rose less than this fraction as well as the best
/// one are skipped ([`Rise::fit`]).
const FIT_KEPT: f32 = 0.5;
/// Why a candidate whose top the camera saw past is skipped ([`Rise::seen_through`]).
const SEEN_THROUGH: &str = "the camera saw past its top";
/// Why a candidate that explains the rise less than [`FIT_KEPT`] as well as the best one is
/// skipped.
pub(crate) const EXPLAINS_LESS: &str = "explains less of where the depth rose";
/// Candidates verified at most, in order.
const MAX_VERIFIED: usize = 72;
/// Why a candidate after the first [`MAX_VERIFIED`] is skipped.
pub(crate) const RANKED_AFTER: &str = "ranked after the verified ones";
/// Added to a candidate's fit in the order: the ranking's candidates stay in play where the
/// depth barely shows the brick (a black brick loses most of its depth returns).
const FIT_FLOOR: f32 = 0.1;
/// The power of the fit in a candidate's weight ([`fit_weight`]): high enough that the heads'
/// class confidences, which fall apart on the human's arms eight layers up (the 2x2 whose top
/// was the only one to rise ranked 22nd), order mainly candidates that explain the rise
/// about as well.
const FIT_POWER: i32 = 4;
/// Palette colours nearest to what the risen cells show that the added candidates also take.
const SEEN_COLOURS: usize = 3;

/// The networks' steps: extraction and ranking, then the top valid candidate (LfD) or the first
/// verified one (SaLfD).
///
/// Observed keyframes are rectified through the calibration refined against the twin at the
/// first keyframe ([`vision::patch::register`]: the plate is empty then, or as the plan so far
/// has it), as the networks' training data is.
pub struct NetworkSteps {
    nets: Networks,
    ranking: RankingConfig,
    verifier: Option<TwinVerifier>,
    observing: Camera,
}

impl NetworkSteps {
    /// Steps read by `nets` for a recording described by `info`, verified for SaLfD.
    pub fn new(nets: Networks, info: &RecordingInfo, method: Method) -> NetworkSteps {
        let verifier =
            (method == Method::Salfd).then(|| TwinVerifier::new(nets.verifier.clone(), info));
        NetworkSteps {
            nets,
            ranking: RankingConfig {
                radius_z: 2,
                top_k: usize::MAX,
                ..RankingConfig::default()
            },
            verifier,
            observing: info.camera,
        }
    }

    fn ranked(
        &self,
        before: &PlateView,
        after: &PlateView,
        plate: lego::Plate,
    ) -> (HeadOutputs, Vec<Candidate>) {
        let device = vision::device();
        let shape = [1, RGBD_CHANNELS, PATCH_SIZE, PATCH_SIZE];
        let tensor = |v: &PlateView| Tensor::from_data(TensorData::new(v.rgbd(), shape), &device);
        let heads = self
            .nets
            .extractor
            .forward(tensor(before), tensor(after))
            .into_outputs()
            .remove(0);
        let ranked = self.ranking.rank(&heads, after.origin, plate);
        (heads, ranked)
    }
}

/// The `shapes` most likely shapes (type index and task JSON `ori`) and the `colours` most likely
/// colours (palette index) of `heads`.
fn likely(heads: &HeadOutputs, shapes: usize, colours: usize) -> (Vec<(usize, u8)>, Vec<usize>) {
    let mut by_shape: Vec<((usize, u8), f32)> = Vec::new();
    for (k, &kind) in BrickKind::ALL.iter().enumerate() {
        if kind.is_square() {
            by_shape.push(((k, 0), heads.kind[k]));
        } else {
            by_shape.push(((k, 0), heads.kind[k] * heads.ori[0]));
            by_shape.push(((k, 1), heads.kind[k] * heads.ori[1]));
        }
    }
    by_shape.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut by_colour: Vec<usize> = (0..heads.colour.len()).collect();
    by_colour.sort_by(|&a, &b| heads.colour[b].total_cmp(&heads.colour[a]));
    (
        by_shape.into_iter().take(shapes).map(|(s, _)| s).collect(),
        by_colour.into_iter().take(colours).collect(),
    )
}

/// Why a candidate cannot be placed on the plan so far, if it cannot: it would collide, float,
/// or go under a brick already above its footprint (it could not be pressed down).
pub(crate) fn placement_problem(brick: &Brick, context: &StepContext) -> Option<&'static str> {
    let top = context.plan.top_layer();
    if !context.occupancy.collisions(brick).is_empty() {
        Some("collides")
    } else if brick.z > 1 && !context.occupancy.is_supported(brick) {
        Some("floats")
    } else if (brick.z + 1..=top).any(|z| !context.occupancy.in_footprint(brick, z).is_empty()) {
        Some("under a brick")
    } else {
        None
    }
}

impl StepExtractor for NetworkSteps {
    fn first_keyframe(&mut self, keyframe: &Keyframe, info: &RecordingInfo, plan: &Structure) {
        let twin = vision::dataset::render_twin(plan, &info.camera, &mut Renderer::new());
        self.observing = vision::patch::register(&keyframe.rgbd, &twin, &info.camera, info.plate)
            .corrected(&info.camera);
    }

    fn extract(
        &mut self,
        before: &Keyframe,
        after: &Keyframe,
        context: &StepContext,
    ) -> Option<StepFinding> {
        if self.verifier.is_none() {
            // Without verification only a change in colour is trusted to be a brick.
            context.change?;
        }
        let plate = context.info.plate;
        let (frames, camera) = ((&before.rgbd, &after.rgbd), &self.observing);
        let Some(origin) = vision::patch::changed_cells(frames.0, frames.1, camera, plate)
            .or_else(|| {
                // The colour image changed and no cell by half a layer: a brick pressed onto
                // one of its colour that reads low on one that read high rose by less.
                context.change?;
                vision::patch::risen_cells(frames.0, frames.1, camera, plate, ROSE)
            })
            .map(|c| c.origin)
        else {
            return context.change.map(|_| {
                StepFinding::none(
                    "the colour image changed, but no stud cell on the plate changed by half a \
                     layer or a colour",
                )
            });
        };
        // The networks see the keyframes as they were trained to: through the plate-wide
        // registration.
        let view =
            |frame, camera| PlateView::of(frame, camera, origin, PATCH_STUDS, PIXELS_PER_STUD);
        let (patch_before, patch_after) = (
            view(&before.rgbd, &self.observing),
            view(&after.rgbd, &self.observing),
        );
        let (heads, ranked) = self.ranked(&patch_before, &patch_after, plate);
        let mut candidates = considered(&heads, ranked, context);
        // The twin's view of the plan so far: what each cell's top is, without the sensor's
        // offsets (a rise is measured against it too, and the duels predict from it); and the
        // keyframes registered against it there for reading the depth (and, with the plate-wide
        // view, for the verifier: [`Observed`]), which the plate-wide registration leaves up to
        // a third of a stud off (a turn of the camera, its focal length).
        let (plan_view, observing) = match self.verifier.as_mut() {
            Some(verifier) => {
                let (view, camera) = verifier.plan_patch_registered(
                    context.plan,
                    origin,
                    &before.rgbd,
                    &self.observing,
                );
                (Some(view), camera)
            }
            None => (None, self.observing),
        };
        let (depth_before, depth_after) = (
            view(&before.rgbd, &observing),
            view(&after.rgbd, &observing),
        );
        let rise = Rise::between(&depth_before, &depth_after, plan_view.as_ref(), |p| {
            saw_past(&after.rgbd, &observing, p)
        });
        if context.change.is_none() && rise.is_empty() {
            // Only the depth changed, and no cell the camera saw in both keyframes rose: depth
            // noise beside a tall structure (the cells it hides take their neighbours' heights,
            // which move between still frames), not a brick.
            return None;
        }
        explained(&mut candidates, &heads, &rise, context);
        let Some(verifier) = &mut self.verifier else {
            let brick = candidates
                .iter()
                .find(|c| c.skipped.is_none())
                .map(|c| c.brick.clone())
                .ok_or_else(|| {
                    "every candidate collides, floats or goes under a brick".to_string()
                });
            return Some(StepFinding {
                brick,
                candidates,
                score: None,
                unsure: false,
                twin_view: None,
            });
        };
        if context.change.is_none() {
            // Only the depth changed (a brick pressed onto one of its own colour, or sensor
            // noise): a brick was placed only where the depth rose, so only candidates whose
            // footprint rose are verified (noise is turned down without rendering).
            for candidate in candidates.iter_mut().filter(|c| c.skipped.is_none()) {
                let height = |view: &PlateView| view.footprint_height(&candidate.brick);
                // Over the plan only a footprint of more than one cell ([`Rise::between`]).
                let planned = plan_view
                    .as_ref()
                    .filter(|_| candidate.brick.cells().nth(1).is_some())
                    .and_then(height);
                let risen = height(&depth_after)
                    .zip(height(&depth_before))
                    .is_some_and(|(after, before)| rose(before, after, planned, MIN_RISE));
                if !risen {
                    candidate.skipped = Some("its footprint did not rise");
                } else if candidate.fit.is_some_and(|fit| fit <= 0.0) {
                    // Its footprint rose, but to no height its top would read: the plate deep
                    // in the slot between two tall bricks, seen past one of them in one
                    // keyframe and not the other (a phantom 1x1 under the bridge's deck).
                    candidate.skipped = Some("its footprint did not rise to its top");
                }
            }
        }
        let observed = Observed {
            plate: patch_after,
            window: depth_after,
        };
        let (accepted, best) = verify_in_order(verifier, &mut candidates, context, &observed);
        let mut unsure = accepted.is_none();
        let taken = accepted.or(best);
        // ... and the twin's render of the one taken matches well and twice as well as the
        // plan's without it, or far better than that.
        if context.change.is_none()
            && !taken.is_some_and(|(i, score)| {
                score > DEPTH_ONLY_FLOOR && {
                    let unchanged =
                        verifier.unchanged_score(context.plan, candidates[i].brick.z, &observed);
                    unchanged < UNCHANGED_FRACTION * score
                        || score > DEPTH_ONLY_SCORE && unchanged < UNCHANGED_HALF * score
                }
            })
        {
            return None;
        }
        let Some((mut chosen, mut score)) = taken else {
            return Some(StepFinding {
                brick: Err("every candidate collides, floats or goes under a brick".into()),
                candidates,
                score: None,
                unsure: true,
                twin_view: None,
            });
        };
        // The verifier tells shapes that cover one another apart poorly (a 2x2 where a 1x2 went
        // scored 0.97): the depth where they differ decides.
        if !rise.is_empty()
            && let Some(plan_view) = &plan_view
            && let Some(won) = rivals::won(
                verifier,
                &mut candidates,
                chosen,
                (context, &rise),
                (&observed, plan_view),
                ((&before.rgbd, &after.rgbd), &observing),
            )
        {
            (chosen, score) = won;
            unsure = score <= context.options.delta_s;
        }
        if let Some(recoloured) = recoloured(verifier, &mut candidates, chosen, context, &observed)
        {
            (chosen, score) = recoloured;
            unsure = score <= context.options.delta_s;
        }
        let brick = candidates[chosen].brick.clone();
        let twin_view = Some(verifier.view(context.plan, &brick));
        Some(StepFinding {
            brick: Ok(brick),
            candidates,
            score: Some(score),
            unsure,
            twin_view,
        })
    }
}

/// The candidates a step considers (see [`SHAPES`]), in ranking order, with why each one that
/// cannot be placed is skipped.
fn considered(
    heads: &HeadOutputs,
    ranked: Vec<Candidate>,
    context: &StepContext,
) -> Vec<CandidateRecord> {
    let (shapes, colours) = likely(heads, SHAPES, COLOURS);
    let mut per_look = std::collections::HashMap::new();
    let mut candidates = Vec::new();
    let mut skipped_kept = 0;
    for c in ranked {
        let b = &c.brick;
        let shape = shape_of(b);
        if !shapes.contains(&shape) || !colours.contains(&b.colour.index()) {
            continue;
        }
        let seen = per_look.entry((shape, b.colour.index())).or_insert(0usize);
        if *seen == POSITIONS {
            continue;
        }
        let skipped = placement_problem(b, context);
        if skipped.is_none() {
            *seen += 1;
        } else if skipped_kept == SKIPPED_KEPT {
            continue;
        } else {
            skipped_kept += 1;
        }
        candidates.push(CandidateRecord {
            skipped,
            brick: c.brick,
            confidence: c.confidence,
            fit: None,
            score: None,
        });
    }
    candidates
}

/// The heads' confidence in `brick`'s type, orientation and colour (its position aside).
fn class_confidence(heads: &HeadOutputs, brick: &Brick) -> f32 {
    let kind = heads.kind[brick.kind.index()];
    let ori = if brick.kind.is_square() {
        1.0
    } else {
        heads.ori[usize::from(brick.ori.ori())]
    };
    kind * ori * heads.colour[brick.colour.index()]
}

/// Adds to the ranked `candidates` every shape resting where the depth rose ([`Rise`]), in the
/// [`COLOURS`] most likely colours and the [`SEEN_COLOURS`] the risen cells show nearest (the
/// best-fitting placements in every colour: a colour the heads and the mean colour both miss
/// is still verified), then orders the placeable ones by how well they explain the rise and how
/// confident the heads are ([`fit_weight`] times the class confidence, which becomes each
/// candidate's confidence), skipping those (the heads' own among them) that explain it less
/// than [`FIT_KEPT`] as well as the best one and those beyond the first [`MAX_VERIFIED`]; of
/// the skipped, the first [`SKIPPED_KEPT`] are kept for the report. Without a rise (a change
/// in colour alone) the ranking's order stands.
fn explained(
    candidates: &mut Vec<CandidateRecord>,
    heads: &HeadOutputs,
    rise: &Rise,
    context: &StepContext,
) {
    if rise.is_empty() {
        return;
    }
    let (_, mut colours) = likely(heads, 0, COLOURS);
    for seen in rise.colours(SEEN_COLOURS) {
        if !colours.contains(&seen.index()) {
            colours.push(seen.index());
        }
    }
    let placements: Vec<(Brick, f32)> = every_shape()
        .flat_map(|shape| rise.placements(shape, context.occupancy))
        .collect();
    let best_placed = placements.iter().map(|(_, fit)| *fit).fold(0.0, f32::max);
    let every_colour: Vec<usize> = (0..Colour::ALL.len()).collect();
    let mut known: HashSet<PlacementKey> = candidates.iter().map(|c| key_of(&c.brick)).collect();
    let mut added = Vec::new();
    for (placed, fit) in placements {
        let palette = if fit >= best_placed {
            &every_colour
        } else {
            &colours
        };
        for &c in palette {
            let brick = Brick {
                colour: Colour::ALL[c],
                ..placed.clone()
            };
            if known.insert(key_of(&brick)) {
                added.push(CandidateRecord {
                    skipped: placement_problem(&brick, context)
                        .or_else(|| rise.seen_through(&brick).then_some(SEEN_THROUGH)),
                    confidence: class_confidence(heads, &brick),
                    brick,
                    fit: Some(fit),
                    score: None,
                });
            }
        }
    }
    for candidate in candidates.iter_mut() {
        candidate.fit = Some(rise.fit(&candidate.brick));
        if candidate.skipped.is_none() && rise.seen_through(&candidate.brick) {
            candidate.skipped = Some(SEEN_THROUGH);
        }
    }
    candidates.append(&mut added);
    let best = candidates
        .iter()
        .filter(|c| c.skipped.is_none())
        .filter_map(|c| c.fit)
        .fold(0.0, f32::max);
    for candidate in candidates.iter_mut() {
        if candidate.skipped.is_none() && candidate.fit.unwrap_or(0.0) < FIT_KEPT * best {
            candidate.skipped = Some(EXPLAINS_LESS);
        }
    }
    for candidate in candidates.iter_mut().filter(|c| c.skipped.is_none()) {
        candidate.confidence = fit_weight(candidate) * class_confidence(heads, &candidate.brick);
    }
    let order = |c: &CandidateRecord| match c.skipped {
        None => c.confidence,
        Some(_) => -1.0,
    };
    candidates.sort_by(|a, b| order(b).total_cmp(&order(a)));
    let mut placeable = 0;
    for candidate in candidates.iter_mut().filter(|c| c.skipped.is_none()) {
        if placeable == MAX_VERIFIED {
            candidate.skipped = Some(RANKED_AFTER);
        } else {
            placeable += 1;
        }
    }
    let mut skipped_kept = 0;
    candidates.retain(|c| {
        c.skipped.is_none() || {
            skipped_kept += 1;
            skipped_kept <= SKIPPED_KEPT
        }
    });
}

/// How much a candidate's explaining the rise counts, in its confidence and in the choice when
/// no candidate passes δ_s: (fit + [`FIT_FLOOR`])^[`FIT_POWER`]; 1 where the depth did not rise
/// (a change in colour alone).
fn fit_weight(candidate: &CandidateRecord) -> f32 {
    candidate
        .fit
        .map_or(1.0, |fit| (FIT_FLOOR + fit).powi(FIT_POWER))
}

/// Every shape a brick can take: each type in both orientations, a square one in one.
pub(crate) fn every_shape() -> impl Iterator<Item = (BrickKind, Orientation)> {
    BrickKind::ALL.iter().flat_map(|&kind| {
        let orientations: &'static [Orientation] = if kind.is_square() {
            &[Orientation::AlongY]
        } else {
            &[Orientation::AlongY, Orientation::AlongX]
        };
        orientations.iter().map(move |&ori| (kind, ori))
    })
}

/// A brick's shape: its type index and task JSON `ori` (0 for square bricks, whose orientation
/// changes nothing).
pub(crate) fn shape_of(brick: &Brick) -> (usize, u8) {
    let ori = if brick.kind.is_square() {
        0
    } else {
        brick.ori.ori()
    };
    (brick.kind.index(), ori)
}

/// What makes two candidates the same placement (see [`Brick::same_placement`]).
type PlacementKey = ((usize, u8), usize, u32, u32, u32);

/// The [`PlacementKey`] of `brick`.
fn key_of(brick: &Brick) -> PlacementKey {
    (
        shape_of(brick),
        brick.colour.index(),
        brick.x,
        brick.y,
        brick.z,
    )
}

/// The candidate `chosen` in the colour its top shows ([`top_colour::read`]) and that one's
/// verification score, when that colour is another: among `candidates` (scored now if it was
/// not verified), or added to them.
fn recoloured(
    verifier: &mut TwinVerifier,
    candidates: &mut Vec<CandidateRecord>,
    chosen: usize,
    context: &StepContext,
    observed: &Observed,
) -> Option<Scored> {
    let taken = &candidates[chosen];
    let twin = verifier.patch(context.plan, &taken.brick, observed.origin());
    let colour = top_colour::read(&observed.window, &twin, &taken.brick)?;
    if colour == taken.brick.colour {
        return None;
    }
    let brick = Brick {
        colour,
        ..taken.brick.clone()
    };
    Some(scored(
        verifier, candidates, brick, chosen, context, observed,
    ))
}

/// `brick`'s index among `candidates` (added, like candidate `like` otherwise) and its
/// verification score (verified now if it was not).
pub(crate) fn scored(
    verifier: &mut TwinVerifier,
    candidates: &mut Vec<CandidateRecord>,
    brick: Brick,
    like: usize,
    context: &StepContext,
    observed: &Observed,
) -> Scored {
    let index = match candidates.iter().position(|c| c.brick == brick) {
        Some(i) => i,
        None => {
            candidates.push(CandidateRecord {
                brick,
                skipped: None,
                score: None,
                ..candidates[like].clone()
            });
            candidates.len() - 1
        }
    };
    let candidate = &mut candidates[index];
    candidate.skipped = None;
    if candidate.score.is_none() {
        candidate.score = Some(verifier.scores(context.plan, &[&candidate.brick], observed)[0]);
    }
    (index, candidate.score.expect("verified"))
}

/// Candidates verified together (the network runs on a batch; the paper's rule, the first above
/// δ_s in ranking order, is kept by scanning each batch in order).
pub(crate) const VERIFY_BATCH: usize = 6;
/// A candidate above δ_s gives way to a later one above δ_s that explains where the depth rose
/// by more than this much better ([`Rise::fit`]): a brick covering part of the one placed (a
/// 1x2 where a 2x2 went) can look like it to the verifier, and the heads may prefer it; and
/// to one verified with it that explains it about as well (within this much) and scores higher.
pub(crate) const FIT_MARGIN: f32 = 0.1;

/// A candidate's index and its verification score.
pub(crate) type Scored = (usize, f32);

/// Whether a candidate above δ_s with fit and score `new` is taken over the one above δ_s so
/// far, `old`: it explains the rise better by more than [`FIT_MARGIN`], or about as well and
/// scores higher.
fn preferred(new: (f32, f32), old: (f32, f32)) -> bool {
    let ((new_fit, new_score), (old_fit, old_score)) = (new, old);
    new_fit > old_fit + FIT_MARGIN || (new_fit >= old_fit - FIT_MARGIN && new_score > old_score)
}

/// Verifies the placeable `candidates` in order, a batch at a time, until one scores above δ_s,
/// then only those that explain the rise better than it by [`FIT_MARGIN`]. Returns the one
/// taken above δ_s, if any (of those above, the one that explains the rise best, then scores
/// best: [`FIT_MARGIN`]), and the one taken otherwise: the best score weighted by how well the
/// candidate explains the rise ([`fit_weight`]). The score alone let a 1x2 scoring 0.89 beat
/// the 2x2 placed at 0.87, which explained the rise twice as well; weighting by the whole
/// confidence instead (the heads' class confidences too) lost nine of 110 evaluation trials and
/// won one back, mostly on colour: the verifier tells colours apart better than the heads do.
fn verify_in_order(
    verifier: &mut TwinVerifier,
    candidates: &mut [CandidateRecord],
    context: &StepContext,
    observed: &Observed,
) -> (Option<Scored>, Option<Scored>) {
    let fit = |c: &CandidateRecord| c.fit.unwrap_or(0.0);
    let mut queue: Vec<usize> = (0..candidates.len())
        .filter(|&i| candidates[i].skipped.is_none())
        .collect();
    let mut accepted: Option<Scored> = None;
    let mut best: Option<(Scored, f32)> = None;
    while !queue.is_empty() {
        let chunk: Vec<usize> = queue.drain(..queue.len().min(VERIFY_BATCH)).collect();
        let bricks: Vec<&Brick> = chunk.iter().map(|&i| &candidates[i].brick).collect();
        let scores = verifier.scores(context.plan, &bricks, observed);
        for (&i, s) in chunk.iter().zip(scores) {
            candidates[i].score = Some(s);
            let weighted = s * fit_weight(&candidates[i]);
            if best.is_none_or(|(_, w)| weighted > w) {
                best = Some(((i, s), weighted));
            }
            let over = |(a, score): Scored| {
                preferred((fit(&candidates[i]), s), (fit(&candidates[a]), score))
            };
            if s > context.options.delta_s && accepted.is_none_or(over) {
                accepted = Some((i, s));
            }
        }
        if let Some((a, _)) = accepted {
            let bar = fit(&candidates[a]) + FIT_MARGIN;
            queue.retain(|&i| fit(&candidates[i]) > bar);
        }
    }
    (accepted, best.map(|(scored, _)| scored))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn above_delta_s_the_brick_that_explains_the_rise_wins_then_the_better_score() {
        // The pyramid's 2x4 (fit 0.875) after the 1x4 covering half of it (0.57, scored 0.98).
        assert!(preferred((0.875, 0.96), (0.57, 0.98)));
        assert!(!preferred((0.57, 0.98), (0.875, 0.96)));
        // The human's 1x8 and the 1x6 inside it, explaining the rise as well: the score decides.
        assert!(preferred((0.75, 0.968), (0.75, 0.961)));
        assert!(!preferred((0.75, 0.961), (0.75, 0.968)));
        assert!(preferred((0.70, 0.99), (0.75, 0.96)));
    }
}
