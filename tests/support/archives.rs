//! Archives built on the fly, in the formats the datasets' servers use: tar,
//! tar.gz and zip. The adapters' tests pack plain files (a name and its bytes);
//! the extractor's hostile cases also pack folders, symbolic and hard links,
//! and tar headers no well-behaved writer makes. So there are three kinds of
//! builders, named after what they pack; the first two share how one file is
//! written.

use std::io::Write;

/// One archive member, links included.
#[derive(Clone, Debug)]
pub enum Member {
    Dir(String),
    File(String, Vec<u8>),
    Sym(String, String),
    Hard(String, String),
}

/// A folder member.
pub fn dir(n: &str) -> Member {
    Member::Dir(n.to_string())
}

/// A file member holding the text `b`.
pub fn file(n: &str, b: &str) -> Member {
    Member::File(n.to_string(), b.as_bytes().to_vec())
}

/// A symbolic link `n` → `t`.
pub fn sym(n: &str, t: &str) -> Member {
    Member::Sym(n.to_string(), t.to_string())
}

/// A hard link `n` → `t`.
pub fn hard(n: &str, t: &str) -> Member {
    Member::Hard(n.to_string(), t.to_string())
}

/// A regular file, mode 0644, as the datasets' archives hold them.
fn append_file<W: Write>(b: &mut tar::Builder<W>, name: &str, data: &[u8]) {
    let mut h = tar::Header::new_gnu();
    h.set_mode(0o644);
    h.set_entry_type(tar::EntryType::Regular);
    h.set_size(data.len() as u64);
    b.append_data(&mut h, name, data).expect("tar file");
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    gz.write_all(bytes).expect("gz");
    gz.finish().expect("gz")
}

/// A tar built with the tar crate's writer (link names may hold `..` and be long).
pub fn tar_of(members: &[Member]) -> Vec<u8> {
    let mut b = tar::Builder::new(Vec::new());
    for m in members {
        let mut h = tar::Header::new_gnu();
        h.set_mode(0o644);
        match m {
            Member::Dir(n) => {
                h.set_entry_type(tar::EntryType::Directory);
                h.set_mode(0o755);
                h.set_size(0);
                b.append_data(&mut h, n, &[][..]).expect("tar dir");
            }
            Member::File(n, data) => append_file(&mut b, n, data),
            Member::Sym(n, t) => {
                h.set_entry_type(tar::EntryType::Symlink);
                h.set_size(0);
                b.append_link(&mut h, n, t).expect("tar symlink");
            }
            Member::Hard(n, t) => {
                h.set_entry_type(tar::EntryType::Link);
                h.set_size(0);
                b.append_link(&mut h, n, t).expect("tar hard link");
            }
        }
    }
    b.into_inner().expect("tar")
}

/// [`tar_of`], gzipped.
pub fn tar_gz_of(members: &[Member]) -> Vec<u8> {
    gzip(&tar_of(members))
}

/// A zip, deflated (zips have no hard links: those members are left out).
pub fn zip_of(members: &[Member]) -> Vec<u8> {
    let mut z = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opt = zip::write::SimpleFileOptions::default();
    for m in members {
        match m {
            Member::Dir(n) => z.add_directory(n.as_str(), opt).expect("zip dir"),
            Member::File(n, data) => add_zip_file(&mut z, n, data, opt),
            Member::Sym(n, t) => z
                .add_symlink(n.as_str(), t.as_str(), opt)
                .expect("zip symlink"),
            Member::Hard(..) => {}
        }
    }
    z.finish().expect("zip").into_inner()
}

/// A tar of plain files (name, bytes).
pub fn tar_of_files(files: &[(String, Vec<u8>)]) -> Vec<u8> {
    let mut b = tar::Builder::new(Vec::new());
    for (name, data) in files {
        append_file(&mut b, name, data);
    }
    b.into_inner().expect("tar")
}

/// [`tar_of_files`], gzipped.
pub fn tar_gz_of_files(files: &[(String, Vec<u8>)]) -> Vec<u8> {
    gzip(&tar_of_files(files))
}

/// A zip of plain files (name, bytes), deflated as the datasets' zips are.
pub fn zip_of_files(files: &[(String, Vec<u8>)]) -> Vec<u8> {
    zip_files(files, zip::CompressionMethod::Deflated)
}

/// A zip of plain files (name, bytes), stored without compression as some
/// datasets' inner zips are.
pub fn stored_zip_of_files(files: &[(String, Vec<u8>)]) -> Vec<u8> {
    zip_files(files, zip::CompressionMethod::Stored)
}

fn zip_files(files: &[(String, Vec<u8>)], method: zip::CompressionMethod) -> Vec<u8> {
    let mut z = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opt = zip::write::SimpleFileOptions::default().compression_method(method);
    for (name, data) in files {
        add_zip_file(&mut z, name, data, opt);
    }
    z.finish().expect("zip").into_inner()
}

type ZipBuffer = zip::ZipWriter<std::io::Cursor<Vec<u8>>>;

fn add_zip_file(z: &mut ZipBuffer, name: &str, data: &[u8], opt: zip::write::SimpleFileOptions) {
    z.start_file(name, opt).expect("zip file");
    z.write_all(data).expect("zip data");
}

/// A raw tar header with any name/type, bypassing the tar crate's path checks.
pub fn raw_header(name: &str, kind: u8, size: u64, link: &str) -> [u8; 512] {
    let mut h = tar::Header::new_gnu();
    {
        let b = h.as_mut_bytes();
        b[..name.len()].copy_from_slice(name.as_bytes());
        b[157..157 + link.len()].copy_from_slice(link.as_bytes());
    }
    h.set_mode(0o644);
    h.set_size(size);
    h.set_entry_type(tar::EntryType::new(kind));
    h.set_cksum();
    *h.as_bytes()
}

/// A tar of raw headers, each followed by its data padded to 512 bytes,
/// and the two zero blocks that end an archive.
pub fn tar_of_raw_headers(entries: &[([u8; 512], Vec<u8>)]) -> Vec<u8> {
    let mut out = Vec::new();
    for (h, data) in entries {
        out.extend_from_slice(h);
        out.extend_from_slice(data);
        out.resize(out.len().div_ceil(512) * 512, 0);
    }
    out.extend_from_slice(&[0u8; 1024]);
    out
}
