//! ROS1 message serialization: little-endian scalars, strings and arrays behind a u32 length,
//! fixed arrays without one.

/// Builds a serialized message field by field.
#[derive(Default)]
pub(super) struct Encoder(pub(super) Vec<u8>);

impl Encoder {
    pub(super) fn u8(mut self, v: u8) -> Encoder {
        self.0.push(v);
        self
    }

    pub(super) fn u32(mut self, v: u32) -> Encoder {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }

    pub(super) fn f32(mut self, v: f32) -> Encoder {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }

    pub(super) fn f64(mut self, v: f64) -> Encoder {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A fixed-size float64 array (no length prefix).
    pub(super) fn f64s(self, values: &[f64]) -> Encoder {
        values.iter().fold(self, |e, &v| e.f64(v))
    }

    /// A variable-size float64 array.
    pub(super) fn f64_array(self, values: &[f64]) -> Encoder {
        self.u32(values.len() as u32).f64s(values)
    }

    pub(super) fn string(self, s: &str) -> Encoder {
        self.bytes(s.as_bytes())
    }

    /// A variable-size uint8 array.
    pub(super) fn bytes(mut self, b: &[u8]) -> Encoder {
        self.0.extend_from_slice(&(b.len() as u32).to_le_bytes());
        self.0.extend_from_slice(b);
        self
    }

    /// A std_msgs/Header: seq, stamp, frame_id.
    pub(super) fn header(self, seq: u32, stamp: super::BagTime, frame_id: &str) -> Encoder {
        self.u32(seq)
            .u32(stamp.secs)
            .u32(stamp.nsecs)
            .string(frame_id)
    }
}

/// Reads a serialized message field by field; every read names what it was reading when the
/// message ends early.
pub(super) struct Decoder<'a> {
    bytes: &'a [u8],
    what: &'static str,
}

impl<'a> Decoder<'a> {
    /// Reads `bytes`, a message of type `what`.
    pub(super) fn new(bytes: &'a [u8], what: &'static str) -> Decoder<'a> {
        Decoder { bytes, what }
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if n > self.bytes.len() {
            return Err(format!("a {} message ends early", self.what));
        }
        let (head, rest) = self.bytes.split_at(n);
        self.bytes = rest;
        Ok(head)
    }

    pub(super) fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }

    pub(super) fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }

    pub(super) fn f32(&mut self) -> Result<f32, String> {
        Ok(f32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }

    pub(super) fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }

    /// A fixed-size float64 array.
    pub(super) fn f64s<const N: usize>(&mut self) -> Result<[f64; N], String> {
        let mut out = [0.0; N];
        for v in &mut out {
            *v = self.f64()?;
        }
        Ok(out)
    }

    /// A variable-size float64 array.
    pub(super) fn f64_array(&mut self) -> Result<Vec<f64>, String> {
        let n = self.u32()? as usize;
        if n > self.bytes.len() / 8 {
            return Err(format!("a {} message ends early", self.what));
        }
        (0..n).map(|_| self.f64()).collect()
    }

    /// A variable-size uint8 array.
    pub(super) fn bytes(&mut self) -> Result<&'a [u8], String> {
        let n = self.u32()? as usize;
        self.take(n)
    }

    pub(super) fn string(&mut self) -> Result<String, String> {
        Ok(String::from_utf8_lossy(self.bytes()?).into_owned())
    }

    /// A std_msgs/Header's seq and stamp, leaving its frame_id to read.
    pub(super) fn header_stamp(&mut self) -> Result<super::BagTime, String> {
        self.u32()?;
        Ok(super::BagTime {
            secs: self.u32()?,
            nsecs: self.u32()?,
        })
    }

    /// A std_msgs/Header: its stamp (seq and frame_id skipped).
    pub(super) fn header(&mut self) -> Result<super::BagTime, String> {
        let stamp = self.header_stamp()?;
        self.string()?;
        Ok(stamp)
    }
}
