//! ROS1 bag format 2.0 records: a header of `name=value` fields and a data block, each behind
//! its little-endian u32 length. The opcodes and field layouts are the format's (ROS wiki,
//! "Bags/Format/2.0").

use std::io::{self, Read, Write};

/// The file's first bytes.
pub(super) const MAGIC: &[u8] = b"#ROSBAG V2.0\n";

/// A record's kind, its header's `op` field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Op {
    /// One message: `conn`, `time`; data is the serialized message.
    Message = 0x02,
    /// The bag header: `index_pos`, `conn_count`, `chunk_count`; padded to 4096 bytes.
    BagHeader = 0x03,
    /// A chunk's message index for one connection: `ver`, `conn`, `count`.
    IndexData = 0x04,
    /// A chunk of records: `compression`, `size`; data is the (compressed) records.
    Chunk = 0x05,
    /// Where a chunk is and what it holds: `ver`, `chunk_pos`, `start_time`, `end_time`, `count`.
    ChunkInfo = 0x06,
    /// A connection (a topic with its message type): `conn`, `topic`; data is the connection
    /// header.
    Connection = 0x07,
}

impl Op {
    fn from_byte(byte: u8) -> Option<Op> {
        [
            Op::Message,
            Op::BagHeader,
            Op::IndexData,
            Op::Chunk,
            Op::ChunkInfo,
            Op::Connection,
        ]
        .into_iter()
        .find(|op| *op as u8 == byte)
    }
}

/// A bag time: seconds and nanoseconds since the epoch.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub struct BagTime {
    /// Whole seconds.
    pub secs: u32,
    /// Nanoseconds within the second.
    pub nsecs: u32,
}

impl BagTime {
    /// The time `seconds` after the epoch.
    pub fn from_seconds(seconds: f64) -> BagTime {
        let secs = seconds.floor();
        BagTime {
            secs: secs as u32,
            nsecs: (((seconds - secs) * 1e9).round() as u32).min(999_999_999),
        }
    }

    /// Seconds since the epoch.
    pub fn seconds(self) -> f64 {
        f64::from(self.secs) + f64::from(self.nsecs) * 1e-9
    }

    fn bytes(self) -> [u8; 8] {
        let mut b = [0; 8];
        b[..4].copy_from_slice(&self.secs.to_le_bytes());
        b[4..].copy_from_slice(&self.nsecs.to_le_bytes());
        b
    }
}

/// A record header's fields, in order.
#[derive(Clone, Debug, Default)]
pub(super) struct Fields(Vec<(String, Vec<u8>)>);

impl Fields {
    /// The header of a record of kind `op`.
    pub(super) fn op(op: Op) -> Fields {
        Fields(vec![("op".into(), vec![op as u8])])
    }

    /// Adds a field.
    pub(super) fn with(mut self, name: &str, value: impl AsRef<[u8]>) -> Fields {
        self.0.push((name.into(), value.as_ref().to_vec()));
        self
    }

    pub(super) fn with_u32(self, name: &str, value: u32) -> Fields {
        self.with(name, value.to_le_bytes())
    }

    pub(super) fn with_u64(self, name: &str, value: u64) -> Fields {
        self.with(name, value.to_le_bytes())
    }

    pub(super) fn with_time(self, name: &str, value: BagTime) -> Fields {
        self.with(name, value.bytes())
    }

    /// Parses a header block (also the form of a connection record's data).
    pub(super) fn parse(mut block: &[u8]) -> Result<Fields, String> {
        let mut fields = Vec::new();
        while !block.is_empty() {
            let len = take_u32(&mut block).ok_or("a header field's length is cut off")? as usize;
            if len > block.len() {
                return Err(format!(
                    "a header field of {len} bytes runs past its header's end"
                ));
            }
            let (field, rest) = block.split_at(len);
            block = rest;
            let eq = field
                .iter()
                .position(|&b| b == b'=')
                .ok_or("a header field has no '='")?;
            let name = String::from_utf8_lossy(&field[..eq]).into_owned();
            fields.push((name, field[eq + 1..].to_vec()));
        }
        Ok(Fields(fields))
    }

    /// The header block.
    pub(super) fn block(&self) -> Vec<u8> {
        let mut out = Vec::new();
        for (name, value) in &self.0 {
            let len = (name.len() + 1 + value.len()) as u32;
            out.extend_from_slice(&len.to_le_bytes());
            out.extend_from_slice(name.as_bytes());
            out.push(b'=');
            out.extend_from_slice(value);
        }
        out
    }

    /// The field `name`'s value.
    pub(super) fn get(&self, name: &str) -> Result<&[u8], String> {
        self.0
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
            .ok_or_else(|| format!("a record lacks its '{name}' field"))
    }

    pub(super) fn text(&self, name: &str) -> Result<String, String> {
        Ok(String::from_utf8_lossy(self.get(name)?).into_owned())
    }

    pub(super) fn u32(&self, name: &str) -> Result<u32, String> {
        let v = self.get(name)?;
        v.try_into()
            .map(u32::from_le_bytes)
            .map_err(|_| format!("field '{name}' has {} bytes, not 4", v.len()))
    }

    pub(super) fn u64(&self, name: &str) -> Result<u64, String> {
        let v = self.get(name)?;
        v.try_into()
            .map(u64::from_le_bytes)
            .map_err(|_| format!("field '{name}' has {} bytes, not 8", v.len()))
    }

    /// The record's kind.
    pub(super) fn kind(&self) -> Result<Op, String> {
        let v = self.get("op")?;
        match v {
            [byte] => Op::from_byte(*byte).ok_or_else(|| format!("unknown record op 0x{byte:02x}")),
            _ => Err("a record's 'op' field is not one byte".into()),
        }
    }
}

/// Reads a little-endian u32 off the front of `bytes`.
pub(super) fn take_u32(bytes: &mut &[u8]) -> Option<u32> {
    let (head, rest) = bytes.split_first_chunk::<4>()?;
    *bytes = rest;
    Some(u32::from_le_bytes(*head))
}

/// The largest header or data block accepted: larger lengths are a damaged file, not a frame.
const MAX_BLOCK: u32 = 1 << 30;

/// One record read whole: its header fields and data.
#[derive(Debug)]
pub(super) struct Record {
    pub(super) fields: Fields,
    pub(super) data: Vec<u8>,
}

impl Record {
    /// Reads the record at the reader's position; `None` at a clean end of input.
    pub(super) fn read(reader: &mut impl Read) -> Result<Option<Record>, String> {
        let Some(header_len) = read_len(reader, true)? else {
            return Ok(None);
        };
        let header = read_block(reader, header_len)?;
        let fields = Fields::parse(&header)?;
        let data_len = read_len(reader, false)?.expect("not at end");
        let data = read_block(reader, data_len)?;
        Ok(Some(Record { fields, data }))
    }
}

fn read_len(reader: &mut impl Read, may_end: bool) -> Result<Option<u32>, String> {
    let mut len = [0; 4];
    let mut got = 0;
    while got < 4 {
        match reader.read(&mut len[got..]) {
            Ok(0) if got == 0 && may_end => return Ok(None),
            Ok(0) => return Err("the file ends inside a record".into()),
            Ok(n) => got += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e.to_string()),
        }
    }
    let len = u32::from_le_bytes(len);
    if len > MAX_BLOCK {
        return Err(format!("a record block claims {len} bytes"));
    }
    Ok(Some(len))
}

fn read_block(reader: &mut impl Read, len: u32) -> Result<Vec<u8>, String> {
    let mut block = vec![0; len as usize];
    reader.read_exact(&mut block).map_err(|e| match e.kind() {
        io::ErrorKind::UnexpectedEof => "the file ends inside a record".to_string(),
        _ => e.to_string(),
    })?;
    Ok(block)
}

/// Writes one record; returns the bytes written.
pub(super) fn write_record(out: &mut impl Write, fields: &Fields, data: &[u8]) -> io::Result<u64> {
    let header = fields.block();
    out.write_all(&(header.len() as u32).to_le_bytes())?;
    out.write_all(&header)?;
    out.write_all(&(data.len() as u32).to_le_bytes())?;
    out.write_all(data)?;
    Ok(8 + header.len() as u64 + data.len() as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_reads_back_as_written() {
        let fields = Fields::op(Op::Chunk)
            .with("compression", "none")
            .with_u32("size", 7)
            .with_time("time", BagTime { secs: 3, nsecs: 9 });
        let mut bytes = Vec::new();
        let n = write_record(&mut bytes, &fields, b"payload").unwrap();
        assert_eq!(n as usize, bytes.len());
        let record = Record::read(&mut bytes.as_slice()).unwrap().unwrap();
        assert_eq!(record.fields.kind().unwrap(), Op::Chunk);
        assert_eq!(record.fields.text("compression").unwrap(), "none");
        assert_eq!(record.fields.u32("size").unwrap(), 7);
        assert_eq!(record.fields.u64("time").unwrap(), 3 | (9 << 32));
        assert_eq!(record.data, b"payload");
    }

    #[test]
    fn a_cut_record_is_an_error() {
        let mut bytes = Vec::new();
        write_record(&mut bytes, &Fields::op(Op::Message), b"payload").unwrap();
        for cut in 1..bytes.len() {
            assert!(Record::read(&mut &bytes[..cut]).is_err(), "cut at {cut}");
        }
    }
}
