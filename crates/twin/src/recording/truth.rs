//! `truth.json`: what a synthetic recording really shows.

use rgbd::recording::{PoseJson, read_json};
use rgbd::{Recording, RgbdError};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::demo::FrameLabel;

/// The truth's file name inside a recording directory.
pub const TRUTH_FILE: &str = "truth.json";

/// `truth.json` of a synthetic recording.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Truth {
    /// The seed the demonstration was made with.
    pub seed: u64,
    /// The world its set-up was drawn from.
    #[serde(default = "default_world")]
    pub world: String,
    /// The plan as demonstrated, in the authors' task JSON form.
    pub task: Value,
    /// The camera that really recorded (the calibration plus its error).
    pub true_camera: PoseJson,
    /// The real camera's focal lengths `[fx, fy]`, pixels.
    pub true_focal: [f64; 2],
    /// Per-frame labels.
    pub frames: Vec<FrameLabel>,
}

fn default_world() -> String {
    "default".into()
}

/// The synthetic truth of `recording`, if it has a `truth.json`, checked to label every frame.
pub fn read_truth(recording: &Recording) -> Result<Option<Truth>, RgbdError> {
    let path = recording.path.join(TRUTH_FILE);
    if !path.exists() {
        return Ok(None);
    }
    let truth: Truth = read_json(&path)?;
    if truth.frames.len() != recording.len() {
        return Err(RgbdError::malformed(
            &path,
            format!(
                "labels {} frames, the recording has {}",
                truth.frames.len(),
                recording.len()
            ),
        ));
    }
    Ok(Some(truth))
}
