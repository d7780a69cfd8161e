//! Reading a ROS1 bag by its index: opening reads the connections, the chunk infos and each
//! chunk's message index (not the messages); a message is read when asked for, one chunk at a
//! time, so memory stays bounded by the largest chunk whatever the recording's length.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{self, BufReader, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use super::record::{BagTime, Fields, MAGIC, Op, Record, take_u32};
use crate::error::RgbdError;

/// A connection: a topic and the type of its messages.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Connection {
    /// The topic.
    pub topic: String,
    /// The ROS message type, e.g. `sensor_msgs/Image`.
    pub datatype: String,
}

/// Where one message is: its chunk, its offset in the chunk's records, its time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MessageRef {
    /// The message's time in the bag.
    pub time: BagTime,
    chunk_pos: u64,
    offset: u32,
}

/// An opened bag: its connections and, per connection, its messages in time order.
#[derive(Clone, Debug)]
pub struct BagReader {
    path: PathBuf,
    connections: BTreeMap<u32, Connection>,
    messages: BTreeMap<u32, Vec<MessageRef>>,
}

impl BagReader {
    /// Opens the bag at `path` and reads its index.
    pub fn open(path: &Path) -> Result<BagReader, RgbdError> {
        let bad = |m: String| RgbdError::malformed(path, m);
        let file = File::open(path).map_err(|e| RgbdError::io(path, e))?;
        let mut file = BufReader::new(file);
        let mut magic = [0; MAGIC.len()];
        if file.read_exact(&mut magic).is_err() || magic != MAGIC {
            return Err(bad(
                "is not a ROS bag of format 2.0 (the RealSense SDK's .bag); it does not start \
                 with '#ROSBAG V2.0'"
                    .into(),
            ));
        }
        let header = Record::read(&mut file)
            .map_err(&bad)?
            .ok_or_else(|| bad("ends after its first line".into()))?;
        let (index_pos, conn_count, chunk_count) = bag_header(&header.fields).map_err(&bad)?;
        if index_pos == 0 {
            return Err(bad(
                "has no index: its recording was not closed. Reindex it (`rosbag reindex`) or \
                 record it again"
                    .into(),
            ));
        }
        seek(&mut file, index_pos, path)?;
        let connections = read_connections(&mut file, conn_count).map_err(&bad)?;
        let chunks = read_chunk_positions(&mut file, chunk_count).map_err(&bad)?;
        let mut messages: BTreeMap<u32, Vec<MessageRef>> = BTreeMap::new();
        for (chunk_pos, connections_in_chunk) in chunks {
            seek(&mut file, chunk_pos, path)?;
            skip_record(&mut file).map_err(&bad)?;
            for _ in 0..connections_in_chunk {
                let index = read_kind(&mut file, Op::IndexData).map_err(&bad)?;
                let (conn, refs) = index_entries(&index, chunk_pos).map_err(&bad)?;
                messages.entry(conn).or_default().extend(refs);
            }
        }
        for refs in messages.values_mut() {
            refs.sort_by_key(|m| (m.time, m.chunk_pos, m.offset));
        }
        Ok(BagReader {
            path: path.to_path_buf(),
            connections,
            messages,
        })
    }

    /// The bag's file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The connections on `topic` (usually one).
    pub fn connections_on<'a>(&'a self, topic: &'a str) -> impl Iterator<Item = u32> + 'a {
        self.connections
            .iter()
            .filter(move |(_, c)| c.topic == topic)
            .map(|(id, _)| *id)
    }

    /// Every connection.
    pub fn connections(&self) -> impl Iterator<Item = (u32, &Connection)> {
        self.connections.iter().map(|(id, c)| (*id, c))
    }

    /// The messages on `topic`, in time order.
    pub fn messages_on(&self, topic: &str) -> Vec<MessageRef> {
        let mut refs: Vec<MessageRef> = self
            .connections_on(topic)
            .flat_map(|id| self.messages.get(&id).into_iter().flatten().copied())
            .collect();
        refs.sort_by_key(|m| (m.time, m.chunk_pos, m.offset));
        refs
    }

    /// The serialized message at `at` (safe from several threads at once).
    pub fn read(&self, at: &MessageRef) -> Result<Vec<u8>, RgbdError> {
        self.read_message(at, usize::MAX)
    }

    /// The first `n` bytes (or fewer, if shorter) of the serialized message at `at`: a chunk is
    /// decompressed only up to them.
    pub fn read_head(&self, at: &MessageRef, n: usize) -> Result<Vec<u8>, RgbdError> {
        self.read_message(at, n)
    }

    fn read_message(&self, at: &MessageRef, limit: usize) -> Result<Vec<u8>, RgbdError> {
        let bad = |m: String| {
            RgbdError::malformed(
                &self.path,
                format!("the chunk at byte {}: {m}", at.chunk_pos),
            )
        };
        let file = File::open(&self.path).map_err(|e| RgbdError::io(&self.path, e))?;
        let mut file = BufReader::new(file);
        seek(&mut file, at.chunk_pos, &self.path)?;
        let mut records = chunk_records(&mut file).map_err(&bad)?;
        io::copy(
            &mut (&mut records).take(u64::from(at.offset)),
            &mut io::sink(),
        )
        .map_err(|e| bad(format!("cannot reach offset {}: {e}", at.offset)))?;
        let (fields, data_len) = read_record_header(&mut records).map_err(&bad)?;
        if fields.kind().map_err(&bad)? != Op::Message {
            return Err(bad(format!(
                "the index points at a {:?} record, not a message",
                fields.kind().map_err(&bad)?
            )));
        }
        let mut data = vec![0; (data_len as usize).min(limit)];
        records
            .read_exact(&mut data)
            .map_err(|e| bad(format!("a message is cut off: {e}")))?;
        Ok(data)
    }
}

fn seek(file: &mut BufReader<File>, pos: u64, path: &Path) -> Result<(), RgbdError> {
    file.seek(SeekFrom::Start(pos))
        .map(|_| ())
        .map_err(|e| RgbdError::io(path, e))
}

fn bag_header(fields: &Fields) -> Result<(u64, u32, u32), String> {
    if fields.kind()? != Op::BagHeader {
        return Err("its first record is not the bag header".into());
    }
    Ok((
        fields.u64("index_pos")?,
        fields.u32("conn_count")?,
        fields.u32("chunk_count")?,
    ))
}

fn read_kind(file: &mut impl Read, op: Op) -> Result<Record, String> {
    let record = Record::read(file)?.ok_or_else(|| format!("ends where a {op:?} should be"))?;
    let kind = record.fields.kind()?;
    if kind != op {
        return Err(format!("a {kind:?} record stands where a {op:?} should be"));
    }
    Ok(record)
}

/// Skips a record without reading its data into memory.
fn skip_record(file: &mut BufReader<File>) -> Result<(), String> {
    let mut len = [0; 4];
    file.read_exact(&mut len).map_err(|e| e.to_string())?;
    file.seek_relative(i64::from(u32::from_le_bytes(len)))
        .map_err(|e| e.to_string())?;
    file.read_exact(&mut len).map_err(|e| e.to_string())?;
    file.seek_relative(i64::from(u32::from_le_bytes(len)))
        .map_err(|e| e.to_string())
}

fn read_connections(file: &mut impl Read, count: u32) -> Result<BTreeMap<u32, Connection>, String> {
    let mut connections = BTreeMap::new();
    for _ in 0..count {
        let record = read_kind(file, Op::Connection)?;
        let id = record.fields.u32("conn")?;
        let header = Fields::parse(&record.data)?;
        let connection = Connection {
            topic: record.fields.text("topic")?,
            datatype: header.text("type")?,
        };
        connections.insert(id, connection);
    }
    Ok(connections)
}

/// The chunk infos: each chunk's position and how many connections it holds messages of.
fn read_chunk_positions(file: &mut impl Read, count: u32) -> Result<Vec<(u64, u32)>, String> {
    (0..count)
        .map(|_| {
            let record = read_kind(file, Op::ChunkInfo)?;
            Ok((record.fields.u64("chunk_pos")?, record.fields.u32("count")?))
        })
        .collect()
}

fn index_entries(index: &Record, chunk_pos: u64) -> Result<(u32, Vec<MessageRef>), String> {
    let conn = index.fields.u32("conn")?;
    let count = index.fields.u32("count")? as usize;
    let mut data = index.data.as_slice();
    if data.len() != 12 * count {
        return Err(format!(
            "an index of {count} messages holds {} bytes, not {}",
            data.len(),
            12 * count
        ));
    }
    let refs = (0..count)
        .map(|_| {
            let secs = take_u32(&mut data).expect("length checked");
            let nsecs = take_u32(&mut data).expect("length checked");
            let offset = take_u32(&mut data).expect("length checked");
            MessageRef {
                time: BagTime { secs, nsecs },
                chunk_pos,
                offset,
            }
        })
        .collect();
    Ok((conn, refs))
}

/// The records of the chunk at the reader's position, decompressed as they are read.
fn chunk_records<'a>(file: &'a mut BufReader<File>) -> Result<Box<dyn Read + 'a>, String> {
    let (fields, data_len) = read_record_header(file)?;
    if fields.kind()? != Op::Chunk {
        return Err(format!(
            "a {:?} record stands where a chunk should be",
            fields.kind()?
        ));
    }
    let data = file.take(u64::from(data_len));
    match fields.text("compression")?.as_str() {
        "none" => Ok(Box::new(data)),
        "lz4" => Ok(Box::new(lz4_flex::frame::FrameDecoder::new(data))),
        other => Err(format!(
            "is compressed with '{other}'; salfd reads bags uncompressed or LZ4-compressed (the \
             RealSense SDK's choices). Convert it with `rosbag compress --lz4`"
        )),
    }
}

/// A record's header fields and its data's length, leaving the reader at its data.
fn read_record_header(reader: &mut impl Read) -> Result<(Fields, u32), String> {
    let mut len = [0; 4];
    reader
        .read_exact(&mut len)
        .map_err(|e| format!("a record is cut off: {e}"))?;
    let header_len = u32::from_le_bytes(len);
    if header_len > 1 << 20 {
        return Err(format!("a record header claims {header_len} bytes"));
    }
    let mut header = vec![0; header_len as usize];
    reader
        .read_exact(&mut header)
        .map_err(|e| format!("a record is cut off: {e}"))?;
    reader
        .read_exact(&mut len)
        .map_err(|e| format!("a record is cut off: {e}"))?;
    Ok((Fields::parse(&header)?, u32::from_le_bytes(len)))
}
