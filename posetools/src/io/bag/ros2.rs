//! ROS 2 bags: a folder with `metadata.yaml` (rosbag2's description: the
//! storage, `sqlite3` or `mcap`, and the files in order) and its storage
//! files. `.db3` files are SQLite databases (tables `topics(id, name, type,
//! serialization_format)` and `messages(topic_id, timestamp, data)`), read
//! with `rusqlite` on SQLite compiled in, opened read-only and immutable (no
//! journal or lock file is created beside a bag); `.mcap` files are read by
//! [`super::mcap`]. Also accepted: the path of `metadata.yaml` itself, a folder
//! without it (its `.db3`/`.mcap` files in name order), or one `.db3` file.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::message::{OnMessage, RawMessage, TopicInfo};
use super::rosmsg::Encoding;
use crate::io::error::ReadError;

#[derive(Debug, Deserialize)]
struct Metadata {
    rosbag2_bagfile_information: Info,
}

#[derive(Debug, Deserialize)]
struct Info {
    #[serde(default)]
    storage_identifier: String,
    #[serde(default)]
    relative_file_paths: Vec<String>,
}

/// The storage files of a bag, in order.
fn files(path: &Path) -> Result<Vec<PathBuf>, ReadError> {
    let fail = |reason: String| ReadError::Format {
        file: path.display().to_string(),
        reason,
    };
    let io = |source| ReadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let (dir, meta) = if path.is_dir() {
        (path.to_path_buf(), path.join("metadata.yaml"))
    } else if path.file_name().is_some_and(|n| n == "metadata.yaml") {
        (
            path.parent().unwrap_or(Path::new(".")).to_path_buf(),
            path.to_path_buf(),
        )
    } else {
        return Ok(vec![path.to_path_buf()]);
    };
    if meta.is_file() {
        let text = std::fs::read_to_string(&meta).map_err(|source| ReadError::Io {
            path: meta.clone(),
            source,
        })?;
        let m: Metadata = serde_saphyr::from_str(&text).map_err(|e| ReadError::Format {
            file: meta.display().to_string(),
            reason: format!("not a rosbag2 metadata.yaml: {e}"),
        })?;
        let info = m.rosbag2_bagfile_information;
        if !matches!(info.storage_identifier.as_str(), "sqlite3" | "mcap" | "") {
            return Err(fail(format!(
                "storage {:?} is not sqlite3 or mcap",
                info.storage_identifier
            )));
        }
        let mut v = Vec::new();
        for rel in &info.relative_file_paths {
            let p = Path::new(rel);
            if p.is_absolute() || p.components().any(|c| c == std::path::Component::ParentDir) {
                return Err(fail(format!(
                    "storage file {rel:?} is outside the bag folder"
                )));
            }
            let full = dir.join(p);
            if !full.is_file() {
                return Err(fail(format!(
                    "metadata.yaml lists {rel}, which is not in the folder"
                )));
            }
            v.push(full);
        }
        if !v.is_empty() {
            return Ok(v);
        }
    }
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(io)?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "db3" || x == "mcap"))
        .collect();
    v.sort();
    if v.is_empty() {
        return Err(fail(
            "no metadata.yaml, .db3 or .mcap file: not a ROS 2 bag folder".into(),
        ));
    }
    Ok(v)
}

/// Read every storage file of a bag, handing each message of a `wanted` topic to `on`.
pub(crate) fn scan(
    path: &Path,
    wanted: &[&str],
    on: &mut OnMessage<'_>,
) -> Result<Vec<TopicInfo>, ReadError> {
    let mut all: Vec<TopicInfo> = Vec::new();
    for f in files(path)? {
        let topics = if f.extension().is_some_and(|x| x == "mcap") {
            super::mcap::scan(&f, wanted, on)?
        } else {
            scan_db3(&f, wanted, on)?
        };
        for t in topics {
            match all.iter_mut().find(|a| a.name == t.name) {
                Some(a) => a.count += t.count,
                None => all.push(t),
            }
        }
    }
    Ok(all)
}

fn scan_db3(
    path: &Path,
    wanted: &[&str],
    on: &mut OnMessage<'_>,
) -> Result<Vec<TopicInfo>, ReadError> {
    use rusqlite::{Connection, OpenFlags};
    let file = path.display().to_string();
    let len = std::fs::metadata(path)
        .map_err(|source| ReadError::Io {
            path: path.to_path_buf(),
            source,
        })?
        .len();
    let sql = |e: rusqlite::Error| ReadError::Format {
        file: file.clone(),
        reason: format!(
            "not a readable rosbag2 SQLite file ({len} bytes; truncated or damaged?): {e}"
        ),
    };
    // immutable=1: no -wal/-shm/journal beside the bag, no locks.
    let mut uri = String::from("file:");
    for b in path.to_string_lossy().bytes() {
        match b {
            b'%' | b'?' | b'#' => uri.push_str(&format!("%{b:02X}")),
            _ => uri.push(b as char),
        }
    }
    uri.push_str("?immutable=1");
    let db = Connection::open_with_flags(
        &uri,
        OpenFlags::SQLITE_OPEN_READ_ONLY
            | OpenFlags::SQLITE_OPEN_URI
            | OpenFlags::SQLITE_OPEN_NO_MUTEX,
    )
    .map_err(sql)?;
    let mut topics = Vec::new();
    let mut ids: HashMap<i64, (usize, Option<usize>)> = HashMap::new();
    {
        let mut st = db
            .prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id")
            .map_err(sql)?;
        let rows = st
            .query_map([], |r| {
                Ok((
                    r.get::<_, i64>(0)?,
                    r.get::<_, String>(1)?,
                    r.get::<_, String>(2)?,
                    r.get::<_, String>(3)?,
                ))
            })
            .map_err(sql)?;
        for row in rows {
            let (id, name, ty, ser) = row.map_err(sql)?;
            let encoding = match ser.as_str() {
                "cdr" => Some(Encoding::Cdr),
                "ros1" => Some(Encoding::Ros1),
                _ => None,
            };
            ids.insert(id, (topics.len(), wanted.iter().position(|w| *w == name)));
            topics.push(TopicInfo {
                name,
                msg_type: ty,
                encoding,
                count: 0,
            });
        }
    }
    {
        let mut st = db
            .prepare("SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id")
            .map_err(sql)?;
        let rows = st
            .query_map([], |r| Ok((r.get::<_, i64>(0)?, r.get::<_, i64>(1)?)))
            .map_err(sql)?;
        for row in rows {
            let (id, n) = row.map_err(sql)?;
            if let Some((i, _)) = ids.get(&id) {
                topics[*i].count = n.max(0) as u64;
            }
        }
    }
    for (&id, &(idx, want)) in &ids {
        let Some(want) = want else { continue };
        let mut st = db
            .prepare(
                "SELECT id, timestamp, data FROM messages WHERE topic_id = ?1 \
                 ORDER BY timestamp, id",
            )
            .map_err(sql)?;
        let mut rows = st.query([id]).map_err(sql)?;
        while let Some(r) = rows.next().map_err(sql)? {
            let row: i64 = r.get(0).map_err(sql)?;
            let ts: i64 = r.get(1).map_err(sql)?;
            let data = r.get_ref(2).map_err(sql)?;
            let data = data.as_blob().map_err(|_| ReadError::Format {
                file: file.clone(),
                reason: format!("message row {row}: its data is not a blob"),
            })?;
            let time_ns = u64::try_from(ts).map_err(|_| ReadError::Format {
                file: file.clone(),
                reason: format!("message row {row}: negative timestamp {ts}"),
            })?;
            on(
                &topics[idx],
                RawMessage {
                    want,
                    time_ns,
                    data,
                    at: format!("row {row}"),
                },
            )
            .map_err(|e| ReadError::Format {
                file: file.clone(),
                reason: e,
            })?;
        }
    }
    Ok(topics)
}
