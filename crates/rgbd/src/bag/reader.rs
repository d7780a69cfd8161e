//! Reading a ROS1 bag by its index: opening reads the connections, the chunk infos and each
//! chunk's message index (not the messages); a message is read when asked for, one chunk at a
//! time, so memory stays bounded by the largest chunk whatever the recording's length.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};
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

    /// The serialized message at `at` (reading its chunk; safe from several threads at once).
    pub fn read(&self, at: &MessageRef) -> Result<Vec<u8>, RgbdError> {
        let bad = |m: String| {
            RgbdError::malformed(
                &self.path,
                format!("the chunk at byte {}: {m}", at.chunk_pos),
            )
        };
        let file = File::open(&self.path).map_err(|e| RgbdError::io(&self.path, e))?;
        let mut file = BufReader::new(file);
        seek(&mut file, at.chunk_pos, &self.path)?;
        let chunk = read_kind(&mut file, Op::Chunk).map_err(&bad)?;
        let records = unpack_chunk(&chunk).map_err(&bad)?;
        let mut rest = records
            .get(at.offset as usize..)
            .ok_or_else(|| bad(format!("holds no record at offset {}", at.offset)))?;
        let message = Record::take(&mut rest).map_err(&bad)?;
        match message.fields.kind().map_err(&bad)? {
            Op::Message => Ok(message.data),
            other => Err(bad(format!(
                "the index points at a {other:?} record, not a message"
            ))),
        }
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
            Ok((
                record.fields.u64("chunk_pos")?,
                record.fields.u32("count")?,
            ))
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

/// A chunk's records, decompressed.
fn unpack_chunk(chunk: &Record) -> Result<Vec<u8>, String> {
    let size = chunk.fields.u32("size")? as usize;
    let records = match chunk.fields.text("compression")?.as_str() {
        "none" => chunk.data.clone(),
        "lz4" => {
            let mut out = Vec::with_capacity(size);
            lz4_flex::frame::FrameDecoder::new(chunk.data.as_slice())
                .read_to_end(&mut out)
                .map_err(|e| format!("its LZ4 data is damaged: {e}"))?;
            out
        }
        other => {
            return Err(format!(
                "is compressed with '{other}'; salfd reads bags uncompressed or LZ4-compressed \
                 (the RealSense SDK's choices). Convert it with `rosbag compress --lz4`"
            ));
        }
    };
    if records.len() != size {
        return Err(format!(
            "holds {} bytes of records, not the {size} it states",
            records.len()
        ));
    }
    Ok(records)
}
