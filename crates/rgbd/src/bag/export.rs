//! Writing a RealSense SDK recording (`.bag`, file version 4) that librealsense plays back as a
//! device with a depth sensor and a colour sensor: the static description (file version,
//! device and sensor names, stream infos, intrinsics, the Depth Units option, extrinsics) at
//! the SDK's static time, then each frame's depth and colour images at its capture time.

use std::path::Path;

use glam::{DMat3, DVec3};

use super::BagTime;
use super::messages::{
    CAMERA_INFO, CameraInfo, FLOAT32, IMAGE, Image, KEY_VALUE, STREAM_INFO, STRING, TRANSFORM,
    UINT32, encode_key_value, encode_stream_info, encode_string, encode_transform,
};
use super::register::{ColourSensor, Distortion};
use super::topics::{DEVICE_INFO, FILE_VERSION, StreamTopics};
use super::writer::{BagWriter, Compression, MessageType};
use crate::camera::{DEPTH_UNIT_M, Intrinsics};
use crate::error::RgbdError;

/// The RealSense file version written.
const FILE_VERSION_WRITTEN: u32 = 4;
/// The SDK's time of static information; readers drop messages before it.
const STATIC_TIME: BagTime = BagTime { secs: 0, nsecs: 1 };
/// The first frame's capture time (after the static time, as the SDK's recorder has it).
const FIRST_FRAME_S: f64 = 1e-6;
/// Extrinsics group of the two streams (depth is its reference).
const EXTRINSICS_GROUP: u32 = 0;

/// What the bag's two streams are.
#[derive(Clone, Copy, Debug)]
pub struct BagStreams {
    /// The depth sensor's intrinsics (depth in counts of [`DEPTH_UNIT_M`]).
    pub depth: Intrinsics,
    /// The colour sensor, as seen from the depth sensor.
    pub colour: ColourSensor,
    /// Frames per second.
    pub fps: f64,
}

/// A RealSense bag being written frame by frame; dropped unfinished, it leaves nothing.
pub struct RealSenseWriter {
    bag: BagWriter,
    streams: BagStreams,
    depth_conn: u32,
    colour_conn: u32,
    frames: u32,
}

impl RealSenseWriter {
    /// Starts a bag at `path` with `streams`' description.
    pub fn create(
        path: &Path,
        streams: BagStreams,
        compression: Compression,
    ) -> Result<RealSenseWriter, RgbdError> {
        let mut bag = BagWriter::create(path, compression)?;
        let depth = StreamTopics::new(0, "Depth");
        let colour = StreamTopics::new(1, "Color");
        let mut put = |topic: &str, kind: &MessageType, message: Vec<u8>| {
            let conn = bag.connect(topic, kind);
            bag.write(conn, STATIC_TIME, &message)
        };
        put(
            FILE_VERSION,
            &UINT32,
            FILE_VERSION_WRITTEN.to_le_bytes().to_vec(),
        )?;
        for (key, value) in [
            ("Name", "salfd digital twin (RealSense L515 layout)"),
            ("Serial Number", "00000000"),
            ("Product Line", "L500"),
        ] {
            put(DEVICE_INFO, &KEY_VALUE, encode_key_value(key, value))?;
        }
        put(
            &depth.sensor_info(),
            &KEY_VALUE,
            encode_key_value("Name", "L500 Depth Sensor"),
        )?;
        put(
            &colour.sensor_info(),
            &KEY_VALUE,
            encode_key_value("Name", "RGB Camera"),
        )?;
        let fps = streams.fps.round().max(1.0) as u32;
        put(
            &depth.stream_info,
            &STREAM_INFO,
            encode_stream_info(fps, "mono16"),
        )?;
        put(
            &depth.camera_info,
            &CAMERA_INFO,
            camera_info(streams.depth, Distortion::None),
        )?;
        put(
            &colour.stream_info,
            &STREAM_INFO,
            encode_stream_info(fps, "rgb8"),
        )?;
        let colour_info = camera_info(streams.colour.intrinsics, streams.colour.distortion);
        put(&colour.camera_info, &CAMERA_INFO, colour_info)?;
        let [unit_topic, _] = depth.depth_unit_options();
        put(
            &unit_topic,
            &FLOAT32,
            (DEPTH_UNIT_M as f32).to_le_bytes().to_vec(),
        )?;
        let description = "Number of meters represented by a single depth unit";
        put(
            &depth.depth_unit_description(),
            &STRING,
            encode_string(description),
        )?;
        let identity = encode_transform(DMat3::IDENTITY, DVec3::ZERO);
        put(&depth.extrinsics(EXTRINSICS_GROUP), &TRANSFORM, identity)?;
        let colour_tf = encode_transform(streams.colour.rotation, streams.colour.translation);
        put(&colour.extrinsics(EXTRINSICS_GROUP), &TRANSFORM, colour_tf)?;
        let depth_conn = bag.connect(&depth.image, &IMAGE);
        let colour_conn = bag.connect(&colour.image, &IMAGE);
        Ok(RealSenseWriter {
            bag,
            streams,
            depth_conn,
            colour_conn,
            frames: 0,
        })
    }

    /// Writes the next frame: depth in counts of [`DEPTH_UNIT_M`] at the depth sensor's size,
    /// colour as RGB8 at the colour sensor's size.
    pub fn push(&mut self, depth: &[u16], colour: &[u8]) -> Result<(), RgbdError> {
        let (dk, ck) = (self.streams.depth, self.streams.colour.intrinsics);
        assert_eq!(
            depth.len(),
            dk.width as usize * dk.height as usize,
            "depth size"
        );
        assert_eq!(
            colour.len(),
            3 * ck.width as usize * ck.height as usize,
            "colour size"
        );
        let time = BagTime::from_seconds(FIRST_FRAME_S + f64::from(self.frames) / self.streams.fps);
        let depth_bytes: Vec<u8> = depth.iter().flat_map(|d| d.to_le_bytes()).collect();
        let seq = self.frames + 1;
        let depth_image = Image {
            seq,
            stamp: time,
            width: dk.width,
            height: dk.height,
            encoding: "mono16".into(),
            big_endian: false,
            step: 2 * dk.width,
            data: &depth_bytes,
            depth_units: Some(DEPTH_UNIT_M as f32),
        };
        self.bag
            .write(self.depth_conn, time, &depth_image.encode())?;
        let colour_image = Image {
            seq,
            stamp: time,
            width: ck.width,
            height: ck.height,
            encoding: "rgb8".into(),
            big_endian: false,
            step: 3 * ck.width,
            data: colour,
            depth_units: None,
        };
        self.bag
            .write(self.colour_conn, time, &colour_image.encode())?;
        self.frames += 1;
        Ok(())
    }

    /// Writes the index and moves the bag into place.
    pub fn finish(self) -> Result<(), RgbdError> {
        self.bag.finish()
    }
}

fn camera_info(intrinsics: Intrinsics, distortion: Distortion) -> Vec<u8> {
    let (model, coefficients) = match distortion {
        Distortion::None => ("None", [0.0; 5]),
        Distortion::BrownConrady(k) => ("Brown Conrady", k),
        Distortion::InverseBrownConrady(k) => ("Inverse Brown Conrady", k),
    };
    CameraInfo {
        intrinsics,
        model: model.into(),
        coefficients,
    }
    .encode()
}

/// Writes `recording`'s frames as a RealSense bag at `path`: its depth intrinsics for both
/// streams (its colour is aligned to depth) and its frame rate; `progress` hears of every
/// frame written.
pub fn write_recording(
    recording: &crate::Recording,
    path: &Path,
    compression: Compression,
    progress: &dyn Fn(usize),
) -> Result<(), RgbdError> {
    let k = recording.info.camera.intrinsics;
    let streams = BagStreams {
        depth: k,
        colour: ColourSensor::aligned(k),
        fps: recording.info.fps,
    };
    let mut writer = RealSenseWriter::create(path, streams, compression)?;
    for (index, frame) in recording.frames().enumerate() {
        let frame = frame?;
        writer.push(&frame.depth, &frame.colour)?;
        progress(index + 1);
    }
    writer.finish()
}
