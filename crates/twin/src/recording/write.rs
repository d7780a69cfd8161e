//! Writing a demonstration to disk, atomically: everything goes to a temporary directory beside
//! the destination, which is renamed into place only when complete.

use std::fs;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use image::codecs::jpeg::JpegEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use rayon::prelude::*;

use super::layout::{
    COLOUR_DIR, DEPTH_DIR, INTRINSIC_FILE, IntrinsicJson, PoseJson, RECORDING_FILE, RecordingInfo,
    TRUTH_FILE, Truth, frame_name,
};
use crate::demo::{DemoFrame, Demonstration};
use crate::error::TwinError;

/// How colour frames are stored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ColourFormat {
    /// Lossless PNG.
    #[default]
    Png,
    /// JPEG at quality 95 (Open3D's recorder's choice; a tenth of the size).
    Jpeg,
}

impl ColourFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            ColourFormat::Png => "png",
            ColourFormat::Jpeg => "jpg",
        }
    }
}

/// Frames rendered before they are encoded together.
const BATCH: usize = 8;

/// Writes every frame of `demo` and its metadata to `dir`, which must not exist or be empty.
/// `progress` is called with the number of frames written so far.
pub fn write_demonstration(
    demo: &Demonstration,
    dir: &Path,
    format: ColourFormat,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<RecordingInfo, TwinError> {
    if dir.exists() {
        let empty = fs::read_dir(dir)
            .map_err(|e| TwinError::io(dir, e))?
            .next()
            .is_none();
        if !empty {
            return Err(TwinError::malformed(
                dir,
                "exists and is not empty; choose another output directory",
            ));
        }
    }
    let tmp = temporary_sibling(dir);
    if tmp.exists() {
        fs::remove_dir_all(&tmp).map_err(|e| TwinError::io(&tmp, e))?;
    }
    let result = write_into(demo, &tmp, format, progress).and_then(|info| {
        if dir.exists() {
            fs::remove_dir(dir).map_err(|e| TwinError::io(dir, e))?;
        }
        fs::rename(&tmp, dir).map_err(|e| TwinError::io(dir, e))?;
        Ok(info)
    });
    if result.is_err() {
        let _ = fs::remove_dir_all(&tmp);
    }
    result
}

fn temporary_sibling(dir: &Path) -> PathBuf {
    let name = dir
        .file_name()
        .map_or_else(|| "recording".into(), |n| n.to_string_lossy().into_owned());
    dir.with_file_name(format!(".{name}.tmp{}", std::process::id()))
}

fn write_into(
    demo: &Demonstration,
    root: &Path,
    format: ColourFormat,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<RecordingInfo, TwinError> {
    for sub in [COLOUR_DIR, DEPTH_DIR] {
        let path = root.join(sub);
        fs::create_dir_all(&path).map_err(|e| TwinError::io(&path, e))?;
    }
    let mut labels = Vec::with_capacity(demo.len());
    let mut frames = demo.frames();
    loop {
        let batch: Vec<DemoFrame> = frames.by_ref().take(BATCH).collect();
        if batch.is_empty() {
            break;
        }
        batch
            .par_iter()
            .try_for_each(|f| write_frame(root, f, format))?;
        labels.extend(batch.iter().map(|f| f.label));
        progress(labels.len());
    }
    let calibration = *demo.calibration();
    let info = RecordingInfo::new(
        calibration,
        demo.options().fps,
        labels.len(),
        demo.structure().plate,
    );
    write_json(
        &root.join(INTRINSIC_FILE),
        &IntrinsicJson::of(&calibration.intrinsics),
    )?;
    write_json(&root.join(RECORDING_FILE), &info.json())?;
    let task_text = lego::formats::task_json::write(demo.structure(), &Default::default());
    let real = demo.real().camera;
    let truth = Truth {
        seed: demo.options().seed,
        task: serde_json::from_str(&task_text).expect("task JSON parses"),
        true_camera: PoseJson::of(&real.pose),
        true_focal: [real.intrinsics.fx, real.intrinsics.fy],
        frames: labels,
    };
    write_json(&root.join(TRUTH_FILE), &truth)?;
    Ok(info)
}

fn write_frame(root: &Path, frame: &DemoFrame, format: ColourFormat) -> Result<(), TwinError> {
    let index = frame.label.index;
    let colour_path = root
        .join(COLOUR_DIR)
        .join(frame_name(index, format.extension()));
    let file = fs::File::create(&colour_path).map_err(|e| TwinError::io(&colour_path, e))?;
    let colour = frame.rgbd.colour_image();
    let encoded = match format {
        ColourFormat::Png => colour.write_with_encoder(PngEncoder::new_with_quality(
            BufWriter::new(file),
            CompressionType::Fast,
            FilterType::Sub,
        )),
        ColourFormat::Jpeg => {
            colour.write_with_encoder(JpegEncoder::new_with_quality(BufWriter::new(file), 95))
        }
    };
    encoded.map_err(|e| TwinError::malformed(&colour_path, e.to_string()))?;
    let depth_path = root.join(DEPTH_DIR).join(frame_name(index, "png"));
    let file = fs::File::create(&depth_path).map_err(|e| TwinError::io(&depth_path, e))?;
    frame
        .rgbd
        .depth_image()
        .write_with_encoder(PngEncoder::new_with_quality(
            BufWriter::new(file),
            CompressionType::Fast,
            FilterType::Sub,
        ))
        .map_err(|e| TwinError::malformed(&depth_path, e.to_string()))
}

fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), TwinError> {
    let mut text = serde_json::to_string_pretty(value).expect("recording JSON serialises");
    text.push('\n');
    fs::write(path, text).map_err(|e| TwinError::io(path, e))
}
