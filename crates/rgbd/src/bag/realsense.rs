//! A RealSense SDK recording (`.bag`, file versions 2–4) as a recording's frames: the depth
//! stream and the colour stream found by their topics, each depth frame paired with the colour
//! frame nearest it in capture time (its header's stamp, the camera's clock, as librealsense
//! pairs them), depth converted to the L515's unit and colour registered to depth with the
//! bag's intrinsics, distortion and extrinsics.

use std::path::Path;

use glam::{DMat3, DVec3};

use super::messages::{
    CameraInfo, Image, decode_f32, decode_key_value, decode_stream_fps, decode_transform,
    decode_u32,
};
use super::reader::{BagReader, MessageRef};
use super::register::{ColourSensor, Distortion, register_colour};
use super::topics;
use crate::camera::{DEPTH_UNIT_M, Intrinsics};
use crate::error::RgbdError;
use crate::frame::depth_counts;

/// One stream of the bag: where its frames are and how they are to be read.
#[derive(Clone, Debug)]
struct Stream {
    info: CameraInfoSummary,
    frames: Vec<MessageRef>,
}

#[derive(Clone, Copy, Debug)]
struct CameraInfoSummary {
    intrinsics: Intrinsics,
    distortion: Distortion,
}

/// An opened RealSense bag with its frames paired.
#[derive(Clone, Debug)]
pub struct RealSenseBag {
    reader: BagReader,
    depth: Stream,
    colour: ColourSensor,
    /// Metres per count of the bag's depth images where frames do not state it.
    depth_unit_m: f64,
    /// Per recording frame: its depth message and its colour message.
    pairs: Vec<(MessageRef, MessageRef)>,
    fps: f64,
}

impl RealSenseBag {
    /// Opens the bag at `path` and pairs its depth and colour frames.
    pub fn open(path: &Path) -> Result<RealSenseBag, RgbdError> {
        let reader = BagReader::open(path)?;
        let bad = |m: String| RgbdError::malformed(path, m);
        file_version(&reader).map_err(bad)?;
        let depth_topics = topics::find_stream(&reader, "Depth").map_err(bad)?;
        let colour_topics = topics::find_stream(&reader, "Color").map_err(bad)?;
        let depth = stream(&reader, &depth_topics)?;
        let colour = stream(&reader, &colour_topics)?;
        let (rotation, translation) =
            extrinsics(&reader, &depth_topics, &colour_topics, &depth, &colour)?;
        let colour_sensor = ColourSensor {
            intrinsics: colour.info.intrinsics,
            distortion: colour.info.distortion,
            rotation,
            translation,
        };
        let depth_unit_m = depth_unit(&reader, &depth_topics)?;
        let stamps = |s: &Stream| -> Result<Vec<f64>, RgbdError> {
            use rayon::prelude::*;
            s.frames
                .par_iter()
                .map(|m| frame_stamp(&reader, m))
                .collect()
        };
        let (depth_stamps, colour_stamps) = (stamps(&depth)?, stamps(&colour)?);
        let fps = frame_rate(&depth_stamps)
            .or(stream_fps(&reader, &depth_topics))
            .ok_or_else(|| bad("its depth stream states no frame rate".into()))?;
        let pairs = pair_frames(&depth, &depth_stamps, &colour, &colour_stamps, fps);
        if pairs.is_empty() {
            return Err(bad(
                "holds no depth frame with a colour frame beside it in time".into(),
            ));
        }
        Ok(RealSenseBag {
            reader,
            depth,
            colour: colour_sensor,
            depth_unit_m,
            pairs,
            fps,
        })
    }

    /// The depth stream's intrinsics: the recording's image size and calibration.
    pub fn depth_intrinsics(&self) -> Intrinsics {
        self.depth.info.intrinsics
    }

    /// The frame rate of the depth frames' stamps.
    pub fn fps(&self) -> f64 {
        self.fps
    }

    /// Number of paired frames.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// True when no frames pair (never for an opened bag).
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// The colour sensor its colour is registered from; `None` where the colour stream is
    /// aligned to depth already.
    pub fn colour_sensor(&self) -> Option<ColourSensor> {
        (!self.colour_is_aligned()).then_some(self.colour)
    }

    /// True when the colour stream is aligned to depth already; else reading a frame's colour
    /// registers it through that frame's depth.
    pub fn colour_is_aligned(&self) -> bool {
        self.colour.is_aligned_to(&self.depth.info.intrinsics)
    }

    /// Frame `index`'s depth in counts of [`DEPTH_UNIT_M`], row by row.
    pub fn read_depth(&self, index: usize) -> Result<Vec<u16>, RgbdError> {
        let bytes = self.reader.read(&self.pairs[index].0)?;
        let image = Image::decode(&bytes).map_err(|m| self.bad(index, m))?;
        let k = self.depth.info.intrinsics;
        let unit = image.depth_units.map_or(self.depth_unit_m, f64::from);
        depth_pixels(&image, &k, unit).map_err(|m| self.bad(index, m))
    }

    /// Frame `index`'s colour registered to its depth, RGB8 at the depth image's size: each
    /// depth pixel's point found through `depth_k`, the depth sensor's intrinsics as calibrated
    /// (the bag's own, or a calibration's: a focal length 1 % off moves the colour against depth
    /// by up to 3 pixels at the image's edge, which reads as the camera a stud off).
    pub fn read_colour(&self, index: usize, depth_k: &Intrinsics) -> Result<Vec<u8>, RgbdError> {
        self.read_colour_with(index, None, depth_k)
    }

    /// Frame `index`'s registered colour ([`RealSenseBag::read_colour`]) and its depth, each read
    /// once.
    pub fn read_frame(
        &self,
        index: usize,
        depth_k: &Intrinsics,
    ) -> Result<(Vec<u8>, Vec<u16>), RgbdError> {
        let depth = self.read_depth(index)?;
        Ok((self.read_colour_with(index, Some(&depth), depth_k)?, depth))
    }

    /// Frame `index`'s registered colour, registered through `depth` where the caller has
    /// read it already.
    fn read_colour_with(
        &self,
        index: usize,
        depth: Option<&[u16]>,
        depth_k: &Intrinsics,
    ) -> Result<Vec<u8>, RgbdError> {
        let bytes = self.reader.read(&self.pairs[index].1)?;
        let image = Image::decode(&bytes).map_err(|m| self.bad(index, m))?;
        let rgb = colour_pixels(&image, &self.colour.intrinsics).map_err(|m| self.bad(index, m))?;
        if self.colour_is_aligned() {
            return Ok(rgb);
        }
        let read;
        let depth = match depth {
            Some(depth) => depth,
            None => {
                read = self.read_depth(index)?;
                &read
            }
        };
        Ok(register_colour(&rgb, &self.colour, depth, depth_k))
    }

    fn bad(&self, index: usize, message: String) -> RgbdError {
        RgbdError::malformed(self.reader.path(), format!("frame {index}: {message}"))
    }
}

fn file_version(reader: &BagReader) -> Result<u32, String> {
    let refs = reader.messages_on(topics::FILE_VERSION);
    let first = refs
        .first()
        .ok_or("has no /file_version: it is a ROS bag but not one the RealSense SDK wrote")?;
    let version = decode_u32(&reader.read(first).map_err(|e| e.to_string())?)?;
    if !(2..=4).contains(&version) {
        return Err(format!(
            "is a RealSense recording of file version {version}; salfd reads versions 2 to 4"
        ));
    }
    Ok(version)
}

fn stream(reader: &BagReader, topics: &topics::StreamTopics) -> Result<Stream, RgbdError> {
    let bad = |m: String| RgbdError::malformed(reader.path(), m);
    let info_ref = reader
        .messages_on(&topics.camera_info)
        .into_iter()
        .next()
        .ok_or_else(|| bad(format!("has no {}", topics.camera_info)))?;
    let info = CameraInfo::decode(&reader.read(&info_ref)?).map_err(bad)?;
    let distortion = match info.model.as_str() {
        "None" | "" => Distortion::None,
        "Brown Conrady" | "plumb_bob" | "Modified Brown Conrady" => {
            Distortion::BrownConrady(info.coefficients)
        }
        "Inverse Brown Conrady" => Distortion::InverseBrownConrady(info.coefficients),
        other => {
            return Err(bad(format!(
                "{}: distortion model '{other}' is not one salfd can register colour through",
                topics.camera_info
            )));
        }
    };
    crate::recording::bounds::check_intrinsics(&info.intrinsics)
        .map_err(|m| bad(format!("{}: {m}", topics.camera_info)))?;
    Ok(Stream {
        info: CameraInfoSummary {
            intrinsics: info.intrinsics,
            distortion,
        },
        frames: reader.messages_on(&topics.image),
    })
}

/// The transform taking depth-sensor coordinates to colour-sensor coordinates: from the two
/// streams' transforms from their group's reference stream; the identity, when the bag states
/// none, only for colour already aligned to depth.
fn extrinsics(
    reader: &BagReader,
    depth_topics: &topics::StreamTopics,
    colour_topics: &topics::StreamTopics,
    depth: &Stream,
    colour: &Stream,
) -> Result<(DMat3, DVec3), RgbdError> {
    let bad = |m: String| RgbdError::malformed(reader.path(), m);
    let read = |topic: &str| -> Result<Option<(DMat3, DVec3)>, RgbdError> {
        match reader.messages_on(topic).first() {
            None => Ok(None),
            Some(m) => decode_transform(&reader.read(m)?)
                .map(Some)
                .map_err(|e| bad(format!("{topic}: {e}"))),
        }
    };
    for group in topics::extrinsic_groups(reader, depth_topics) {
        let (Some((rd, td)), Some((rc, tc))) = (
            read(&depth_topics.extrinsics(group))?,
            read(&colour_topics.extrinsics(group))?,
        ) else {
            continue;
        };
        let rotation = rc * rd.transpose();
        return Ok((rotation, tc - rotation * td));
    }
    if colour.info.intrinsics == depth.info.intrinsics && colour.info.distortion.is_none() {
        return Ok((DMat3::IDENTITY, DVec3::ZERO));
    }
    Err(bad(
        "states no extrinsics between its depth and colour streams (tf topics), and its colour \
         is not aligned to depth; record it with the RealSense SDK or realsense-viewer"
            .into(),
    ))
}

/// Metres per depth count: the Depth Units option (file versions 3–4, or a version 2 property).
fn depth_unit(reader: &BagReader, topics: &topics::StreamTopics) -> Result<f64, RgbdError> {
    for topic in topics.depth_unit_options() {
        if let Some(m) = reader.messages_on(&topic).first() {
            let unit = decode_f32(&reader.read(m)?)
                .map_err(|e| RgbdError::malformed(reader.path(), format!("{topic}: {e}")))?;
            if unit > 0.0 {
                return Ok(f64::from(unit));
            }
        }
    }
    for m in reader.messages_on(&topics.property()) {
        let (key, value) = decode_key_value(&reader.read(&m)?)
            .map_err(|e| RgbdError::malformed(reader.path(), e))?;
        if key == "Depth Units"
            && let Ok(unit) = value.trim().parse::<f64>()
            && unit > 0.0
        {
            return Ok(unit);
        }
    }
    // Frames may still state their unit; without it a frame is refused when read.
    Ok(0.0)
}

/// A frame's capture time in seconds: its header's stamp (the camera's clock), read from the
/// message's first bytes.
fn frame_stamp(reader: &BagReader, m: &MessageRef) -> Result<f64, RgbdError> {
    let head = reader.read_head(m, 12)?;
    let stamp = super::ros::Decoder::new(&head, "sensor_msgs/Image")
        .header_stamp()
        .map_err(|e| RgbdError::malformed(reader.path(), e))?;
    Ok(stamp.seconds())
}

fn stream_fps(reader: &BagReader, topics: &topics::StreamTopics) -> Option<f64> {
    let m = reader.messages_on(&topics.stream_info).into_iter().next()?;
    let fps = decode_stream_fps(&reader.read(&m).ok()?).ok()?;
    (fps > 0).then_some(f64::from(fps))
}

/// The frame rate of a stream's timestamps: one over the median step, where there are steps.
fn frame_rate(stamps: &[f64]) -> Option<f64> {
    let mut steps: Vec<f64> = stamps
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|s| *s > 0.0)
        .collect();
    if steps.is_empty() {
        return None;
    }
    steps.sort_by(f64::total_cmp);
    Some(1.0 / steps[steps.len() / 2])
}

/// Each depth frame with the colour frame nearest it in time; depth frames with no colour
/// frame within half a frame period are left out (colour starting late or ending early).
fn pair_frames(
    depth: &Stream,
    depth_stamps: &[f64],
    colour: &Stream,
    colour_stamps: &[f64],
    fps: f64,
) -> Vec<(MessageRef, MessageRef)> {
    let mut pairs = Vec::new();
    let mut j = 0;
    for (d, &t) in depth.frames.iter().zip(depth_stamps) {
        while j + 1 < colour_stamps.len()
            && (colour_stamps[j + 1] - t).abs() <= (colour_stamps[j] - t).abs()
        {
            j += 1;
        }
        if let Some(&tc) = colour_stamps.get(j)
            && (tc - t).abs() <= 0.5 / fps
        {
            pairs.push((*d, colour.frames[j]));
        }
    }
    pairs
}

/// A depth image's pixels in counts of [`DEPTH_UNIT_M`].
fn depth_pixels(image: &Image, k: &Intrinsics, unit_m: f64) -> Result<Vec<u16>, String> {
    if image.encoding != "mono16" && image.encoding != "16UC1" {
        return Err(format!(
            "the depth image is '{}', not 16-bit depth (mono16)",
            image.encoding
        ));
    }
    if unit_m.is_nan() || unit_m <= 0.0 {
        return Err("the bag states no depth unit (the Depth Units option)".into());
    }
    let rows = rows(image, k, 2)?;
    let scale = unit_m / DEPTH_UNIT_M;
    let same_unit = (scale - 1.0).abs() < 1e-6;
    let mut out = Vec::with_capacity(k.width as usize * k.height as usize);
    for row in rows {
        let raw = row.chunks_exact(2).map(|px| match image.big_endian {
            true => u16::from_be_bytes([px[0], px[1]]),
            false => u16::from_le_bytes([px[0], px[1]]),
        });
        if same_unit {
            out.extend(raw);
        } else {
            out.extend(raw.map(|d| match d {
                0 => 0,
                d => depth_counts((f64::from(d) * unit_m) as f32),
            }));
        }
    }
    Ok(out)
}

/// A colour image's pixels as RGB8.
fn colour_pixels(image: &Image, k: &Intrinsics) -> Result<Vec<u8>, String> {
    let (channels, order): (usize, [usize; 3]) = match image.encoding.as_str() {
        "rgb8" => (3, [0, 1, 2]),
        "bgr8" => (3, [2, 1, 0]),
        "rgba8" => (4, [0, 1, 2]),
        "bgra8" => (4, [2, 1, 0]),
        other => {
            return Err(format!(
                "the colour image is '{other}'; salfd reads rgb8, bgr8, rgba8 and bgra8 (record \
                 colour as RGB8)"
            ));
        }
    };
    let mut out = Vec::with_capacity(3 * k.width as usize * k.height as usize);
    for row in rows(image, k, channels)? {
        if channels == 3 && order == [0, 1, 2] {
            out.extend_from_slice(row);
        } else {
            for px in row.chunks_exact(channels) {
                out.extend(order.map(|c| px[c]));
            }
        }
    }
    Ok(out)
}

/// The image's rows of `width * bytes_per_pixel` bytes, checked against the stream's size.
fn rows<'a>(
    image: &'a Image,
    k: &Intrinsics,
    bytes_per_pixel: usize,
) -> Result<impl Iterator<Item = &'a [u8]>, String> {
    if (image.width, image.height) != (k.width, k.height) {
        return Err(format!(
            "the image is {}x{} but its stream's camera_info says {}x{}",
            image.width, image.height, k.width, k.height
        ));
    }
    let (row_len, step) = (k.width as usize * bytes_per_pixel, image.step as usize);
    if step < row_len || image.data.len() < step * k.height as usize {
        return Err(format!(
            "the image holds {} bytes in rows of {step}, too few for {}x{} at {bytes_per_pixel} \
             bytes a pixel",
            image.data.len(),
            k.width,
            k.height
        ));
    }
    Ok(image
        .data
        .chunks(step)
        .take(k.height as usize)
        .map(move |r| &r[..row_len]))
}
