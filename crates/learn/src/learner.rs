//! The learner: frames in recording order → keyframes → one step per pair of consecutive
//! keyframes that differ → the plan.
//!
//! Whether two keyframes differ is the step extractor's call: the baseline sees the colour
//! image only; the networks' steps also look at the depth (a brick pressed onto one of its own
//! colour barely changes the colour image), and SaLfD takes a change seen in the depth alone as
//! a brick only when the twin confirms a candidate whose footprint rose (the depth is noisier
//! than the colour: dropouts and flying pixels at edges move a few stud cells between still
//! frames; see [`crate::step`]).

use lego::{Occupancy, Plate, Structure};
use rgbd::{Recording, RecordingInfo, RgbdFrame};
use vision::Networks;

use crate::baseline::BaselineSteps;
use crate::change::{Change, plate_pixels};
use crate::error::LearnError;
use crate::keyframes::{ChangeScore, Keyframe, KeyframeStream, NetScore, OperatingScore};
use crate::learned::{KeyframeRecord, Learned, StepRecord};
use crate::options::{KeyframeJudge, LearnOptions, Method};
use crate::step::{NetworkSteps, StepContext, StepExtractor};
use crate::thumbnail::Thumbnail;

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
            Box::new(BaselineSteps::default()),
        )
    }

    /// A learner for `options.method`: the baseline, or the networks' pipeline with `nets`.
    pub fn for_method(
        info: &RecordingInfo,
        options: LearnOptions,
        nets: &Networks,
    ) -> Result<Learner, LearnError> {
        match options.method {
            Method::Baseline => Learner::baseline(info, options),
            Method::Lfd | Method::Salfd => {
                let score: Box<dyn OperatingScore + Send> = match options.keyframes {
                    KeyframeJudge::Method => {
                        Box::new(NetScore::new(nets.keyframe.clone(), info.fps))
                    }
                    KeyframeJudge::Differencing => Box::new(ChangeScore::for_fps(info.fps)),
                };
                let steps = NetworkSteps::new(nets.clone(), info, options.method);
                Learner::new(info, options, score, Box::new(steps))
            }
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
        for mut keyframe in self.stream.push(frame) {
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
            thumbnail: Thumbnail::of(&keyframe.rgbd, THUMBNAIL_FACTOR),
        });
        if self.previous.is_none() {
            self.steps_from
                .first_keyframe(&keyframe, &self.info, &self.plan);
        }
        let Some(before) = self.previous.replace(keyframe) else {
            return;
        };
        let after = self.previous.as_ref().expect("just set");
        let change = Change::detect(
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
                        .map(|twin| (Thumbnail::of(&after.rgbd, THUMBNAIL_FACTOR), twin)),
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
/// so memory stays bounded by two such chunks; depth images are decoded for keyframes only,
/// unless reading the colour needs the depth anyway ([`Recording::colour_needs_depth`]): then
/// each frame is read whole, once.
pub fn learn_recording(
    recording: &Recording,
    mut learner: Learner,
    mut progress: impl FnMut(usize) + Send,
) -> Result<Learned, LearnError> {
    use rayon::prelude::*;
    let whole = recording.colour_needs_depth();
    let read = |start: usize| -> Vec<Result<RgbdFrame, rgbd::RgbdError>> {
        (start..(start + READ_AHEAD).min(recording.len()))
            .into_par_iter()
            .map(|i| match whole {
                true => recording.read_frame(i),
                false => recording.read_colour(i),
            })
            .collect()
    };
    let mut depth = |i: usize, frame: &mut RgbdFrame| -> Result<(), LearnError> {
        if !whole {
            frame.depth = recording.read_depth(i)?;
        }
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
