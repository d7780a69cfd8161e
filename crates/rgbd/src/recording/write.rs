//! Writing a recording, atomically: frames and metadata go to a temporary directory beside the
//! destination, which is renamed into place only when complete, so a reader never finds half a
//! recording.

use std::fs;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use image::codecs::jpeg::JpegEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};

use super::layout::{
    COLOUR_DIR, DEPTH_DIR, INTRINSIC_FILE, IntrinsicJson, RECORDING_FILE, RecordingInfo, frame_name,
};
use crate::error::RgbdError;
use crate::frame::RgbdFrame;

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

/// A recording being written: frames go in (from several threads at once, if wanted), then
/// [`RecordingWriter::finish`] writes the metadata and moves the whole into place. Dropped
/// unfinished, it removes what it wrote.
#[derive(Debug)]
pub struct RecordingWriter {
    dir: PathBuf,
    staging: PathBuf,
    format: ColourFormat,
    finished: bool,
}

impl RecordingWriter {
    /// Starts a recording in `dir`, which must not exist or be empty.
    pub fn create(dir: &Path, format: ColourFormat) -> Result<RecordingWriter, RgbdError> {
        if dir.exists() {
            let empty = fs::read_dir(dir)
                .map_err(|e| RgbdError::io(dir, e))?
                .next()
                .is_none();
            if !empty {
                return Err(RgbdError::malformed(
                    dir,
                    "exists and is not empty; choose another output directory",
                ));
            }
        }
        let staging = staging_sibling(dir);
        if staging.exists() {
            fs::remove_dir_all(&staging).map_err(|e| RgbdError::io(&staging, e))?;
        }
        let writer = RecordingWriter {
            dir: dir.to_path_buf(),
            staging,
            format,
            finished: false,
        };
        for sub in [COLOUR_DIR, DEPTH_DIR] {
            let path = writer.staging.join(sub);
            fs::create_dir_all(&path).map_err(|e| RgbdError::io(&path, e))?;
        }
        Ok(writer)
    }

    /// The directory being written, for files of the recording's own beside the layout's
    /// (a synthetic recording's truth): it becomes the destination when finished.
    pub fn staging_dir(&self) -> &Path {
        &self.staging
    }

    /// Writes frame `index`: its colour image in the writer's format and its depth as a 16-bit
    /// PNG.
    pub fn write_frame(&self, index: usize, frame: &RgbdFrame) -> Result<(), RgbdError> {
        let colour_path = self
            .staging
            .join(COLOUR_DIR)
            .join(frame_name(index, self.format.extension()));
        let file = fs::File::create(&colour_path).map_err(|e| RgbdError::io(&colour_path, e))?;
        let colour = frame.colour_image();
        let encoded = match self.format {
            ColourFormat::Png => colour.write_with_encoder(fast_png(file)),
            ColourFormat::Jpeg => {
                colour.write_with_encoder(JpegEncoder::new_with_quality(BufWriter::new(file), 95))
            }
        };
        encoded.map_err(|e| RgbdError::malformed(&colour_path, e.to_string()))?;
        let depth_path = self.staging.join(DEPTH_DIR).join(frame_name(index, "png"));
        let file = fs::File::create(&depth_path).map_err(|e| RgbdError::io(&depth_path, e))?;
        frame
            .depth_image()
            .write_with_encoder(fast_png(file))
            .map_err(|e| RgbdError::malformed(&depth_path, e.to_string()))
    }

    /// Writes `camera_intrinsic.json` and `recording.json` for `info` and moves the recording
    /// into place.
    pub fn finish(mut self, info: &RecordingInfo) -> Result<(), RgbdError> {
        write_json(
            &self.staging.join(INTRINSIC_FILE),
            &IntrinsicJson::of(&info.camera.intrinsics),
        )?;
        write_json(&self.staging.join(RECORDING_FILE), &info.json())?;
        if self.dir.exists() {
            fs::remove_dir(&self.dir).map_err(|e| RgbdError::io(&self.dir, e))?;
        }
        fs::rename(&self.staging, &self.dir).map_err(|e| RgbdError::io(&self.dir, e))?;
        self.finished = true;
        Ok(())
    }
}

impl Drop for RecordingWriter {
    fn drop(&mut self) {
        if !self.finished {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

/// A PNG encoder that favours speed: a recording is written at the camera's rate.
fn fast_png(file: fs::File) -> PngEncoder<BufWriter<fs::File>> {
    PngEncoder::new_with_quality(BufWriter::new(file), CompressionType::Fast, FilterType::Sub)
}

/// Where a recording for `dir` is staged: a hidden sibling, on the same file system.
fn staging_sibling(dir: &Path) -> PathBuf {
    let name = dir
        .file_name()
        .map_or_else(|| "recording".into(), |n| n.to_string_lossy().into_owned());
    dir.with_file_name(format!(".{name}.tmp{}", std::process::id()))
}

/// Writes `value` as pretty JSON with a final newline, naming the file in any error.
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), RgbdError> {
    fs::write(path, json_text(value)).map_err(|e| RgbdError::io(path, e))
}

/// [`write_json`] through [`lego::atomic::write`]: a reader never sees half a file.
pub(super) fn write_json_atomically(
    path: &Path,
    value: &impl serde::Serialize,
) -> Result<(), RgbdError> {
    lego::atomic::write(path, json_text(value).as_bytes()).map_err(|e| RgbdError::io(path, e))
}

/// `value` as pretty JSON with a final newline.
fn json_text(value: &impl serde::Serialize) -> String {
    let mut text = serde_json::to_string_pretty(value).expect("recording JSON serialises");
    text.push('\n');
    text
}
