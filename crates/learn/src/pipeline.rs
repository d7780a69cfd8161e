//! The pipeline: frames in recording order → keyframes → one step per pair of consecutive
//! keyframes that differ → the plan.
//!
//! Whether two keyframes differ is the step extractor's call: the baseline sees the colour
//! image only; the networks' steps also look at the depth (a brick pressed onto one of its own
//! colour barely changes the colour image), and SaLfD takes a change seen in the depth alone as
//! a brick only when the twin confirms a candidate whose footprint rose (the depth is noisier
//! than the colour: dropouts and flying pixels at edges move a few stud cells between still
//! frames; see `candidates`).

use lego::{Brick, Occupancy, Plate, Structure};
use twin::{Recording, RecordingInfo, RgbdFrame};
use vision::sliding::SlidingFilter;

use crate::baseline::brick_from_change;
use crate::change::{Change, ChangeOptions, plate_pixels};
use crate::error::LearnError;
use crate::keyframes::{ChangeScore, Keyframe, KeyframeStream, NetScore, OperatingScore};
use crate::observe::Small;

/// How a plan is learned.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Keyframes, candidates and simulation verification (the paper's method).
    Salfd,
    /// Keyframes and the top-ranked candidate, without verification (the paper's ablation).
    Lfd,
    /// The authors' earlier rule-based method on colour images.
    Baseline,
}

impl Method {
    /// Every method, in the order of the paper's Table I.
    pub const ALL: [Method; 3] = [Method::Baseline, Method::Lfd, Method::Salfd];

    /// The method's name on the command line and in tables.
    pub const fn name(self) -> &'static str {
        match self {
            Method::Salfd => "salfd",
            Method::Lfd => "lfd",
            Method::Baseline => "baseline",
        }
    }

    /// The method called `name`.
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Whether the method runs the networks.
    pub const fn uses_networks(self) -> bool {
        !matches!(self, Method::Baseline)
    }
}

/// The default verification threshold δ_s. Chosen on the temple demonstration (seed 0): at 0.5
/// the first candidate above it was often a near miss ranked before the truth (a 1x6 one stud
/// off for a 1x8), and 12 of 23 steps came out right; at 0.95, 15. A high δ_s makes the rule
/// close to taking the best-scoring candidate.
pub const DELTA_S: f32 = 0.95;

/// Everything that tunes learning.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LearnOptions {
    /// The method.
    pub method: Method,
    /// Verification accepts the first candidate whose similarity exceeds this.
    pub delta_s: f32,
    /// The sliding filter turning per-frame judgements into keyframes.
    pub filter: SlidingFilter,
    /// How changes between keyframes are found.
    pub change: ChangeOptions,
}

impl LearnOptions {
    /// The defaults for `method`: δ_s = [`DELTA_S`], the default sliding filter and change
    /// detection.
    pub fn new(method: Method) -> LearnOptions {
        LearnOptions {
            method,
            delta_s: DELTA_S,
            filter: SlidingFilter::default(),
            change: ChangeOptions::default(),
        }
    }
}

/// A keyframe as remembered for the report.
#[derive(Clone, Debug)]
pub struct KeyframeRecord {
    /// The frame chosen.
    pub frame: usize,
    /// The still stretch it represents.
    pub stretch: std::ops::Range<usize>,
    /// The judge's confidence that it is still.
    pub confidence: f32,
    /// A thumbnail (an eighth of the size).
    pub thumbnail: Small,
}

/// One candidate as considered for a step.
#[derive(Clone, Debug, PartialEq)]
pub struct CandidateRecord {
    /// The candidate brick.
    pub brick: Brick,
    /// Its confidence before verification, which orders the candidates: the ranking's
    /// (Gaussian times class confidences), or where the depth rose, the fit's weight times the
    /// class confidences ([`crate::candidates`]).
    pub confidence: f32,
    /// How well it explains where the depth rose ([`crate::explain::Rise::fit`]), when the
    /// depth rose.
    pub fit: Option<f32>,
    /// Its verification score, when it was verified.
    pub score: Option<f32>,
    /// Why it was skipped (collides, floats), if it was.
    pub skipped: Option<&'static str>,
}

/// One learned step.
#[derive(Clone, Debug)]
pub struct StepRecord {
    /// The brick placed.
    pub brick: Brick,
    /// The keyframes before and after (indices into [`Learned::keyframes`]).
    pub keyframes: (usize, usize),
    /// The candidates considered, best ranked first (empty for the baseline).
    pub candidates: Vec<CandidateRecord>,
    /// The verification score of the chosen candidate (SaLfD only).
    pub score: Option<f32>,
    /// No candidate exceeded δ_s: the best-scoring one was taken.
    pub unsure: bool,
    /// The observation after the step and the twin's render of the plan so far (thumbnails), for
    /// the report.
    pub views: Option<(Small, Small)>,
}

/// What learning produced.
#[derive(Clone, Debug)]
pub struct Learned {
    /// The method used.
    pub method: Method,
    /// The plan learned.
    pub structure: Structure,
    /// Its steps with what led to them.
    pub steps: Vec<StepRecord>,
    /// Every keyframe.
    pub keyframes: Vec<KeyframeRecord>,
    /// Frames read.
    pub frames: usize,
    /// Operations seen but not learned, in words (keyframe pair and reason).
    pub unlearned: Vec<String>,
}

impl Learned {
    /// The plan, when every operation seen was learned.
    pub fn plan(&self) -> Result<&Structure, LearnError> {
        if self.unlearned.is_empty() {
            Ok(&self.structure)
        } else {
            Err(LearnError::Unlearned(self.unlearned.clone()))
        }
    }
}

/// What a step extractor is told.
pub struct StepContext<'a> {
    /// The recording's calibration and plate.
    pub info: &'a RecordingInfo,
    /// The plan verified so far.
    pub plan: &'a Structure,
    /// Its occupancy.
    pub occupancy: &'a Occupancy,
    /// The change in the colour image between the keyframes, if it changed.
    pub change: Option<&'a Change>,
    /// The options.
    pub options: &'a LearnOptions,
}

/// What a step extractor found.
pub struct StepFinding {
    /// The brick, or why none could be taken.
    pub brick: Result<Brick, String>,
    /// The candidates considered.
    pub candidates: Vec<CandidateRecord>,
    /// The chosen candidate's verification score.
    pub score: Option<f32>,
    /// Whether no candidate passed δ_s.
    pub unsure: bool,
    /// The twin's render of the plan with the brick, when one was made.
    pub twin_view: Option<Small>,
}

impl StepFinding {
    /// A finding of no brick, for `reason`.
    pub fn none(reason: &str) -> StepFinding {
        StepFinding {
            brick: Err(reason.to_string()),
            candidates: Vec::new(),
            score: None,
            unsure: true,
            twin_view: None,
        }
    }
}

/// Something that reads the brick placed between two keyframes.
pub trait StepExtractor {
    /// Sees the recording's first keyframe, showing `plan` (before any step is read).
    fn first_keyframe(&mut self, _keyframe: &Keyframe, _info: &RecordingInfo, _plan: &Structure) {}

    /// The brick placed between `before` and `after`, or `None` when they show the same state
    /// (nothing was placed: the hand passed over, or the person paused).
    fn extract(
        &mut self,
        before: &Keyframe,
        after: &Keyframe,
        context: &StepContext,
    ) -> Option<StepFinding>;
}

/// The baseline as a step extractor.
pub struct BaselineSteps;

impl StepExtractor for BaselineSteps {
    /// The baseline sees colour only: keyframes differ when the colour image changed.
    fn extract(
        &mut self,
        _: &Keyframe,
        _: &Keyframe,
        context: &StepContext,
    ) -> Option<StepFinding> {
        let brick = brick_from_change(context.change?, &context.info.camera, context.occupancy)
            .and_then(|b| {
                if context.occupancy.is_supported(&b) || b.z == 1 {
                    Ok(b)
                } else {
                    Err(format!("{b} would float"))
                }
            });
        Some(StepFinding {
            brick,
            candidates: Vec::new(),
            score: None,
            unsure: false,
            twin_view: None,
        })
    }
}

/// Fills in the depth of frame `index` (see [`Learner::push_with`]).
pub type DepthFill<'a> = &'a mut dyn FnMut(usize, &mut RgbdFrame) -> Result<(), LearnError>;

/// The learner: feed it frames in order, then finish.
pub struct Learner {
    info: RecordingInfo,
    options: LearnOptions,
    stream: KeyframeStream<Box<dyn OperatingScore + Send>>,
    steps_from: Box<dyn StepExtractor + Send>,
    /// The pixels (at the change detection's resolution) that look at the plate.
    watched: Vec<bool>,
    previous: Option<Keyframe>,
    plan: Structure,
    occupancy: Occupancy,
    steps: Vec<StepRecord>,
    keyframes: Vec<KeyframeRecord>,
    unlearned: Vec<String>,
    frames: usize,
}

/// Thumbnails are this many times smaller than the frames.
const THUMBNAIL_FACTOR: usize = 8;

impl Learner {
    /// A learner for a recording described by `info`, judging frames with `score` and reading
    /// steps with `steps_from`.
    pub fn new(
        info: &RecordingInfo,
        options: LearnOptions,
        score: Box<dyn OperatingScore + Send>,
        steps_from: Box<dyn StepExtractor + Send>,
    ) -> Result<Learner, LearnError> {
        if info.plate != Plate::STANDARD {
            return Err(LearnError::PlateSize {
                width: info.plate.width,
                depth: info.plate.depth,
                expected: format!("{}x{}", Plate::STANDARD.width, Plate::STANDARD.depth),
            });
        }
        Ok(Learner {
            info: *info,
            options,
            stream: KeyframeStream::new(options.filter, score),
            steps_from,
            watched: plate_pixels(&info.camera, info.plate, options.change.factor),
            previous: None,
            plan: Structure::new(info.plate, Vec::new()),
            occupancy: Occupancy::new(info.plate),
            steps: Vec::new(),
            keyframes: Vec::new(),
            unlearned: Vec::new(),
            frames: 0,
        })
    }

    /// The baseline learner: the change judge and the rule-based steps.
    pub fn baseline(info: &RecordingInfo, options: LearnOptions) -> Result<Learner, LearnError> {
        Learner::new(
            info,
            options,
            Box::new(ChangeScore::for_fps(info.fps)),
            Box::new(BaselineSteps),
        )
    }

    /// A learner for `options.method`: the baseline, or the networks' pipeline with `nets`.
    pub fn for_method(
        info: &RecordingInfo,
        options: LearnOptions,
        nets: &crate::candidates::Networks,
    ) -> Result<Learner, LearnError> {
        match options.method {
            Method::Baseline => Learner::baseline(info, options),
            Method::Lfd | Method::Salfd => Learner::new(
                info,
                options,
                Box::new(NetScore::new(nets.keyframe.clone())),
                Box::new(crate::candidates::NetworkSteps::new(
                    nets.clone(),
                    info,
                    options.method,
                )),
            ),
        }
    }

    /// Takes frame `index` (they must come 0, 1, 2, … at the calibrated size).
    pub fn push(&mut self, index: usize, frame: RgbdFrame) -> Result<(), LearnError> {
        self.push_with(index, frame, &mut |_, _| Ok(()))
    }

    /// [`Learner::push`] for a frame that may come without its depth: `depth(i, frame)` fills
    /// in the depth of frame `i` when it becomes a keyframe (only keyframes are looked at in
    /// depth, so a reader need not decode every depth image).
    pub fn push_with(
        &mut self,
        index: usize,
        frame: RgbdFrame,
        depth: DepthFill,
    ) -> Result<(), LearnError> {
        if index != self.frames {
            return Err(LearnError::FrameOrder {
                expected: self.frames,
                got: index,
            });
        }
        let k = self.info.camera.intrinsics;
        if (frame.width, frame.height) != (k.width, k.height) {
            return Err(LearnError::FrameSize {
                index,
                width: frame.width,
                height: frame.height,
                expected_width: k.width,
                expected_height: k.height,
            });
        }
        self.frames += 1;
        if let (_, Some(mut keyframe)) = self.stream.push(frame) {
            depth(keyframe.frame, &mut keyframe.rgbd)?;
            self.take_keyframe(keyframe);
        }
        Ok(())
    }

    fn take_keyframe(&mut self, keyframe: Keyframe) {
        self.keyframes.push(KeyframeRecord {
            frame: keyframe.frame,
            stretch: keyframe.stretch.clone(),
            confidence: keyframe.confidence,
            thumbnail: Small::of(&keyframe.rgbd, THUMBNAIL_FACTOR),
        });
        if self.previous.is_none() {
            self.steps_from
                .first_keyframe(&keyframe, &self.info, &self.plan);
        }
        let Some(before) = self.previous.replace(keyframe) else {
            return;
        };
        let after = self.previous.as_ref().expect("just set");
        let change = Change::between(
            &before.rgbd,
            &after.rgbd,
            &self.options.change,
            Some(&self.watched),
        );
        let context = StepContext {
            info: &self.info,
            plan: &self.plan,
            occupancy: &self.occupancy,
            change: change.as_ref(),
            options: &self.options,
        };
        let Some(finding) = self.steps_from.extract(&before, after, &context) else {
            return;
        };
        let n = self.keyframes.len();
        match finding.brick {
            Ok(brick) => {
                self.occupancy.fill(self.plan.bricks.len(), &brick);
                self.plan.bricks.push(brick.clone());
                self.steps.push(StepRecord {
                    brick,
                    keyframes: (n - 2, n - 1),
                    candidates: finding.candidates,
                    score: finding.score,
                    unsure: finding.unsure,
                    views: finding
                        .twin_view
                        .map(|twin| (Small::of(&after.rgbd, THUMBNAIL_FACTOR), twin)),
                });
            }
            Err(reason) => self.unlearned.push(format!(
                "between keyframes at frames {} and {}: {reason}",
                before.frame, after.frame
            )),
        }
    }

    /// Ends the recording: the plan learned, or why the recording could not be learned.
    pub fn finish(self) -> Result<Learned, LearnError> {
        self.finish_with(&mut |_, _| Ok(()))
    }

    /// [`Learner::finish`] for frames pushed with [`Learner::push_with`].
    pub fn finish_with(mut self, depth: DepthFill) -> Result<Learned, LearnError> {
        let frames = self.frames;
        let min_still = self.stream.filter().min_still;
        let slack = 2 * self.options.filter.window.max(1);
        for mut keyframe in self.stream.finish() {
            depth(keyframe.frame, &mut keyframe.rgbd)?;
            self.take_keyframe(keyframe);
        }
        if frames == 0 {
            return Err(LearnError::Empty);
        }
        let (Some(first), Some(last)) = (self.keyframes.first(), self.keyframes.last()) else {
            return Err(LearnError::NoStill {
                frames,
                operating: self.stream.operating_frames(),
                min_still,
            });
        };
        if first.stretch.start > slack {
            return Err(LearnError::StartsOperating {
                first_still: first.stretch.start,
            });
        }
        if last.stretch.end + slack < frames {
            return Err(LearnError::EndsOperating {
                last_still: last.stretch.end - 1,
                frames,
            });
        }
        if self.keyframes.len() == 1 {
            return Err(LearnError::NothingPlaced { frames });
        }
        Ok(Learned {
            method: self.options.method,
            structure: self.plan,
            steps: self.steps,
            keyframes: self.keyframes,
            frames,
            unlearned: self.unlearned,
        })
    }
}

/// Frames decoded ahead of the learner, in parallel.
const READ_AHEAD: usize = 16;

/// Learns a recording on disk; `progress` hears of every frame. Colour images are decoded
/// [`READ_AHEAD`] at a time on rayon's pool while the learner works through the previous ones,
/// so memory stays bounded by two such chunks; depth images are decoded for keyframes only.
pub fn learn_recording(
    recording: &Recording,
    mut learner: Learner,
    mut progress: impl FnMut(usize) + Send,
) -> Result<Learned, LearnError> {
    use rayon::prelude::*;
    let read = |start: usize| -> Vec<Result<RgbdFrame, twin::TwinError>> {
        (start..(start + READ_AHEAD).min(recording.len()))
            .into_par_iter()
            .map(|i| recording.read_colour(i))
            .collect()
    };
    let mut depth = |i: usize, frame: &mut RgbdFrame| -> Result<(), LearnError> {
        frame.depth = recording.read_depth(i)?;
        Ok(())
    };
    let mut chunk = read(0);
    let mut start = 0;
    while !chunk.is_empty() {
        let next = start + chunk.len();
        let (ahead, done) = rayon::join(
            || read(next),
            || -> Result<(), LearnError> {
                for (offset, frame) in chunk.into_iter().enumerate() {
                    learner.push_with(start + offset, frame?, &mut depth)?;
                    progress(start + offset);
                }
                Ok(())
            },
        );
        done?;
        chunk = ahead;
        start = next;
    }
    learner.finish_with(&mut depth)
}
