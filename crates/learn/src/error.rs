//! What can keep a recording from being learned.

use std::path::PathBuf;

use thiserror::Error;

/// Why a recording could not be learned. Each names what was found.
#[derive(Debug, Error)]
pub enum LearnError {
    /// The recording could not be read.
    #[error(transparent)]
    Recording(#[from] rgbd::RgbdError),
    /// No frames arrived.
    #[error("the recording has no frames")]
    Empty,
    /// A frame arrived out of order.
    #[error("frame {got} arrived where frame {expected} was due (frames out of order or missing)")]
    FrameOrder {
        /// The index that was due.
        expected: usize,
        /// The index that came.
        got: usize,
    },
    /// A frame of the wrong size.
    #[error(
        "frame {index} is {width}x{height}, the calibration says {expected_width}x{expected_height}"
    )]
    FrameSize {
        /// The frame.
        index: usize,
        /// Its width.
        width: u32,
        /// Its height.
        height: u32,
        /// The calibrated width.
        expected_width: u32,
        /// The calibrated height.
        expected_height: u32,
    },
    /// The recording is of another plate than the one the pipeline learns on.
    #[error("the recording is of a {width}x{depth} plate; salfd learns on the {expected} plate")]
    PlateSize {
        /// Studs along x.
        width: u32,
        /// Studs along y.
        depth: u32,
        /// The supported plate, in words.
        expected: String,
    },
    /// No still scene was found at all.
    #[error(
        "no still scene in {frames} frames: the hand (or motion) is in view in {operating} of them \
         and no still stretch lasts {min_still} frames"
    )]
    NoStill {
        /// Frames read.
        frames: usize,
        /// Frames judged operating.
        operating: usize,
        /// The shortest still stretch that counts.
        min_still: usize,
    },
    /// The recording does not begin with a still view of the plate.
    #[error(
        "the recording starts with the hand in view: the first still scene begins at frame {first_still}, \
         so the plate before the first brick was never seen"
    )]
    StartsOperating {
        /// The first frame of the first still stretch.
        first_still: usize,
    },
    /// The recording ends before the hand has left.
    #[error(
        "the hand never leaves after frame {last_still}: the recording ends (at frame {frames}) \
         before the last step could be seen still"
    )]
    EndsOperating {
        /// The last still frame.
        last_still: usize,
        /// Frames read.
        frames: usize,
    },
    /// Only one still scene: nothing was placed.
    #[error("only one still scene in {frames} frames: no operation to learn")]
    NothingPlaced {
        /// Frames read.
        frames: usize,
    },
    /// Steps were seen but not learned.
    #[error("{} of the operations could not be learned: {}", .0.len(), .0.join("; "))]
    Unlearned(Vec<String>),
    /// A network's weights could not be loaded.
    #[error("weights: {0}")]
    Weights(String),
    /// Writing an output failed.
    #[error("cannot write {}: {message}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
}
