//! Writing a ROS1 bag, atomically: chunks of messages, each followed by its message index, then
//! the connections and chunk infos, then the bag header rewritten to point at them. The file is
//! written beside its destination and renamed into place when finished.

use std::collections::BTreeMap;
use std::fs::{self, File};
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use super::record::{BagTime, Fields, MAGIC, Op, write_record};
use crate::error::RgbdError;

/// A message type as a connection header states it.
#[derive(Clone, Copy, Debug)]
pub struct MessageType {
    /// The ROS type name, e.g. `sensor_msgs/Image`.
    pub name: &'static str,
    /// The MD5 sum of its definition, as ROS computes it.
    pub md5sum: &'static str,
    /// Its full definition text.
    pub definition: &'static str,
}

/// How chunks are stored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Compression {
    /// Uncompressed.
    #[default]
    None,
    /// LZ4 frames (the RealSense recorder's choice).
    Lz4,
}

/// Chunks are closed once their records pass this size (rosbag's default threshold).
const CHUNK_THRESHOLD: usize = 768 * 1024;

/// The bag header record is padded to this many bytes, so it can be rewritten in place.
const BAG_HEADER_LEN: usize = 4096;

struct ChunkInfo {
    pos: u64,
    start: BagTime,
    end: BagTime,
    counts: BTreeMap<u32, u32>,
}

/// A bag being written. Dropped unfinished, it removes what it wrote.
pub struct BagWriter {
    path: PathBuf,
    staging: PathBuf,
    out: BufWriter<File>,
    pos: u64,
    compression: Compression,
    connections: Vec<(String, Fields)>,
    chunk: Vec<u8>,
    chunk_index: BTreeMap<u32, Vec<(BagTime, u32)>>,
    chunk_times: Option<(BagTime, BagTime)>,
    chunks: Vec<ChunkInfo>,
    finished: bool,
}

impl BagWriter {
    /// Starts a bag at `path` (replaced when finished).
    pub fn create(path: &Path, compression: Compression) -> Result<BagWriter, RgbdError> {
        let staging = path.with_extension("bag.partial");
        let file = File::create(&staging).map_err(|e| RgbdError::io(&staging, e))?;
        let mut writer = BagWriter {
            path: path.to_path_buf(),
            staging,
            out: BufWriter::new(file),
            pos: 0,
            compression,
            connections: Vec::new(),
            chunk: Vec::new(),
            chunk_index: BTreeMap::new(),
            chunk_times: None,
            chunks: Vec::new(),
            finished: false,
        };
        writer.io(|w| {
            w.out.write_all(MAGIC)?;
            w.write_bag_header(0)
        })?;
        writer.pos = (MAGIC.len() + BAG_HEADER_LEN) as u64;
        Ok(writer)
    }

    /// Adds a connection publishing messages of `kind` on `topic`; returns its id.
    pub fn connect(&mut self, topic: &str, kind: &MessageType) -> u32 {
        let id = self.connections.len() as u32;
        let header = Fields::default()
            .with("topic", topic)
            .with("type", kind.name)
            .with("md5sum", kind.md5sum)
            .with("message_definition", kind.definition);
        self.connections.push((topic.to_string(), header));
        id
    }

    /// Writes one message on connection `conn` at `time`.
    pub fn write(&mut self, conn: u32, time: BagTime, message: &[u8]) -> Result<(), RgbdError> {
        if !self.chunk_index.contains_key(&conn) && !self.in_earlier_chunk(conn) {
            let (fields, data) = self.connection_record(conn);
            write_record(&mut self.chunk, &fields, &data).expect("writing to memory");
        }
        let offset = self.chunk.len() as u32;
        let fields = Fields::op(Op::Message)
            .with_u32("conn", conn)
            .with_time("time", time);
        write_record(&mut self.chunk, &fields, message).expect("writing to memory");
        self.chunk_index
            .entry(conn)
            .or_default()
            .push((time, offset));
        self.chunk_times = Some(match self.chunk_times {
            None => (time, time),
            Some((start, end)) => (start.min(time), end.max(time)),
        });
        if self.chunk.len() >= CHUNK_THRESHOLD {
            self.io(BagWriter::close_chunk)?;
        }
        Ok(())
    }

    /// Writes the index and moves the bag into place.
    pub fn finish(mut self) -> Result<(), RgbdError> {
        self.io(|w| {
            w.close_chunk()?;
            let index_pos = w.pos;
            for conn in 0..w.connections.len() as u32 {
                let (fields, data) = w.connection_record(conn);
                write_record(&mut w.out, &fields, &data)?;
            }
            for chunk in &w.chunks {
                let (fields, data) = chunk_info_record(chunk);
                write_record(&mut w.out, &fields, &data)?;
            }
            w.out.seek(SeekFrom::Start(MAGIC.len() as u64))?;
            w.write_bag_header(index_pos)?;
            w.out.flush()?;
            w.out.get_ref().sync_all()
        })?;
        fs::rename(&self.staging, &self.path).map_err(|e| RgbdError::io(&self.path, e))?;
        self.finished = true;
        Ok(())
    }

    fn io(
        &mut self,
        f: impl FnOnce(&mut BagWriter) -> std::io::Result<()>,
    ) -> Result<(), RgbdError> {
        f(self).map_err(|e| RgbdError::io(&self.staging, e))
    }

    fn in_earlier_chunk(&self, conn: u32) -> bool {
        self.chunks.iter().any(|c| c.counts.contains_key(&conn))
    }

    fn connection_record(&self, conn: u32) -> (Fields, Vec<u8>) {
        let (topic, header) = &self.connections[conn as usize];
        let fields = Fields::op(Op::Connection)
            .with_u32("conn", conn)
            .with("topic", topic);
        (fields, header.block())
    }

    fn write_bag_header(&mut self, index_pos: u64) -> std::io::Result<()> {
        let fields = Fields::op(Op::BagHeader)
            .with_u64("index_pos", index_pos)
            .with_u32("conn_count", self.connections.len() as u32)
            .with_u32("chunk_count", self.chunks.len() as u32);
        let header_len = fields.block().len();
        let padding = vec![b' '; BAG_HEADER_LEN - 8 - header_len];
        write_record(&mut self.out, &fields, &padding).map(|_| ())
    }

    /// Writes the open chunk, if it holds anything, and its message index.
    fn close_chunk(&mut self) -> std::io::Result<()> {
        let Some((start, end)) = self.chunk_times.take() else {
            return Ok(());
        };
        let records = std::mem::take(&mut self.chunk);
        let (compression, data) = match self.compression {
            Compression::None => ("none", records.clone()),
            Compression::Lz4 => ("lz4", lz4(&records)?),
        };
        let fields = Fields::op(Op::Chunk)
            .with("compression", compression)
            .with_u32("size", records.len() as u32);
        let pos = self.pos;
        self.pos += write_record(&mut self.out, &fields, &data)?;
        let mut counts = BTreeMap::new();
        for (conn, entries) in std::mem::take(&mut self.chunk_index) {
            let fields = Fields::op(Op::IndexData)
                .with_u32("ver", 1)
                .with_u32("conn", conn)
                .with_u32("count", entries.len() as u32);
            let mut data = Vec::with_capacity(12 * entries.len());
            for (time, offset) in &entries {
                data.extend_from_slice(&time.secs.to_le_bytes());
                data.extend_from_slice(&time.nsecs.to_le_bytes());
                data.extend_from_slice(&offset.to_le_bytes());
            }
            self.pos += write_record(&mut self.out, &fields, &data)?;
            counts.insert(conn, entries.len() as u32);
        }
        self.chunks.push(ChunkInfo {
            pos,
            start,
            end,
            counts,
        });
        Ok(())
    }
}

impl Drop for BagWriter {
    fn drop(&mut self) {
        if !self.finished {
            let _ = fs::remove_file(&self.staging);
        }
    }
}

fn chunk_info_record(chunk: &ChunkInfo) -> (Fields, Vec<u8>) {
    let fields = Fields::op(Op::ChunkInfo)
        .with_u32("ver", 1)
        .with_u64("chunk_pos", chunk.pos)
        .with_time("start_time", chunk.start)
        .with_time("end_time", chunk.end)
        .with_u32("count", chunk.counts.len() as u32);
    let mut data = Vec::with_capacity(8 * chunk.counts.len());
    for (conn, count) in &chunk.counts {
        data.extend_from_slice(&conn.to_le_bytes());
        data.extend_from_slice(&count.to_le_bytes());
    }
    (fields, data)
}

/// An LZ4 frame as ROS's roslz4 reads it: independent blocks of up to 1 MiB, a content
/// checksum, no block checksums and no content size.
fn lz4(records: &[u8]) -> std::io::Result<Vec<u8>> {
    use lz4_flex::frame::{BlockMode, BlockSize, FrameInfo};
    let info = FrameInfo::new()
        .block_mode(BlockMode::Independent)
        .block_size(BlockSize::Max1MB)
        .content_checksum(true);
    let mut encoder = lz4_flex::frame::FrameEncoder::with_frame_info(info, Vec::new());
    encoder.write_all(records)?;
    encoder.finish().map_err(std::io::Error::other)
}
