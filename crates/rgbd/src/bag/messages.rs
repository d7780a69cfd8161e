//! The ROS messages a RealSense bag holds, with their types as connection headers state them.
//! Readers match a message's type by its MD5 sum (the standard ROS sums of these definitions);
//! the definitions here are the messages' fields without the upstream comments, which carry
//! no meaning on the wire.

use glam::{DMat3, DQuat, DVec3};

use super::BagTime;
use super::ros::{Decoder, Encoder};
use super::writer::MessageType;
use crate::camera::Intrinsics;

/// std_msgs/UInt32.
pub(super) const UINT32: MessageType = MessageType {
    name: "std_msgs/UInt32",
    md5sum: "304a39449588c7f8ce2df6e8001c5fce",
    definition: "uint32 data\n",
};

/// std_msgs/Float32.
pub(super) const FLOAT32: MessageType = MessageType {
    name: "std_msgs/Float32",
    md5sum: "73fcbf46b49191e672908e50842a83d4",
    definition: "float32 data\n",
};

/// std_msgs/String.
pub(super) const STRING: MessageType = MessageType {
    name: "std_msgs/String",
    md5sum: "992ce8a1687cec8c8bd883ec73ca41d1",
    definition: "string data\n",
};

/// diagnostic_msgs/KeyValue.
pub(super) const KEY_VALUE: MessageType = MessageType {
    name: "diagnostic_msgs/KeyValue",
    md5sum: "cf57fdc6617a881a88c16e768132149c",
    definition: "string key\nstring value\n",
};

/// realsense_msgs/StreamInfo.
pub(super) const STREAM_INFO: MessageType = MessageType {
    name: "realsense_msgs/StreamInfo",
    md5sum: "311d7e24eac31bb87271d041bf70ff7d",
    definition: "uint32 fps\nstring encoding\nbool is_recommended\n",
};

/// geometry_msgs/Transform.
pub(super) const TRANSFORM: MessageType = MessageType {
    name: "geometry_msgs/Transform",
    md5sum: "ac9eff44abf714214112b05d54a3cf9b",
    definition: "Vector3 translation\nQuaternion rotation\n\
\n================================================================================\n\
MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n\
\n================================================================================\n\
MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n",
};

/// sensor_msgs/Image.
pub(super) const IMAGE: MessageType = MessageType {
    name: "sensor_msgs/Image",
    md5sum: "060021388200f6f0f447d0fcd9c64743",
    definition: "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n\
uint32 step\nuint8[] data\n\
\n================================================================================\n\
MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n",
};

/// sensor_msgs/CameraInfo.
pub(super) const CAMERA_INFO: MessageType = MessageType {
    name: "sensor_msgs/CameraInfo",
    md5sum: "c9a58c1b0b154e0e6da7578cb991d214",
    definition: "std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] D\n\
float64[9] K\nfloat64[9] R\nfloat64[12] P\nuint32 binning_x\nuint32 binning_y\n\
RegionOfInterest roi\n\
\n================================================================================\n\
MSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n\
\n================================================================================\n\
MSG: sensor_msgs/RegionOfInterest\nuint32 x_offset\nuint32 y_offset\nuint32 height\n\
uint32 width\nbool do_rectify\n",
};

/// The RealSense SDK's header `frame_id` that announces a depth-unit trailer after an image.
const WITH_DEPTH_UNITS: &str = "1";

/// An image message, its pixels borrowed.
pub(super) struct Image<'a> {
    pub(super) seq: u32,
    pub(super) stamp: BagTime,
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) encoding: String,
    pub(super) big_endian: bool,
    pub(super) step: u32,
    pub(super) data: &'a [u8],
    /// Metres per depth count, where the SDK states it with the frame (0 for colour).
    pub(super) depth_units: Option<f32>,
}

impl<'a> Image<'a> {
    pub(super) fn encode(&self) -> Vec<u8> {
        let e = Encoder::default()
            .header(self.seq, self.stamp, WITH_DEPTH_UNITS)
            .u32(self.height)
            .u32(self.width)
            .string(&self.encoding)
            .u8(u8::from(self.big_endian))
            .u32(self.step)
            .bytes(self.data);
        e.f32(self.depth_units.unwrap_or(0.0)).0
    }

    pub(super) fn decode(bytes: &'a [u8]) -> Result<Image<'a>, String> {
        let mut d = Decoder::new(bytes, "sensor_msgs/Image");
        let seq = d.u32()?;
        let stamp = BagTime {
            secs: d.u32()?,
            nsecs: d.u32()?,
        };
        let frame_id = d.string()?;
        let (height, width, encoding) = (d.u32()?, d.u32()?, d.string()?);
        let (big_endian, step, data) = (d.u8()? != 0, d.u32()?, d.bytes()?);
        let depth_units = if frame_id == WITH_DEPTH_UNITS {
            Some(d.f32()?).filter(|u| *u > 0.0)
        } else {
            None
        };
        Ok(Image {
            seq,
            stamp,
            width,
            height,
            encoding,
            big_endian,
            step,
            data,
            depth_units,
        })
    }
}

/// A stream's intrinsics with its distortion model's name and coefficients.
pub(super) struct CameraInfo {
    pub(super) intrinsics: Intrinsics,
    pub(super) model: String,
    pub(super) coefficients: [f64; 5],
}

impl CameraInfo {
    pub(super) fn encode(&self) -> Vec<u8> {
        let k = &self.intrinsics;
        Encoder::default()
            .header(0, BagTime::default(), "")
            .u32(k.height)
            .u32(k.width)
            .string(&self.model)
            .f64_array(&self.coefficients)
            .f64s(&[k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0])
            .f64s(&[0.0; 9])
            .f64s(&[0.0; 12])
            .u32(0)
            .u32(0)
            .u32(0)
            .u32(0)
            .u32(0)
            .u32(0)
            .u8(0)
            .0
    }

    pub(super) fn decode(bytes: &[u8]) -> Result<CameraInfo, String> {
        let mut d = Decoder::new(bytes, "sensor_msgs/CameraInfo");
        d.header()?;
        let (height, width) = (d.u32()?, d.u32()?);
        let model = d.string()?;
        let d_coefficients = d.f64_array()?;
        let k = d.f64s::<9>()?;
        let mut coefficients = [0.0; 5];
        for (c, v) in coefficients.iter_mut().zip(d_coefficients) {
            *c = v;
        }
        Ok(CameraInfo {
            intrinsics: Intrinsics {
                width,
                height,
                fx: k[0],
                fy: k[4],
                cx: k[2],
                cy: k[5],
            },
            model,
            coefficients,
        })
    }
}

/// A rigid transform taking one stream's coordinates to another's (metres).
pub(super) fn encode_transform(rotation: DMat3, translation: DVec3) -> Vec<u8> {
    let q = DQuat::from_mat3(&rotation).normalize();
    Encoder::default()
        .f64s(&translation.to_array())
        .f64s(&[q.x, q.y, q.z, q.w])
        .0
}

pub(super) fn decode_transform(bytes: &[u8]) -> Result<(DMat3, DVec3), String> {
    let mut d = Decoder::new(bytes, "geometry_msgs/Transform");
    let t = d.f64s::<3>()?;
    let q = d.f64s::<4>()?;
    let q = DQuat::from_xyzw(q[0], q[1], q[2], q[3]);
    if q.length().is_nan() || q.length() <= 0.5 {
        return Err("its rotation is not a unit quaternion".into());
    }
    Ok((DMat3::from_quat(q.normalize()), DVec3::from_array(t)))
}

pub(super) fn encode_stream_info(fps: u32, encoding: &str) -> Vec<u8> {
    Encoder::default().u32(fps).string(encoding).u8(1).0
}

/// A stream info's nominal frame rate.
pub(super) fn decode_stream_fps(bytes: &[u8]) -> Result<u32, String> {
    Decoder::new(bytes, "realsense_msgs/StreamInfo").u32()
}

pub(super) fn encode_key_value(key: &str, value: &str) -> Vec<u8> {
    Encoder::default().string(key).string(value).0
}

pub(super) fn encode_string(text: &str) -> Vec<u8> {
    Encoder::default().string(text).0
}

pub(super) fn decode_key_value(bytes: &[u8]) -> Result<(String, String), String> {
    let mut d = Decoder::new(bytes, "diagnostic_msgs/KeyValue");
    Ok((d.string()?, d.string()?))
}

pub(super) fn decode_f32(bytes: &[u8]) -> Result<f32, String> {
    Decoder::new(bytes, "std_msgs/Float32").f32()
}

pub(super) fn decode_u32(bytes: &[u8]) -> Result<u32, String> {
    Decoder::new(bytes, "std_msgs/UInt32").u32()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_image_reads_back_with_its_depth_units() {
        let data = [1u8, 2, 3, 4];
        let image = Image {
            seq: 3,
            stamp: BagTime { secs: 1, nsecs: 5 },
            width: 2,
            height: 1,
            encoding: "mono16".into(),
            big_endian: false,
            step: 4,
            data: &data,
            depth_units: Some(0.00025),
        };
        let bytes = image.encode();
        let read = Image::decode(&bytes).unwrap();
        assert_eq!(
            (read.seq, read.stamp, read.width, read.height),
            (3, image.stamp, 2, 1)
        );
        assert_eq!(
            (read.encoding.as_str(), read.step, read.data),
            ("mono16", 4, &data[..])
        );
        assert_eq!(read.depth_units, Some(0.00025));
    }

    #[test]
    fn a_transform_reads_back() {
        let r = DMat3::from_rotation_z(0.0174) * DMat3::from_rotation_x(-0.01);
        let t = DVec3::new(0.015, 0.0002, -0.0003);
        let (r2, t2) = decode_transform(&encode_transform(r, t)).unwrap();
        assert!(r2.abs_diff_eq(r, 1e-12) && t2.abs_diff_eq(t, 1e-15));
    }
}
