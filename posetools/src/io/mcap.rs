//! MCAP files (standalone, or the storage of a ROS 2 bag), read with
//! Foxglove's `mcap` crate: its sans-I/O linear reader walks the records front
//! to back (chunks decompressed one at a time: zstd, lz4 or none), and we keep
//! schemas, channels and the messages of the wanted topics. Messages are
//! decoded by their channel's `message_encoding`: `cdr` (ROS 2) or `ros1`.
//!
//! The reader never asks for more bytes than the file has left (a record that
//! claims more ends as "truncated" at the file's size, nothing allocated for
//! it); records inside a compressed chunk are bounded by the file size or
//! 64 MiB, whichever is larger. Errors carry the byte offset reached.

use std::collections::HashMap;
use std::fs::File;
use std::io::Read;
use std::path::Path;

use ::mcap::records::Record;
use ::mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};

use super::bag::{OnMessage, RawMessage, TopicInfo};
use super::rosmsg::Encoding;
use super::ReadError;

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
        LinearReaderOptions::default().with_record_length_limit(limit),
    );
    let mut pos = 0u64;
    // schema id → type name; channel id → topic index
    let mut schemas: HashMap<u16, String> = HashMap::new();
    let mut channels: HashMap<u16, usize> = HashMap::new();
    let mut topics: Vec<TopicInfo> = Vec::new();
    let mut want: Vec<Option<usize>> = Vec::new();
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
            LinearReadEvent::Record { data, opcode } => {
                let rec = ::mcap::parse_record(opcode, data).map_err(|e| {
                    corrupt(pos, format!("damaged record (opcode {opcode:#04x}): {e}"))
                })?;
                match rec {
                    Record::Schema { header, .. } => {
                        schemas.insert(header.id, header.name);
                    }
                    Record::Channel(c) => {
                        let ty = if c.schema_id == 0 {
                            String::new()
                        } else {
                            schemas.get(&c.schema_id).cloned().ok_or_else(|| {
                                corrupt(
                                    pos,
                                    format!(
                                        "channel {} names schema {}, which no schema record declared",
                                        c.topic, c.schema_id
                                    ),
                                )
                            })?
                        };
                        let encoding = match c.message_encoding.as_str() {
                            "cdr" => Some(Encoding::Cdr),
                            "ros1" => Some(Encoding::Ros1),
                            _ => None,
                        };
                        let idx = match topics.iter().position(|t| t.name == c.topic) {
                            Some(i) => {
                                if topics[i].msg_type != ty {
                                    return Err(corrupt(
                                        pos,
                                        format!(
                                            "topic {} has channels of two types, {} and {ty}",
                                            c.topic, topics[i].msg_type
                                        ),
                                    ));
                                }
                                i
                            }
                            None => {
                                want.push(wanted.iter().position(|w| *w == c.topic));
                                topics.push(TopicInfo {
                                    name: c.topic.clone(),
                                    msg_type: ty,
                                    encoding,
                                    count: 0,
                                });
                                topics.len() - 1
                            }
                        };
                        channels.insert(c.id, idx);
                    }
                    Record::Message { header, data } => {
                        let Some(&idx) = channels.get(&header.channel_id) else {
                            return Err(corrupt(
                                pos,
                                format!(
                                    "a message of channel {}, which no channel record declared",
                                    header.channel_id
                                ),
                            ));
                        };
                        topics[idx].count += 1;
                        if let Some(w) = want[idx] {
                            let count = topics[idx].count;
                            on(
                                &topics[idx],
                                RawMessage {
                                    want: w,
                                    time_ns: header.log_time,
                                    data: &data,
                                    at: format!("message {count} (near byte {pos})"),
                                },
                            )
                            .map_err(|e| corrupt(pos, e))?;
                        }
                    }
                    _ => {}
                }
            }
        }
    }
    Ok(topics)
}
