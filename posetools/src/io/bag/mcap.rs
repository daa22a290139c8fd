//! MCAP files (standalone, or the storage of a ROS 2 bag), read with
//! Foxglove's `mcap` crate: its sans-I/O linear reader walks the file's
//! records front to back, and we keep schemas, channels and the messages of
//! the wanted topics. Messages are decoded by their channel's
//! `message_encoding`: `cdr` (ROS 2) or `ros1`.
//!
//! Chunks are ours: the linear reader hands each chunk record over whole
//! (`emit_chunks`), and this module decompresses it (zstd with the `zstd`
//! crate, lz4 frames with `lz4_flex`, or none), checks its CRC when the
//! writer gave one, and walks the records inside with every length checked
//! against what the chunk has left. (mcap 0.26's own chunk walk subtracts a
//! record's length from the chunk's remainder unchecked,
//! `sans_io/linear_reader.rs:745`: a record overrunning an uncompressed chunk
//! panics with overflow checks on and reads on with a wrapped count without.)
//!
//! The reader never asks for more bytes than the file has left (a record that
//! claims more ends as "truncated" at the file's size, nothing allocated for
//! it); a chunk's uncompressed size, and so every record inside it, is
//! bounded by the file size or 64 MiB, whichever is larger. Errors carry the
//! byte offset reached.

use std::collections::HashMap;
use std::fs::File;
use std::io::Read;
use std::path::Path;

use ::mcap::records::Record;
use ::mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};

use super::message::{OnMessage, RawMessage, TopicInfo};
use super::rosmsg::Encoding;
use crate::io::error::ReadError;

/// The MCAP specification's chunk opcode.
const OP_CHUNK: u8 = 0x06;

/// A chunk's records, decompressed: `limit` bounds the uncompressed size a
/// chunk may claim (nothing larger is allocated). The error says what is wrong.
fn chunk_records<'a>(
    compression: &str,
    compressed: &'a [u8],
    uncompressed_size: u64,
    crc: u32,
    limit: usize,
) -> Result<std::borrow::Cow<'a, [u8]>, String> {
    if uncompressed_size > limit as u64 {
        return Err(format!(
            "a chunk claims {uncompressed_size} bytes uncompressed, more than the limit of \
             {limit} (the file's size or 64 MiB)"
        ));
    }
    let n = uncompressed_size as usize;
    let body: std::borrow::Cow<'a, [u8]> = match compression {
        "" => compressed.into(),
        "zstd" => zstd::bulk::decompress(compressed, n)
            .map_err(|e| format!("a zstd chunk does not decompress: {e}"))?
            .into(),
        "lz4" => {
            let mut out = Vec::with_capacity(n);
            lz4_flex::frame::FrameDecoder::new(compressed)
                .take(n as u64 + 1)
                .read_to_end(&mut out)
                .map_err(|e| format!("an lz4 chunk does not decompress: {e}"))?;
            out.into()
        }
        other => {
            return Err(format!(
                "a chunk compressed with {other:?}, which evalctl cannot read (zstd, lz4 or none)"
            ))
        }
    };
    if body.len() as u64 != uncompressed_size {
        return Err(format!(
            "a chunk claims {uncompressed_size} bytes uncompressed and holds {}",
            body.len()
        ));
    }
    if crc != 0 {
        let got = crc32fast::hash(&body);
        if got != crc {
            return Err(format!(
                "a chunk's CRC is {got:#010x}, its header says {crc:#010x} (damaged)"
            ));
        }
    }
    Ok(body)
}

/// A record inside a chunk: its offset in the chunk's body, opcode and data.
type InnerRecord<'a> = (usize, u8, &'a [u8]);

/// The records of a chunk's uncompressed body; a record that does not fit in
/// what is left is an error.
fn split_records(body: &[u8]) -> Result<Vec<InnerRecord<'_>>, String> {
    let mut out = Vec::new();
    let mut j = 0;
    while j < body.len() {
        let left = body.len() - j;
        if left < 9 {
            return Err(format!(
                "the chunk ends {left} byte(s) into a record header (9 needed) at chunk offset {j}"
            ));
        }
        let opcode = body[j];
        let len = u64::from_le_bytes(body[j + 1..j + 9].try_into().expect("8 bytes"));
        if len > (left - 9) as u64 {
            return Err(format!(
                "a record (opcode {opcode:#04x}) at chunk offset {j} claims {len} bytes, and \
                 the chunk has {} left",
                left - 9
            ));
        }
        let end = j + 9 + len as usize;
        out.push((j, opcode, &body[j + 9..end]));
        j = end;
    }
    Ok(out)
}

/// What the records seen so far declared, and the topics found.
struct Scan<'w> {
    wanted: &'w [&'w str],
    // schema id → type name; channel id → topic index
    schemas: HashMap<u16, String>,
    channels: HashMap<u16, usize>,
    topics: Vec<TopicInfo>,
    want: Vec<Option<usize>>,
}

impl Scan<'_> {
    /// One record outside a chunk or inside one; `at` places it in errors.
    fn record(
        &mut self,
        opcode: u8,
        data: &[u8],
        at: &str,
        on: &mut OnMessage<'_>,
    ) -> Result<(), String> {
        // Only the records a track needs are parsed: mcap 0.26's parsers of the
        // others are not all bounds-checked (an attachment shorter than its
        // header slices out of range, `read.rs:176`), and skipping them costs
        // nothing.
        use ::mcap::records::op;
        if !matches!(opcode, op::SCHEMA | op::CHANNEL | op::MESSAGE) {
            return Ok(());
        }
        let rec = ::mcap::parse_record(opcode, data)
            .map_err(|e| format!("damaged record (opcode {opcode:#04x}){at}: {e}"))?;
        match rec {
            Record::Schema { header, .. } => {
                self.schemas.insert(header.id, header.name);
            }
            Record::Channel(c) => {
                let ty = if c.schema_id == 0 {
                    String::new()
                } else {
                    self.schemas.get(&c.schema_id).cloned().ok_or_else(|| {
                        format!(
                            "channel {} names schema {}, which no schema record declared",
                            c.topic, c.schema_id
                        )
                    })?
                };
                let encoding = match c.message_encoding.as_str() {
                    "cdr" => Some(Encoding::Cdr),
                    "ros1" => Some(Encoding::Ros1),
                    _ => None,
                };
                let idx = match self.topics.iter().position(|t| t.name == c.topic) {
                    Some(i) => {
                        if self.topics[i].msg_type != ty {
                            return Err(format!(
                                "topic {} has channels of two types, {} and {ty}",
                                c.topic, self.topics[i].msg_type
                            ));
                        }
                        i
                    }
                    None => {
                        self.want
                            .push(self.wanted.iter().position(|w| *w == c.topic));
                        self.topics.push(TopicInfo {
                            name: c.topic.clone(),
                            msg_type: ty,
                            encoding,
                            count: 0,
                        });
                        self.topics.len() - 1
                    }
                };
                self.channels.insert(c.id, idx);
            }
            Record::Message { header, data } => {
                let Some(&idx) = self.channels.get(&header.channel_id) else {
                    return Err(format!(
                        "a message of channel {}, which no channel record declared",
                        header.channel_id
                    ));
                };
                self.topics[idx].count += 1;
                if let Some(w) = self.want[idx] {
                    let count = self.topics[idx].count;
                    on(
                        &self.topics[idx],
                        RawMessage {
                            want: w,
                            time_ns: header.log_time,
                            data: &data,
                            at: format!("message {count}{at}"),
                        },
                    )?;
                }
            }
            _ => {}
        }
        Ok(())
    }
}

/// Read an MCAP file front to back, handing every message of a `wanted` topic to `on`.
pub(crate) fn scan(
    path: &Path,
    wanted: &[&str],
    on: &mut OnMessage<'_>,
) -> Result<Vec<TopicInfo>, ReadError> {
    let file = path.display().to_string();
    let io = |source| ReadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut f = File::open(path).map_err(io)?;
    let len = f.metadata().map_err(io)?.len();
    let corrupt = |offset: u64, reason: String| ReadError::Corrupt {
        file: file.clone(),
        offset,
        reason,
    };
    let limit = (len as usize).max(64 << 20);
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_record_length_limit(limit)
            .with_emit_chunks(true),
    );
    let mut pos = 0u64;
    let mut scan = Scan {
        wanted,
        schemas: HashMap::new(),
        channels: HashMap::new(),
        topics: Vec::new(),
        want: Vec::new(),
    };
    while let Some(event) = reader.next_event() {
        let event = event.map_err(|e| {
            if matches!(e, ::mcap::McapError::UnexpectedEof) {
                corrupt(
                    pos,
                    format!("the file ends at byte {len} inside a record (truncated?)"),
                )
            } else {
                corrupt(pos, format!("damaged MCAP: {e}"))
            }
        })?;
        match event {
            LinearReadEvent::ReadRequest(need) => {
                // Never more than the file has left: a lying length cannot allocate.
                let n = (need as u64).min(len - pos.min(len)) as usize;
                let buf = reader.insert(n);
                let got = loop {
                    match f.read(buf) {
                        Ok(k) => break k,
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                        Err(e) => return Err(io(e)),
                    }
                };
                pos += got as u64;
                reader.notify_read(got);
            }
            LinearReadEvent::Record { data, opcode } if opcode == OP_CHUNK => {
                let rec = ::mcap::parse_record(opcode, data)
                    .map_err(|e| corrupt(pos, format!("damaged chunk record: {e}")))?;
                let Record::Chunk { header, data } = rec else {
                    return Err(corrupt(pos, "a chunk opcode without a chunk".into()));
                };
                let body = chunk_records(
                    &header.compression,
                    &data,
                    header.uncompressed_size,
                    header.uncompressed_crc,
                    limit,
                )
                .map_err(|e| corrupt(pos, e))?;
                for (off, op, d) in split_records(&body).map_err(|e| corrupt(pos, e))? {
                    if op == OP_CHUNK {
                        return Err(corrupt(
                            pos,
                            format!("a chunk inside a chunk (chunk offset {off})"),
                        ));
                    }
                    let at = format!(" (in the chunk before byte {pos}, at chunk offset {off})");
                    scan.record(op, d, &at, on).map_err(|e| corrupt(pos, e))?;
                }
            }
            LinearReadEvent::Record { data, opcode } => {
                let at = format!(" (near byte {pos})");
                scan.record(opcode, data, &at, on)
                    .map_err(|e| corrupt(pos, e))?;
            }
        }
    }
    Ok(scan.topics)
}
