//! Safe extraction of untrusted archives: `.tar`, `.tar.gz`/`.tgz`, `.zip`,
//! and zips inside the extracted tree (EuRoC ships `<room>.zip` holding
//! `<room>/<seq>/<seq>.zip`).
//!
//! Every archive is treated as hostile (the uv discipline):
//! - an entry with an absolute path, a `..` component or a drive prefix is
//!   refused — the whole archive fails, nothing is kept;
//! - every entry is reached by descending from a directory fd of the staging
//!   root one component at a time with `openat(O_NOFOLLOW | O_DIRECTORY)`:
//!   a component that is a link or a file (whatever an earlier member made
//!   it) refuses the entry, so nothing is ever written *through* a link, and
//!   no path is cached between entries (a later member cannot invalidate a
//!   check made for an earlier one);
//! - an entry may replace an earlier regular file, but never a folder or a
//!   link, and a link never replaces anything: what a link target resolves
//!   through cannot change after the link was checked;
//! - a symlink is created only when its target, resolved *physically* from
//!   the link's own folder — following the links the archive created before
//!   it, as the kernel will — stays inside the target; `..` after a component
//!   that does not exist yet (whose meaning a later member could choose) is
//!   refused; after extraction every link is resolved once more by the
//!   kernel (`canonicalize`) and must land inside;
//! - a hard link only to a regular file already extracted, reached without
//!   links; device nodes and fifos are refused; permissions from the archive
//!   are ignored (files 0644, no setuid);
//! - the bytes actually written (not the sizes the headers claim — a sparse or
//!   deflate bomb lies) are bounded by [`Limits`]: an absolute cap, and a
//!   ratio to the archive's size with a floor, as is usual for zip-bomb
//!   detection; the entry count is bounded too;
//! - extraction goes to a temporary directory beside the target which is
//!   renamed into place only on success, so a failed or interrupted
//!   extraction leaves no partial tree at the target.
//!
//! `members` restricts extraction to entries under the given path prefixes
//! (KITTI's 22 GB zip holds all sequences; a sequence needs one folder).
//!
//! Files: `tree` holds the checks every member passes, whatever the
//! format; `untar` and `unzip` read the two formats into it; `bounds`
//! and `error` are what both share. This file detects the format and runs
//! an extraction; the others never use it.

mod bounds;
mod error;
mod tree;
mod untar;
mod unzip;

use std::collections::HashSet;
use std::fs::File;
use std::io::{BufReader, Read, Seek};
use std::path::Path;

use nix::fcntl::OFlag;
use nix::sys::stat::Mode;

use bounds::budget;
pub use bounds::{Limits, Stats};
use error::io_err;
pub use error::ArchiveError;
pub use tree::clean_rel;
use tree::{clean_path, Extractor};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Tar,
    TarGz,
    Zip,
    /// Not an archive (e.g. ICL-NUIM's separate `*.gt.freiburg`): copied as one file.
    Plain,
}

/// The format of `f` (named `path`) from its first bytes, then its name; `f` is rewound.
fn detect(f: &mut File, path: &Path) -> Result<Format, ArchiveError> {
    let mut head = [0u8; 512];
    let mut n = 0;
    while n < head.len() {
        let k = f.read(&mut head[n..]).map_err(io_err(path))?;
        if k == 0 {
            break;
        }
        n += k;
    }
    f.rewind().map_err(io_err(path))?;
    if n >= 2 && head[0] == 0x1f && head[1] == 0x8b {
        return Ok(Format::TarGz);
    }
    if n >= 4 && &head[..2] == b"PK" && (head[2..4] == [3, 4] || head[2..4] == [5, 6]) {
        return Ok(Format::Zip);
    }
    if n >= 262 && &head[257..262] == b"ustar" {
        return Ok(Format::Tar);
    }
    let name = path.to_string_lossy().to_ascii_lowercase();
    if name.ends_with(".tar") {
        return Ok(Format::Tar);
    }
    if [".tgz", ".gz", ".zip", ".bz2", ".xz", ".7z", ".rar"]
        .iter()
        .any(|e| name.ends_with(e))
    {
        return Err(ArchiveError::UnknownFormat);
    }
    Ok(Format::Plain)
}

/// Extract `archive` into `dest` (which must not exist), keeping only entries
/// under `members` (all when empty), then unpack any `.zip` among them in place.
pub fn extract(
    archive: &Path,
    dest: &Path,
    members: &[String],
    limits: &Limits,
) -> Result<Stats, ArchiveError> {
    extract_with(archive, dest, members, limits, &ExtractOptions::default())
}

/// How a tree is laid out after extraction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExtractOptions {
    /// Unpack `.zip` files found in the tree (datasets: EuRoC) and drop them.
    pub nested_zips: bool,
    /// Keep the executable bit of files (as 0755; never setuid): source trees
    /// hold scripts. Off for datasets (files 0644).
    pub executable_bits: bool,
}

impl Default for ExtractOptions {
    fn default() -> Self {
        ExtractOptions {
            nested_zips: true,
            executable_bits: false,
        }
    }
}

impl ExtractOptions {
    /// A source tree: every entry as archived, nested archives kept as files.
    pub const SOURCE_TREE: ExtractOptions = ExtractOptions {
        nested_zips: false,
        executable_bits: true,
    };
}

/// [`extract`] with explicit [`ExtractOptions`].
pub fn extract_with(
    archive: &Path,
    dest: &Path,
    members: &[String],
    limits: &Limits,
    options: &ExtractOptions,
) -> Result<Stats, ArchiveError> {
    if dest.exists() {
        return Err(ArchiveError::Exists(dest.to_path_buf()));
    }
    let parent = match dest.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(parent).map_err(io_err(parent))?;
    let tmp = tempfile::Builder::new()
        .prefix(".extract-")
        .tempdir_in(parent)
        .map_err(io_err(parent))?;
    let root = tmp.path().to_path_buf();
    let root_fd = nix::fcntl::open(
        &root,
        OFlag::O_RDONLY | OFlag::O_DIRECTORY | OFlag::O_NOFOLLOW | OFlag::O_CLOEXEC,
        Mode::empty(),
    )
    .map_err(|e| io_err(&root)(e.into()))?;
    let mut file = File::open(archive).map_err(io_err(archive))?;
    let size = file.metadata().map_err(io_err(archive))?.len();
    let mut x = Extractor {
        root,
        root_fd,
        limits: *limits,
        budget: budget(limits, size),
        stats: Stats::default(),
        written: Vec::new(),
        executable_bits: options.executable_bits,
        files: HashSet::new(),
        links: Vec::new(),
    };
    extract_any(&mut x, &mut file, archive, Path::new(""), members)?;
    // Zip in zip: unpack each extracted .zip beside itself, then drop it.
    let mut i = 0;
    while options.nested_zips && i < x.written.len() {
        let rel = x.written[i].clone();
        i += 1;
        if rel
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.eq_ignore_ascii_case("zip"))
            != Some(true)
        {
            continue;
        }
        let abs = x.root.join(&rel);
        let mut inner = x.open_extracted(&rel)?;
        let inner_size = inner.metadata().map_err(io_err(&abs))?.len();
        x.budget = x
            .budget
            .max(x.stats.bytes + budget(limits, inner_size))
            .min(limits.max_total_bytes);
        let into = rel.parent().map(Path::to_path_buf).unwrap_or_default();
        extract_any(&mut x, &mut inner, &abs, &into, &[])?;
        drop(inner);
        x.remove_extracted(&rel)?;
    }
    x.recheck_links()?;
    let stats = x.stats;
    drop(x);
    let kept = tmp.keep();
    std::fs::rename(&kept, dest).map_err(|e| {
        let _ = std::fs::remove_dir_all(&kept);
        io_err(dest)(e)
    })?;
    Ok(stats)
}

/// Extract `file` (named `archive`), whatever its format, into `into` of the tree.
fn extract_any(
    x: &mut Extractor,
    file: &mut File,
    archive: &Path,
    into: &Path,
    members: &[String],
) -> Result<(), ArchiveError> {
    match detect(file, archive)? {
        Format::Tar => x.extract_tar(BufReader::with_capacity(1 << 20, file), into, members),
        Format::TarGz => {
            let gz = flate2::read::MultiGzDecoder::new(BufReader::with_capacity(1 << 20, file));
            x.extract_tar(gz, into, members)
        }
        Format::Zip => x.extract_zip(file, archive, into, members),
        Format::Plain => {
            let name = archive
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_else(|| "file".into());
            let Some(rel) = clean_path(&name)? else {
                return Ok(());
            };
            x.count_entry()?;
            x.write_file(&into.join(rel), &name, file, 0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn source_trees_keep_executable_bits_and_nested_archives() {
        use std::io::Write;
        use std::os::unix::fs::PermissionsExt;
        let mut zipped = Vec::new();
        {
            let mut z = zip::ZipWriter::new(std::io::Cursor::new(&mut zipped));
            z.start_file("inner.txt", zip::write::SimpleFileOptions::default())
                .unwrap();
            z.write_all(b"inner").unwrap();
            z.finish().unwrap();
        }
        let gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        let mut b = tar::Builder::new(gz);
        for (name, mode, bytes) in [
            ("top/build.sh", 0o4755, b"#!/bin/sh\n".to_vec()),
            ("top/data.zip", 0o644, zipped),
        ] {
            let mut h = tar::Header::new_gnu();
            h.set_mode(mode);
            h.set_size(bytes.len() as u64);
            b.append_data(&mut h, name, bytes.as_slice()).unwrap();
        }
        let d = tempfile::tempdir().unwrap();
        let a = d.path().join("src.tar.gz");
        std::fs::write(&a, b.into_inner().unwrap().finish().unwrap()).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o7777;
        let tree = d.path().join("tree");
        extract_with(
            &a,
            &tree,
            &[],
            &Limits::default(),
            &ExtractOptions::SOURCE_TREE,
        )
        .unwrap();
        assert_eq!(
            mode(&tree.join("top/build.sh")),
            0o755,
            "exec kept, setuid never"
        );
        assert!(
            tree.join("top/data.zip").is_file(),
            "a nested archive stays a file"
        );
        assert!(!tree.join("top/inner.txt").exists());
        let data = d.path().join("data");
        extract(&a, &data, &[], &Limits::default()).unwrap();
        assert_eq!(
            mode(&data.join("top/build.sh")) & 0o111,
            0,
            "datasets: no exec bits"
        );
        assert!(!data.join("top/data.zip").exists() && data.join("top/inner.txt").is_file());
    }
}
