//! Writing a demonstration to disk, atomically ([`RecordingWriter`]): frames rendered a batch
//! at a time and encoded in parallel, then the metadata and the truth.

use std::path::Path;

use rayon::prelude::*;
use rgbd::recording::{PoseJson, write_json};
use rgbd::{ColourFormat, RecordingInfo, RecordingWriter, RgbdError};

use super::truth::{TRUTH_FILE, Truth};
use crate::demo::{DemoFrame, Demonstration};

/// Frames rendered before they are encoded together.
const BATCH: usize = 8;

/// Writes every frame of `demo`, its metadata and its truth to `dir`, which must not exist or
/// be empty. `progress` is called with the number of frames written so far.
pub fn write_demonstration(
    demo: &Demonstration,
    dir: &Path,
    format: ColourFormat,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<RecordingInfo, RgbdError> {
    let writer = RecordingWriter::create(dir, format)?;
    let mut labels = Vec::with_capacity(demo.len());
    let mut frames = demo.frames();
    loop {
        let batch: Vec<DemoFrame> = frames.by_ref().take(BATCH).collect();
        if batch.is_empty() {
            break;
        }
        batch
            .par_iter()
            .try_for_each(|f| writer.write_frame(f.label.index, &f.rgbd))?;
        labels.extend(batch.iter().map(|f| f.label));
        progress(labels.len());
    }
    let info = RecordingInfo::new(
        *demo.calibration(),
        demo.options().fps,
        labels.len(),
        demo.structure().plate,
    );
    let task_text = lego::formats::task_json::write(demo.structure(), &Default::default());
    let real = demo.real().camera;
    let truth = Truth {
        seed: demo.options().seed,
        world: demo.room().world.clone(),
        task: serde_json::from_str(&task_text).expect("task JSON parses"),
        true_camera: PoseJson::of(&real.pose),
        true_focal: [real.intrinsics.fx, real.intrinsics.fy],
        frames: labels,
    };
    write_json(&writer.staging_dir().join(TRUTH_FILE), &truth)?;
    writer.finish(&info)?;
    Ok(info)
}
