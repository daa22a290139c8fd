//! Tracks from recordings: ROS 1 bags ([`rosbag`]), ROS 2 bag folders
//! ([`ros2`]: `metadata.yaml` + `.db3` or `.mcap` storage) and
//! standalone MCAP files ([`mod@mcap`]), one topic at a time.
//!
//! A topic of `PoseStamped`, `PoseWithCovarianceStamped`, `TransformStamped` or
//! `Odometry` messages is one pose per message ([`rosmsg`]). A
//! `tf2_msgs/TFMessage` topic (usually `/tf`) needs the transform to follow,
//! `PARENT:CHILD`: the chain between the two frames is composed through every
//! intermediate frame, with the links of `/tf_static` (read whenever the
//! recording has it) as constants. The track is sampled at every stamp at
//! which a moving link of the chain was published; the other moving links are
//! interpolated there (linear position, slerp), and stamps outside a link's
//! published span are dropped (tf2 refuses to extrapolate, too). evo samples a
//! tf chain at a fixed rate instead (its `tf_cache_lookup_frequency`), through
//! ROS's own tf2 library.
//!
//! Stamps are the message header's (`sec + nanosec·1e-9`, as evo), or with
//! [`Selection::record_time`] the time the recorder stored the message. The
//! poses are sorted by stamp (stable): a header stamp may lag the record
//! order, and every reader of this crate delivers sorted time.
//!
//! Errors name the file, and for a damaged container the byte offset; a topic
//! that is missing lists the recording's topics with their types and counts,
//! an unsupported type names itself and the supported ones.
//!
//! This file is the dispatch on top: it picks the container reader by
//! format, decodes the messages they hand up and builds the track. The
//! container readers only walk their files and hand each message of a wanted
//! topic to a callback (the types of `message.rs`, which sits below them all);
//! `tf.rs` composes a tf chain; `ros2.rs` reads its `.mcap` storage through
//! [`mod@mcap`]. Nothing below calls back into this file.

#[cfg(feature = "recordings")]
pub mod mcap;
mod message;
#[cfg(feature = "recordings")]
pub mod ros2;
#[cfg(feature = "recordings")]
pub mod rosbag;
pub mod rosmsg;
mod tf;

use std::path::Path;

use nalgebra::{Quaternion, Vector3};

use super::builder::TrackBuilder;
use super::error::ReadError;
use super::format::Format;
use super::loaded::Loaded;
pub use message::TopicInfo;
use message::{OnMessage, RawMessage};
use rosmsg::{Decoded, MsgType, StampedPose};
use tf::{tf_chain, tf_links, Samples};

/// What to read from a recording.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Selection {
    /// The topic (e.g. `/groundtruth`, `/tf`).
    pub topic: Option<String>,
    /// For a TFMessage topic: the transform `(parent, child)` to follow
    /// (ignored for the other types).
    pub tf: Option<(String, String)>,
    /// Stamps from the recorder's time instead of the message header.
    pub record_time: bool,
}

/// The first bytes of an MCAP file (the MCAP specification's magic).
const MCAP_MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// Is `path` a recording, and which kind: by layout (a folder with
/// `metadata.yaml`, or `.db3`/`.mcap` files) and by magic bytes.
pub fn detect(path: &Path) -> Option<Format> {
    if path.is_dir() {
        let has = |ext: &str| {
            std::fs::read_dir(path).ok().is_some_and(|rd| {
                rd.flatten()
                    .any(|e| e.path().extension().is_some_and(|x| x == ext))
            })
        };
        return (path.join("metadata.yaml").is_file() || has("db3") || has("mcap"))
            .then_some(Format::Bag2);
    }
    if path.file_name().is_some_and(|n| n == "metadata.yaml") {
        return Some(Format::Bag2);
    }
    let mut magic = [0u8; 16];
    let n = {
        use std::io::Read;
        let mut f = std::fs::File::open(path).ok()?;
        let mut n = 0;
        while n < magic.len() {
            match f.read(&mut magic[n..]) {
                Ok(0) | Err(_) => break,
                Ok(k) => n += k,
            }
        }
        n
    };
    let m = &magic[..n];
    if m.starts_with(b"#ROSBAG V") {
        Some(Format::Bag)
    } else if m.starts_with(MCAP_MAGIC) {
        Some(Format::Mcap)
    } else if m.starts_with(b"SQLite format 3\0") {
        Some(Format::Bag2)
    } else {
        None
    }
}

/// The topics of a recording.
pub fn topics(path: &Path, format: Format) -> Result<Vec<TopicInfo>, ReadError> {
    scan(path, format, &[], &mut |_, _| Ok(()))
}

fn scan(
    path: &Path,
    format: Format,
    wanted: &[&str],
    on: &mut OnMessage<'_>,
) -> Result<Vec<TopicInfo>, ReadError> {
    match format {
        #[cfg(feature = "recordings")]
        Format::Bag => rosbag::scan(path, wanted, on),
        #[cfg(feature = "recordings")]
        Format::Bag2 => ros2::scan(path, wanted, on),
        #[cfg(feature = "recordings")]
        Format::Mcap => mcap::scan(path, wanted, on),
        #[cfg(not(feature = "recordings"))]
        Format::Bag | Format::Bag2 | Format::Mcap => {
            let _ = (wanted, on);
            Err(ReadError::Format {
                file: path.display().to_string(),
                reason: format!(
                    "a {format} recording, and this evalctl was built without the `recordings` \
                     feature (the demo's `--no-default-features` build): rebuild with \
                     `cargo build --release -p evalctl` to read bags and MCAP"
                ),
            })
        }
        f => Err(ReadError::Format {
            file: path.display().to_string(),
            reason: format!("{f} is a text format, not a recording"),
        }),
    }
}

/// The list of topics for a message: `/a (geometry_msgs/PoseStamped, 798 messages), …`.
fn topic_list(topics: &[TopicInfo]) -> String {
    if topics.is_empty() {
        return "it has no topics".into();
    }
    let items: Vec<String> = topics
        .iter()
        .map(|t| {
            let mark = if MsgType::from_name(&t.msg_type).is_some() {
                ""
            } else {
                ", not a pose type"
            };
            format!("{} ({}, {} messages{mark})", t.name, t.msg_type, t.count)
        })
        .collect();
    format!("its topics are: {}", items.join("; "))
}

/// Read one track from a recording.
pub fn read(path: &Path, format: Format, sel: &Selection) -> Result<Loaded, ReadError> {
    let file = path.display().to_string();
    let fail = |reason: String| ReadError::Format {
        file: file.clone(),
        reason,
    };
    let Some(topic) = sel.topic.as_deref() else {
        let topics = topics(path, format)?;
        return Err(fail(format!(
            "a {} recording holds several tracks: say which topic (--gt-topic/--est-topic/--topic); {}",
            format,
            topic_list(&topics)
        )));
    };
    // One pass collects the topic and /tf_static (for a tf chain).
    let wanted: Vec<&str> = if sel.tf.is_some() && topic != "/tf_static" {
        vec![topic, "/tf_static"]
    } else {
        vec![topic]
    };
    let mut poses: Vec<(u64, StampedPose, usize)> = Vec::new();
    let mut transforms: [Vec<(u64, StampedPose)>; 2] = [Vec::new(), Vec::new()];
    let mut n_msg = 0usize;
    let mut on = |t: &TopicInfo, m: RawMessage<'_>| -> Result<(), String> {
        let Some(ty) = MsgType::from_name(&t.msg_type) else {
            return Ok(()); // named below, with the supported types
        };
        let Some(enc) = t.encoding else {
            return Err(format!(
                "topic {} is not in ROS 1 or CDR encoding: cannot decode {}",
                t.name, t.msg_type
            ));
        };
        let d = rosmsg::decode(ty, enc, m.data)
            .map_err(|e| format!("{} message on {} at {}: {e}", t.msg_type, t.name, m.at))?;
        match d {
            Decoded::Pose(p) if m.want == 0 => {
                n_msg += 1;
                poses.push((m.time_ns, p, n_msg));
            }
            Decoded::Pose(_) => {}
            Decoded::Transforms(v) => {
                let slot = if m.want == 0 && topic != "/tf_static" {
                    0
                } else {
                    1
                };
                transforms[slot].extend(v.into_iter().map(|p| (m.time_ns, p)));
            }
        }
        Ok(())
    };
    let topics = scan(path, format, &wanted, &mut on)?;
    let Some(info) = topics.iter().find(|t| t.name == topic) else {
        return Err(fail(format!(
            "no topic {topic:?} in this recording; {}",
            topic_list(&topics)
        )));
    };
    let Some(ty) = MsgType::from_name(&info.msg_type) else {
        return Err(fail(format!(
            "topic {topic} has message type {}, which holds no pose evalctl reads; \
             supported: {}",
            info.msg_type,
            MsgType::SUPPORTED
        )));
    };
    if ty == MsgType::TfMessage {
        let Some((parent, child)) = &sel.tf else {
            let frames = tf_links(&transforms);
            return Err(fail(format!(
                "topic {topic} holds tf2_msgs/TFMessage: say which transform to follow with \
                 --tf PARENT:CHILD (links seen: {frames})"
            )));
        };
        let [dynamic, statics] = transforms;
        let samples = tf_chain(&dynamic, &statics, parent, child, sel.record_time)
            .map_err(|e| fail(format!("--tf {parent}:{child}: {e}")))?;
        return build(samples, &file, format);
    }
    if poses.is_empty() {
        return Err(fail(format!("topic {topic} has no messages")));
    }
    let samples = poses
        .into_iter()
        .map(|(ns, p, i)| {
            let t = if sel.record_time {
                ns_to_s(ns)
            } else {
                p.stamp()
            };
            (t, i, iso_of(&p))
        })
        .collect();
    build(samples, &file, format)
}

fn ns_to_s(ns: u64) -> f64 {
    (ns / 1_000_000_000) as f64 + (ns % 1_000_000_000) as f64 * 1e-9
}

/// The message's pose, its quaternion as given (any norm: the builder normalises and warns).
fn iso_of(p: &StampedPose) -> (Vector3<f64>, Quaternion<f64>) {
    let [x, y, z, w] = p.rotation;
    (
        Vector3::new(p.translation[0], p.translation[1], p.translation[2]),
        Quaternion::new(w, x, y, z),
    )
}

/// Sort by stamp (stable) and build the track; `i` is the message number for errors.
fn build(mut samples: Samples, file: &str, format: Format) -> Result<Loaded, ReadError> {
    if samples.iter().any(|s| !s.0.is_finite()) {
        return Err(ReadError::Format {
            file: file.into(),
            reason: "a stamp is not finite".into(),
        });
    }
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut b = TrackBuilder::with_capacity(samples.len());
    for (t, i, (p, q)) in samples {
        b.push(i, t, p, q).map_err(|kind| ReadError::Format {
            file: file.into(),
            reason: format!("message {i}: {kind}"),
        })?;
    }
    Ok(b.finish(format))
}

#[cfg(all(test, feature = "recordings"))]
mod tests {
    use super::rosmsg::tests::Writer;
    use super::rosmsg::Encoding;
    use super::*;

    fn pose_msg(enc: Encoding, i: u32) -> Vec<u8> {
        let mut w = Writer::new(enc);
        w.header(10 + i, 0, "world");
        w.pose([i as f64, 0.5, 0.25], [0.0, 0.0, 0.0, 1.0]);
        w.buf
    }

    fn ros1_record(fields: &[(&str, &[u8])], data: &[u8]) -> Vec<u8> {
        let mut h = Vec::new();
        for (k, v) in fields {
            h.extend_from_slice(&((k.len() + 1 + v.len()) as u32).to_le_bytes());
            h.extend_from_slice(k.as_bytes());
            h.push(b'=');
            h.extend_from_slice(v);
        }
        let mut r = (h.len() as u32).to_le_bytes().to_vec();
        r.extend_from_slice(&h);
        r.extend_from_slice(&(data.len() as u32).to_le_bytes());
        r.extend_from_slice(data);
        r
    }

    /// A ROS 1 bag of three /gt PoseStamped in one chunk.
    fn ros1_bag(compression: &str) -> Vec<u8> {
        let mut conn_hdr = Vec::new();
        for f in ["topic=/gt", "type=geometry_msgs/PoseStamped"] {
            conn_hdr.extend_from_slice(&(f.len() as u32).to_le_bytes());
            conn_hdr.extend_from_slice(f.as_bytes());
        }
        let zero = 0u32.to_le_bytes();
        let mut inner = ros1_record(
            &[("op", &[7]), ("conn", &zero), ("topic", b"/gt")],
            &conn_hdr,
        );
        for i in 0..3u32 {
            let mut time = (10 + i).to_le_bytes().to_vec();
            time.extend_from_slice(&zero);
            inner.extend(ros1_record(
                &[("op", &[2]), ("conn", &zero), ("time", &time)],
                &pose_msg(Encoding::Ros1, i),
            ));
        }
        let data = match compression {
            "none" => inner.clone(),
            "bz2" => {
                use std::io::Write;
                let mut e = bzip2::write::BzEncoder::new(Vec::new(), bzip2::Compression::fast());
                e.write_all(&inner).expect("bz2");
                e.finish().expect("bz2")
            }
            _ => {
                use std::io::Write;
                let mut e = lz4_flex::frame::FrameEncoder::new(Vec::new());
                e.write_all(&inner).expect("lz4");
                e.finish().expect("lz4")
            }
        };
        let size = (inner.len() as u32).to_le_bytes();
        let mut bag = b"#ROSBAG V2.0\n".to_vec();
        bag.extend(ros1_record(
            &[("op", &[3]), ("index_pos", &0u64.to_le_bytes())],
            &[b' '; 16],
        ));
        bag.extend(ros1_record(
            &[
                ("op", &[5]),
                ("compression", compression.as_bytes()),
                ("size", &size),
            ],
            &data,
        ));
        bag
    }

    fn gt() -> Selection {
        Selection {
            topic: Some("/gt".into()),
            ..Selection::default()
        }
    }

    #[test]
    fn detection_uses_the_mcap_crates_magic() {
        assert_eq!(MCAP_MAGIC, ::mcap::MAGIC);
    }

    #[test]
    fn a_ros1_bag_reads_in_every_compression_and_every_cut_is_an_error_with_an_offset() {
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("x.bag");
        let header_len = ros1_record(
            &[("op", &[3]), ("index_pos", &0u64.to_le_bytes())],
            &[b' '; 16],
        )
        .len();
        for c in ["none", "bz2", "lz4"] {
            let bag = ros1_bag(c);
            std::fs::write(&p, &bag).expect("write");
            assert_eq!(detect(&p), Some(Format::Bag));
            let l = read(&p, Format::Bag, &gt()).expect(c);
            assert_eq!(l.track.stamps, vec![10.0, 11.0, 12.0], "{c}");
            assert_eq!(l.track.positions[2], Vector3::new(2.0, 0.5, 0.25));
            let empty = 13 + header_len;
            for cut in 13..bag.len() {
                std::fs::write(&p, &bag[..cut]).expect("write");
                match read(&p, Format::Bag, &gt()) {
                    Err(ReadError::Corrupt { offset, .. }) => assert!(offset <= cut as u64),
                    // Right after the bag header record: an empty unindexed bag
                    // (what an interrupted recorder leaves), not a damaged one.
                    Err(ReadError::Format { reason, .. }) if cut == empty => {
                        assert!(reason.contains("no topic"), "{reason}")
                    }
                    other => panic!("{c} cut at {cut}: {other:?}"),
                }
            }
        }
        // A lying length is refused before anything is allocated for it.
        let mut bag = ros1_bag("none");
        let at = 13 + header_len;
        bag[at..at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
        std::fs::write(&p, &bag).expect("write");
        let e = read(&p, Format::Bag, &gt())
            .expect_err("lying length")
            .to_string();
        assert!(
            e.contains(&format!("at byte {at}")) && e.contains("4294967295"),
            "{e}"
        );
    }

    /// An MCAP record: opcode, little-endian u64 length, body.
    fn rec(op: u8, body: &[u8]) -> Vec<u8> {
        let mut v = vec![op];
        v.extend_from_slice(&(body.len() as u64).to_le_bytes());
        v.extend_from_slice(body);
        v
    }

    /// An unchunked MCAP of three /gt PoseStamped (CDR).
    fn mcap_file() -> Vec<u8> {
        fn s(x: &str) -> Vec<u8> {
            let mut v = (x.len() as u32).to_le_bytes().to_vec();
            v.extend_from_slice(x.as_bytes());
            v
        }
        let mut out = ::mcap::MAGIC.to_vec();
        out.extend(rec(1, &[s("ros2"), s("test")].concat()));
        out.extend(rec(
            3,
            &[
                1u16.to_le_bytes().to_vec(),
                s("geometry_msgs/msg/PoseStamped"),
                s("ros2msg"),
                s(""),
            ]
            .concat(),
        ));
        out.extend(rec(
            4,
            &[
                1u16.to_le_bytes().to_vec(),
                1u16.to_le_bytes().to_vec(),
                s("/gt"),
                s("cdr"),
                0u32.to_le_bytes().to_vec(),
            ]
            .concat(),
        ));
        for i in 0..3u32 {
            let t = ((10 + i) as u64 * 1_000_000_000).to_le_bytes();
            let body = [
                1u16.to_le_bytes().to_vec(),
                i.to_le_bytes().to_vec(),
                t.to_vec(),
                t.to_vec(),
                pose_msg(Encoding::Cdr, i),
            ]
            .concat();
            out.extend(rec(5, &body));
        }
        out.extend(rec(0x0f, &0u32.to_le_bytes()));
        out.extend(rec(2, &[0u8; 20]));
        out.extend_from_slice(::mcap::MAGIC);
        out
    }

    #[test]
    fn an_mcap_file_reads_and_every_cut_is_an_error_with_an_offset() {
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("x.mcap");
        let m = mcap_file();
        std::fs::write(&p, &m).expect("write");
        assert_eq!(detect(&p), Some(Format::Mcap));
        let l = read(&p, Format::Mcap, &gt()).expect("mcap");
        assert_eq!(l.track.stamps, vec![10.0, 11.0, 12.0]);
        for cut in 0..m.len() {
            std::fs::write(&p, &m[..cut]).expect("write");
            match read(&p, Format::Mcap, &gt()) {
                Err(ReadError::Corrupt { offset, .. }) => assert!(offset <= cut as u64),
                other => panic!("cut at {cut}: {other:?}"),
            }
        }
        // A record claiming 2^60 bytes: "truncated" at the file's end, nothing allocated.
        let mut bad = m.clone();
        bad[9..17].copy_from_slice(&(1u64 << 60).to_le_bytes());
        std::fs::write(&p, &bad).expect("write");
        let e = read(&p, Format::Mcap, &gt()).expect_err("huge").to_string();
        assert!(e.contains("at byte"), "{e}");
    }

    /// An uncompressed chunk whose last record claims more bytes than the
    /// chunk has left (a case of the `recording` fuzz target). The mcap crate
    /// (0.26) subtracts past zero there (`linear_reader.rs:745`): a panic where
    /// overflow checks are on (debug and test builds), a wrapped count and a
    /// "truncated" error where they are off. Cargo.toml turns them off for that
    /// crate in every profile, so every build gives the error, never the panic.
    #[test]
    fn a_record_overrunning_its_uncompressed_chunk_is_an_error_not_a_panic() {
        let m = mcap_file();
        // The first record after the header (the schema) goes into a chunk.
        let header_end = 8 + 9 + u64::from_le_bytes(m[9..17].try_into().expect("8")) as usize;
        let inner_len =
            9 + u64::from_le_bytes(m[header_end + 1..header_end + 9].try_into().expect("8"))
                as usize;
        let inner = &m[header_end..header_end + inner_len];
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("x.mcap");
        for keep in 1..inner_len {
            let mut body = Vec::new();
            body.extend_from_slice(&0u64.to_le_bytes()); // message start time
            body.extend_from_slice(&0u64.to_le_bytes()); // message end time
            body.extend_from_slice(&(keep as u64).to_le_bytes()); // uncompressed size
            body.extend_from_slice(&0u32.to_le_bytes()); // uncompressed crc (none)
            body.extend_from_slice(&0u32.to_le_bytes()); // compression "" (none)
            body.extend_from_slice(&(keep as u64).to_le_bytes()); // records length
            body.extend_from_slice(&inner[..keep]); // the record, cut inside the chunk
            let mut file = m[..header_end].to_vec();
            file.extend(rec(6, &body));
            file.extend_from_slice(&m[header_end + inner_len..]);
            std::fs::write(&p, &file).expect("write");
            match read(&p, Format::Mcap, &gt()) {
                Err(ReadError::Corrupt { .. }) => {}
                other => panic!("record cut to {keep} of {inner_len} bytes: {other:?}"),
            }
        }
    }

    /// A chunk record holding `records` compressed with `compression`.
    fn chunk(compression: &str, records: &[u8], crc: u32) -> Vec<u8> {
        let data = match compression {
            "zstd" => zstd::bulk::compress(records, 3).expect("zstd"),
            "lz4" => {
                use std::io::Write;
                let mut e = lz4_flex::frame::FrameEncoder::new(Vec::new());
                e.write_all(records).expect("lz4");
                e.finish().expect("lz4 end")
            }
            _ => records.to_vec(), // none, or a name the reader must refuse
        };
        let mut body = Vec::new();
        body.extend_from_slice(&0u64.to_le_bytes()); // message start time
        body.extend_from_slice(&0u64.to_le_bytes()); // message end time
        body.extend_from_slice(&(records.len() as u64).to_le_bytes()); // uncompressed size
        body.extend_from_slice(&crc.to_le_bytes()); // uncompressed crc (0: none)
        body.extend_from_slice(&(compression.len() as u32).to_le_bytes());
        body.extend_from_slice(compression.as_bytes());
        body.extend_from_slice(&(data.len() as u64).to_le_bytes()); // records length
        body.extend_from_slice(&data);
        rec(6, &body)
    }

    /// The header of `mcap_file()` and its records after it (schema, channel,
    /// three messages), and the rest (data end, footer, magic).
    fn mcap_parts() -> (Vec<u8>, Vec<u8>, Vec<u8>) {
        let m = mcap_file();
        let header_end = 8 + 9 + u64::from_le_bytes(m[9..17].try_into().expect("8")) as usize;
        let mut j = header_end;
        for _ in 0..5 {
            j += 9 + u64::from_le_bytes(m[j + 1..j + 9].try_into().expect("8")) as usize;
        }
        (
            m[..header_end].to_vec(),
            m[header_end..j].to_vec(),
            m[j..].to_vec(),
        )
    }

    /// Records a track does not need are skipped unparsed: an attachment whose
    /// body is shorter than its own header makes mcap 0.26's parser slice out
    /// of range (a panic; a case of the `recording` fuzz target), and so would
    /// other damaged records evalctl has no use for.
    #[test]
    fn records_a_track_does_not_need_are_skipped_even_when_damaged() {
        let (head, records, tail) = mcap_parts();
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("x.mcap");
        // op 0x09 attachment: log time, create time, name "", media type "",
        // data length — and no data or CRC after it.
        let short_attachment = rec(9, &[0u8; 32]);
        // op 0x0c metadata and 0x07 message index with lying counts.
        let metadata = rec(0x0c, &[0xff; 12]);
        let index = rec(0x07, &[0xff; 10]);
        for junk in [&short_attachment, &metadata, &index] {
            let file = [head.clone(), junk.clone(), records.clone(), tail.clone()].concat();
            std::fs::write(&p, &file).expect("write");
            let l = read(&p, Format::Mcap, &gt()).expect("the track is read");
            assert_eq!(l.track.stamps, vec![10.0, 11.0, 12.0]);
            // Inside a chunk too.
            let chunked = [
                head.clone(),
                chunk("zstd", &[junk.clone(), records.clone()].concat(), 0),
                tail.clone(),
            ]
            .concat();
            std::fs::write(&p, &chunked).expect("write");
            let l = read(&p, Format::Mcap, &gt()).expect("the track is read from the chunk");
            assert_eq!(l.track.stamps, vec![10.0, 11.0, 12.0]);
        }
    }

    #[test]
    fn chunked_mcap_reads_in_every_compression_with_and_without_crc() {
        let (head, records, tail) = mcap_parts();
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("x.mcap");
        for c in ["", "zstd", "lz4"] {
            for crc in [0, crc32fast::hash(&records)] {
                std::fs::write(
                    &p,
                    [head.clone(), chunk(c, &records, crc), tail.clone()].concat(),
                )
                .expect("write");
                let l = read(&p, Format::Mcap, &gt()).unwrap_or_else(|e| panic!("{c:?}: {e}"));
                assert_eq!(l.track.stamps, vec![10.0, 11.0, 12.0], "{c:?}");
                assert_eq!(l.track.positions[2], Vector3::new(2.0, 0.5, 0.25));
            }
        }
    }

    /// Every cut of the records inside a compressed or uncompressed chunk (the
    /// chunk's sizes consistent with the cut, so only the inner framing can
    /// notice), a lying uncompressed size, a wrong CRC and an unknown
    /// compression: each an error with the chunk's offset, never a panic.
    #[test]
    fn records_overrunning_a_compressed_chunk_and_damaged_chunks_are_errors() {
        let (head, records, tail) = mcap_parts();
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("x.mcap");
        let read_err = |file: Vec<u8>| {
            std::fs::write(&p, &file).expect("write");
            match read(&p, Format::Mcap, &gt()) {
                Err(ReadError::Corrupt { offset, reason, .. }) => {
                    assert!(offset <= file.len() as u64);
                    reason
                }
                other => panic!("{other:?}"),
            }
        };
        for c in ["", "zstd", "lz4"] {
            for keep in 1..records.len() {
                // The cut must fall inside a record to be an error.
                let mut j = 0;
                while j < keep {
                    j += 9 + u64::from_le_bytes(records[j + 1..j + 9].try_into().expect("8"))
                        as usize;
                }
                if j == keep {
                    continue;
                }
                let reason =
                    read_err([head.clone(), chunk(c, &records[..keep], 0), tail.clone()].concat());
                assert!(
                    reason.contains("chunk offset") || reason.contains("record header"),
                    "{c:?} cut at {keep}: {reason}"
                );
            }
        }
        // The uncompressed size lies (larger than the data): refused, not allocated.
        let mut big = chunk("zstd", &records, 0);
        big[9 + 16..9 + 24].copy_from_slice(&(1u64 << 40).to_le_bytes());
        let reason = read_err([head.clone(), big, tail.clone()].concat());
        assert!(reason.contains("more than the limit"), "{reason}");
        let mut off_by_one = chunk("lz4", &records, 0);
        let n = records.len() as u64 + 1;
        off_by_one[9 + 16..9 + 24].copy_from_slice(&n.to_le_bytes());
        let reason = read_err([head.clone(), off_by_one, tail.clone()].concat());
        assert!(reason.contains("holds"), "{reason}");
        let crc = crc32fast::hash(&records) ^ 1;
        let reason = read_err([head.clone(), chunk("zstd", &records, crc), tail.clone()].concat());
        assert!(reason.contains("CRC"), "{reason}");
        let reason = read_err([head.clone(), chunk("bz2", &records, 0), tail.clone()].concat());
        assert!(reason.contains("cannot read"), "{reason}");
        // A chunk inside a chunk.
        let nested = chunk("", &chunk("", &records, 0), 0);
        let reason = read_err([head, nested, tail].concat());
        assert!(reason.contains("a chunk inside a chunk"), "{reason}");
    }
}
