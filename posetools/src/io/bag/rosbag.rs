//! ROS 1 bags (format 2.0, as `rosbag record` and the `rosbags` package write
//! them): a small reader of the documented format (ROS wiki, Bags/Format/2.0).
//!
//! A bag is `#ROSBAG V2.0\n` and then records, each `u32 header_len, header,
//! u32 data_len, data`; a header is fields `u32 len, name=value`, `op` says
//! the kind: bag header (0x03), chunk (0x05: records inside, `compression`
//! none, bz2 or lz4, `size` uncompressed), connection (0x07: `conn`, `topic`;
//! data = the connection header with `type`), message data (0x02: `conn`,
//! `time`), index data (0x04) and chunk info (0x06), skipped. The file is read
//! once, front to back (an unindexed bag from an interrupted recorder reads
//! like a finished one); only chunks are held in memory, one at a time.
//!
//! Every length is checked against what is left of the file (or the chunk)
//! before anything is allocated; a truncated or damaged bag is an error naming
//! the byte offset of the record, never a panic.

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

use super::message::{OnMessage, RawMessage, TopicInfo};
use super::rosmsg::Encoding;
use crate::io::error::ReadError;

const MAGIC: &[u8] = b"#ROSBAG V2.0\n";
const OP_MSG_DATA: u8 = 0x02;
const OP_BAG_HEADER: u8 = 0x03;
const OP_CHUNK: u8 = 0x05;
const OP_CONNECTION: u8 = 0x07;
/// Largest uncompressed chunk accepted (rosbag's default chunks are 768 KiB).
const MAX_CHUNK: u64 = 1 << 30;

struct Scan<'a, 'b> {
    topics: Vec<TopicInfo>,
    /// Wanted index of each topic.
    want: Vec<Option<usize>>,
    conns: HashMap<u32, usize>,
    wanted: &'a [&'a str],
    on: &'a mut OnMessage<'b>,
}

/// The `name=value` fields of a record header.
type Fields<'a> = Vec<(&'a [u8], &'a [u8])>;

/// The fields of a record header.
fn fields(h: &[u8]) -> Result<Fields<'_>, String> {
    let mut v = Vec::new();
    let mut i = 0usize;
    while i < h.len() {
        if h.len() - i < 4 {
            return Err(format!(
                "a header field length cut at byte {i} of the header"
            ));
        }
        let n = u32::from_le_bytes(h[i..i + 4].try_into().expect("4")) as usize;
        i += 4;
        if n > h.len() - i {
            return Err(format!(
                "a header field of {n} bytes in a header with {} left",
                h.len() - i
            ));
        }
        let f = &h[i..i + n];
        i += n;
        let Some(eq) = f.iter().position(|&b| b == b'=') else {
            return Err("a header field without '='".into());
        };
        v.push((&f[..eq], &f[eq + 1..]));
    }
    Ok(v)
}

fn field<'a>(f: &[(&[u8], &'a [u8])], name: &str) -> Option<&'a [u8]> {
    f.iter()
        .find(|(k, _)| *k == name.as_bytes())
        .map(|(_, v)| *v)
}

fn field_u32(f: &[(&[u8], &[u8])], name: &str) -> Result<u32, String> {
    match field(f, name) {
        Some(v) if v.len() == 4 => Ok(u32::from_le_bytes(v.try_into().expect("4"))),
        Some(v) => Err(format!("field {name} has {} bytes, expected 4", v.len())),
        None => Err(format!("the record has no {name} field")),
    }
}

fn text(v: &[u8]) -> String {
    String::from_utf8_lossy(v).into_owned()
}

impl Scan<'_, '_> {
    /// One connection or message record (top level or inside a chunk).
    fn record(
        &mut self,
        op: u8,
        f: &[(&[u8], &[u8])],
        data: &[u8],
        at: &str,
    ) -> Result<(), String> {
        match op {
            OP_CONNECTION => {
                let conn = field_u32(f, "conn")?;
                let topic = text(field(f, "topic").ok_or("a connection without a topic")?);
                let cf = fields(data).map_err(|e| format!("connection header: {e}"))?;
                let ty = text(field(&cf, "type").ok_or("a connection without a type")?);
                let idx = match self.topics.iter().position(|t| t.name == topic) {
                    Some(i) => {
                        if self.topics[i].msg_type != ty {
                            return Err(format!(
                                "topic {topic} has connections of two types, {} and {ty}",
                                self.topics[i].msg_type
                            ));
                        }
                        i
                    }
                    None => {
                        self.want.push(self.wanted.iter().position(|w| *w == topic));
                        self.topics.push(TopicInfo {
                            name: topic,
                            msg_type: ty,
                            encoding: Some(Encoding::Ros1),
                            count: 0,
                        });
                        self.topics.len() - 1
                    }
                };
                self.conns.insert(conn, idx);
            }
            OP_MSG_DATA => {
                let conn = field_u32(f, "conn")?;
                let Some(&idx) = self.conns.get(&conn) else {
                    return Err(format!(
                        "a message of connection {conn}, which no connection record declared"
                    ));
                };
                let time = match field(f, "time") {
                    Some(v) if v.len() == 8 => {
                        let s = u32::from_le_bytes(v[..4].try_into().expect("4")) as u64;
                        let ns = u32::from_le_bytes(v[4..].try_into().expect("4")) as u64;
                        s * 1_000_000_000 + ns
                    }
                    _ => return Err("a message without an 8-byte time field".into()),
                };
                self.topics[idx].count += 1;
                if let Some(want) = self.want[idx] {
                    (self.on)(
                        &self.topics[idx],
                        RawMessage {
                            want,
                            time_ns: time,
                            data,
                            at: at.to_string(),
                        },
                    )?;
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// The records of an uncompressed chunk.
    fn chunk(&mut self, data: &[u8], chunk_at: u64) -> Result<(), (u64, String)> {
        let mut i = 0usize;
        let err = |i: usize, e: String| {
            (
                chunk_at,
                format!("in the chunk, at uncompressed byte {i}: {e}"),
            )
        };
        while i < data.len() {
            let rec = i;
            let take_u32 = |i: &mut usize| -> Result<usize, String> {
                if data.len() - *i < 4 {
                    return Err("the chunk ends inside a record length".into());
                }
                let n = u32::from_le_bytes(data[*i..*i + 4].try_into().expect("4")) as usize;
                *i += 4;
                if n > data.len() - *i {
                    return Err(format!(
                        "a record part of {n} bytes with {} left in the chunk",
                        data.len() - *i
                    ));
                }
                Ok(n)
            };
            let hl = take_u32(&mut i).map_err(|e| err(rec, e))?;
            let h = &data[i..i + hl];
            i += hl;
            let dl = take_u32(&mut i).map_err(|e| err(rec, e))?;
            let d = &data[i..i + dl];
            i += dl;
            let f = fields(h).map_err(|e| err(rec, e))?;
            let op = op_of(&f).map_err(|e| err(rec, e))?;
            self.record(op, &f, d, &format!("byte {chunk_at} (chunk), record {rec}"))
                .map_err(|e| err(rec, e))?;
        }
        Ok(())
    }
}

fn op_of(f: &[(&[u8], &[u8])]) -> Result<u8, String> {
    match field(f, "op") {
        Some([op]) => Ok(*op),
        Some(_) => Err("an op field that is not one byte".into()),
        None => Err("a record without an op field".into()),
    }
}

fn inflate(compression: &[u8], data: &[u8], size: u64) -> Result<Vec<u8>, String> {
    if size > MAX_CHUNK {
        return Err(format!(
            "a chunk of {size} bytes uncompressed (more than {MAX_CHUNK} are refused)"
        ));
    }
    let mut out = Vec::new();
    let res = match compression {
        b"none" => {
            out.extend_from_slice(data);
            Ok(())
        }
        b"bz2" => bzip2::read::BzDecoder::new(data)
            .take(size + 1)
            .read_to_end(&mut out)
            .map(|_| ()),
        b"lz4" => lz4_flex::frame::FrameDecoder::new(data)
            .take(size + 1)
            .read_to_end(&mut out)
            .map(|_| ()),
        other => {
            return Err(format!(
                "chunk compression {:?} is not none, bz2 or lz4",
                text(other)
            ))
        }
    };
    res.map_err(|e| format!("the {} chunk does not decompress: {e}", text(compression)))?;
    if out.len() as u64 != size {
        return Err(format!(
            "the chunk decompresses to {} bytes, its header says {size}",
            out.len()
        ));
    }
    Ok(out)
}

/// Read a bag front to back, handing every message of a `wanted` topic to `on`.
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
    let f = File::open(path).map_err(io)?;
    let len = f.metadata().map_err(io)?.len();
    let mut r = BufReader::with_capacity(1 << 20, f);
    let corrupt = |offset: u64, reason: String| ReadError::Corrupt {
        file: file.clone(),
        offset,
        reason,
    };
    let mut magic = [0u8; 13];
    if len < 13 {
        return Err(corrupt(0, format!("{len} bytes: too short for a ROS bag")));
    }
    r.read_exact(&mut magic).map_err(io)?;
    if magic != MAGIC {
        let v = text(&magic);
        return Err(corrupt(
            0,
            format!(
                "not a ROS bag of format 2.0 (starts {:?}); a 1.2 bag can be migrated with `rosbag fix`",
                v.trim_end()
            ),
        ));
    }
    let mut st = Scan {
        topics: Vec::new(),
        want: Vec::new(),
        conns: HashMap::new(),
        wanted,
        on,
    };
    let mut pos = 13u64;
    if len == 13 {
        return Err(corrupt(
            13,
            "the file ends after the magic, before the bag header record (truncated?)".into(),
        ));
    }
    let mut first = true;
    while pos < len {
        let rec = pos;
        let truncated = |what: &str| {
            corrupt(
                rec,
                format!(
                    "the file ends at byte {len} inside the {what} of this record (truncated?)"
                ),
            )
        };
        let read_len = |r: &mut BufReader<File>, pos: &mut u64, what: &str| {
            if len - *pos < 4 {
                return Err(truncated(what));
            }
            let mut b = [0u8; 4];
            r.read_exact(&mut b).map_err(io)?;
            *pos += 4;
            let n = u32::from_le_bytes(b) as u64;
            if n > len - *pos {
                return Err(corrupt(
                    rec,
                    format!(
                        "the record's {what} says {n} bytes, only {} are left in the file (truncated?)",
                        len - *pos
                    ),
                ));
            }
            Ok(n)
        };
        let hl = read_len(&mut r, &mut pos, "header length")?;
        let mut h = vec![0u8; hl as usize];
        r.read_exact(&mut h).map_err(io)?;
        pos += hl;
        let dl = read_len(&mut r, &mut pos, "data length")?;
        let f = fields(&h).map_err(|e| corrupt(rec, e))?;
        let op = op_of(&f).map_err(|e| corrupt(rec, e))?;
        if first {
            if op != OP_BAG_HEADER {
                return Err(corrupt(
                    rec,
                    format!("the first record is op {op:#04x}, not the bag header"),
                ));
            }
            // A finished bag says where its index is: past the end means cut.
            if let Some(v) = field(&f, "index_pos") {
                let at =
                    u64::from_le_bytes(v.try_into().map_err(|_| {
                        corrupt(rec, "an index_pos field that is not 8 bytes".into())
                    })?);
                if at > len {
                    return Err(corrupt(
                        rec,
                        format!(
                            "the bag header puts the index at byte {at}, past the end of the \
                             file ({len} bytes): truncated"
                        ),
                    ));
                }
            }
            first = false;
        }
        match op {
            OP_CHUNK | OP_CONNECTION | OP_MSG_DATA => {
                let mut d = vec![0u8; dl as usize];
                r.read_exact(&mut d).map_err(io)?;
                if op == OP_CHUNK {
                    let compression = field(&f, "compression")
                        .ok_or_else(|| corrupt(rec, "a chunk without compression field".into()))?;
                    let size = field_u32(&f, "size").map_err(|e| corrupt(rec, e))? as u64;
                    let data = inflate(compression, &d, size).map_err(|e| corrupt(rec, e))?;
                    drop(d);
                    st.chunk(&data, rec).map_err(|(o, e)| corrupt(o, e))?;
                } else {
                    st.record(op, &f, &d, &format!("byte {rec}"))
                        .map_err(|e| corrupt(rec, e))?;
                }
            }
            _ => r.seek_relative(dl as i64).map_err(io)?,
        }
        pos += dl;
    }
    Ok(st.topics)
}
