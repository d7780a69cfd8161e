//! The RealSense SDK's topic layout (device 0): `/file_version`, then per sensor
//! `/device_0/sensor_S/{info, option/NAME/value}` and per stream
//! `/device_0/sensor_S/STREAM_I/{info, info/camera_info, image/data, tf/GROUP}`.

use super::reader::BagReader;

/// The file version's topic.
pub(super) const FILE_VERSION: &str = "/file_version";
/// The device's info topic.
pub(super) const DEVICE_INFO: &str = "/device_0/info";

/// The topics of one stream and of its sensor.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct StreamTopics {
    /// `/device_0/sensor_S`.
    pub(super) sensor: String,
    /// `/device_0/sensor_S/STREAM_I`.
    pub(super) stream: String,
    /// The stream's frames.
    pub(super) image: String,
    /// Its intrinsics.
    pub(super) camera_info: String,
    /// Its format and nominal frame rate.
    pub(super) stream_info: String,
}

impl StreamTopics {
    /// The topics of stream `name` (`Depth`, `Color`) index 0 on sensor `sensor`.
    pub(super) fn new(sensor: u32, name: &str) -> StreamTopics {
        let sensor = format!("/device_0/sensor_{sensor}");
        let stream = format!("{sensor}/{name}_0");
        StreamTopics {
            image: format!("{stream}/image/data"),
            camera_info: format!("{stream}/info/camera_info"),
            stream_info: format!("{stream}/info"),
            sensor,
            stream,
        }
    }

    /// The sensor's info topic.
    pub(super) fn sensor_info(&self) -> String {
        format!("{}/info", self.sensor)
    }

    /// The stream's transform from the reference stream of extrinsics group `group`.
    pub(super) fn extrinsics(&self, group: u32) -> String {
        format!("{}/tf/{group}", self.stream)
    }

    /// The Depth Units option's value topic, as file version 4 spells it first.
    pub(super) fn depth_unit_options(&self) -> [String; 2] {
        ["Depth_Units", "Depth Units"].map(|name| format!("{}/option/{name}/value", self.sensor))
    }

    /// The Depth Units option's description topic.
    pub(super) fn depth_unit_description(&self) -> String {
        format!("{}/option/Depth_Units/description", self.sensor)
    }

    /// File version 2's options, as key–value properties.
    pub(super) fn property(&self) -> String {
        format!("{}/property", self.sensor)
    }
}

/// The topics of the first stream called `name` (`Depth`, `Color`) that has frames.
pub(super) fn find_stream(reader: &BagReader, name: &str) -> Result<StreamTopics, String> {
    let mut found: Vec<(u32, String)> = reader
        .connections()
        .filter_map(|(_, c)| sensor_of(&c.topic, name).map(|s| (s, c.topic.clone())))
        .collect();
    found.sort();
    found
        .into_iter()
        .map(|(sensor, _)| StreamTopics::new(sensor, name))
        .find(|t| !reader.messages_on(&t.image).is_empty())
        .ok_or_else(|| {
            format!(
                "holds no {} stream with frames (no /device_0/sensor_N/{name}_0/image/data); \
                 record depth and colour",
                if name == "Color" { "colour" } else { "depth" }
            )
        })
}

/// The sensor index of a topic `/device_0/sensor_S/NAME_0/image/data`.
fn sensor_of(topic: &str, name: &str) -> Option<u32> {
    let rest = topic.strip_prefix("/device_0/sensor_")?;
    let (sensor, rest) = rest.split_once('/')?;
    (rest == format!("{name}_0/image/data")).then(|| sensor.parse().ok())?
}

/// The extrinsics groups the stream has a transform in, in order.
pub(super) fn extrinsic_groups(reader: &BagReader, topics: &StreamTopics) -> Vec<u32> {
    let prefix = format!("{}/tf/", topics.stream);
    let mut groups: Vec<u32> = reader
        .connections()
        .filter_map(|(_, c)| c.topic.strip_prefix(&prefix)?.parse().ok())
        .collect();
    groups.sort();
    groups.dedup();
    groups
}
