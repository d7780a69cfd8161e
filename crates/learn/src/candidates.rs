//! Stage 2 (and 3): the networks read the brick placed between two keyframes — the extractor's
//! heads ranked into candidates by vision's ranking — and, for SaLfD, each candidate is verified
//! in simulation ([`crate::verify`]).

use burn::tensor::{Tensor, TensorData};
use glam::DVec3;
use lego::Brick;
use twin::RecordingInfo;
use vision::extract::ExtractorConfig;
use vision::keyframe::KeyframeNetConfig;
use vision::patch::{PATCH_SIZE, RGBD_CHANNELS};
use vision::ranking::{Candidate, RankingConfig};
use vision::verify::VerifierConfig;
use vision::weights::{Network, WeightsSource};
use vision::{Extractor, KeyframeNet, Verifier};

use crate::error::LearnError;
use crate::keyframes::Keyframe;
use crate::observe::on_plane;
use crate::patch::{Patch, origin_around};
use crate::pipeline::{CandidateRecord, Method, StepContext, StepExtractor, StepFinding};
use crate::verify::TwinVerifier;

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

/// Where on the plate a change happened: the mean of its pixels lifted with their depth (or,
/// without depth returns, projected onto the plate).
fn change_centre(context: &StepContext, after: &Keyframe) -> DVec3 {
    let camera = &context.info.camera;
    let mut sum = DVec3::ZERO;
    let mut n = 0.0;
    for &(u, v) in &context.change.pixels {
        let d = after.rgbd.depth_m(u as u32, v as u32);
        if d > 0.0 {
            sum += camera.unproject(u, v, d);
            n += 1.0;
        }
    }
    if n > 0.0 {
        return sum / n;
    }
    let (u, v) = context.change.centre();
    on_plane(camera, u, v, 0.0).unwrap_or(DVec3::ZERO)
}

/// The networks' steps: extraction and ranking, then the top valid candidate (LfD) or the first
/// verified one (SaLfD).
pub struct NetworkSteps {
    nets: Networks,
    ranking: RankingConfig,
    verifier: Option<TwinVerifier>,
}

impl NetworkSteps {
    /// Steps read by `nets` for a recording described by `info`, verified for SaLfD.
    pub fn new(nets: Networks, info: &RecordingInfo, method: Method) -> NetworkSteps {
        let verifier =
            (method == Method::Salfd).then(|| TwinVerifier::new(nets.verifier.clone(), info));
        NetworkSteps {
            nets,
            ranking: RankingConfig::default(),
            verifier,
        }
    }

    fn ranked(&self, before: &Patch, after: &Patch, context: &StepContext) -> Vec<Candidate> {
        let device = vision::device();
        let shape = [1, RGBD_CHANNELS, PATCH_SIZE, PATCH_SIZE];
        let tensor =
            |p: &Patch| Tensor::from_data(TensorData::new(p.values.clone(), shape), &device);
        let heads = self
            .nets
            .extractor
            .forward(tensor(before), tensor(after))
            .into_outputs();
        self.ranking
            .rank(&heads[0], after.origin, context.info.plate)
    }
}

/// Why a candidate cannot be placed on the plan so far, if it cannot.
fn placement_problem(brick: &Brick, context: &StepContext) -> Option<&'static str> {
    if !context.occupancy.collisions(brick).is_empty() {
        Some("collides")
    } else if brick.z > 1 && !context.occupancy.is_supported(brick) {
        Some("floats")
    } else {
        None
    }
}

impl StepExtractor for NetworkSteps {
    fn extract(
        &mut self,
        before: &Keyframe,
        after: &Keyframe,
        context: &StepContext,
    ) -> StepFinding {
        let camera = &context.info.camera;
        let origin = origin_around(change_centre(context, after), context.info.plate);
        let patch_before = Patch::cut(&before.rgbd, [0, 0], camera, origin);
        let patch_after = Patch::cut(&after.rgbd, [0, 0], camera, origin);
        let mut candidates: Vec<CandidateRecord> = self
            .ranked(&patch_before, &patch_after, context)
            .into_iter()
            .map(|c| CandidateRecord {
                skipped: placement_problem(&c.brick, context),
                brick: c.brick,
                confidence: c.confidence,
                score: None,
            })
            .collect();
        let Some(verifier) = &mut self.verifier else {
            let brick = candidates
                .iter()
                .find(|c| c.skipped.is_none())
                .map(|c| c.brick.clone())
                .ok_or_else(|| "every candidate collides or floats".to_string());
            return StepFinding {
                brick,
                candidates,
                score: None,
                unsure: false,
                twin_view: None,
            };
        };
        let mut best: Option<(usize, f32)> = None;
        let mut accepted = None;
        for (i, c) in candidates.iter_mut().enumerate() {
            if c.skipped.is_some() {
                continue;
            }
            let s = verifier.score(context.plan, &c.brick, &patch_after);
            c.score = Some(s);
            if best.is_none_or(|(_, b)| s > b) {
                best = Some((i, s));
            }
            if s > context.options.delta_s {
                accepted = Some((i, s));
                break;
            }
        }
        let unsure = accepted.is_none();
        let Some((chosen, score)) = accepted.or(best) else {
            return StepFinding {
                brick: Err("every candidate collides or floats".into()),
                candidates,
                score: None,
                unsure: true,
                twin_view: None,
            };
        };
        let brick = candidates[chosen].brick.clone();
        let twin_view = Some(verifier.view(context.plan, &brick));
        StepFinding {
            brick: Ok(brick),
            candidates,
            score: Some(score),
            unsure,
            twin_view,
        }
    }
}
