//! Python wheels for images that install them (the built-in ORB-SLAM3 image).
//!
//! No registry is reachable from a build on these machines except PyPI on the
//! host, so the wheels a context pins in `context.yaml` are downloaded on the
//! host with `pip download` into a cache (`$EVALCTL_WHEEL_CACHE`, else
//! `<cache>/wheels` with evalctl's cache root, `crate::cache::cache_root`), checked
//! against their sha256, and copied into the build context. The target
//! interpreter and platform come from the pinned file name
//! (`name-version-cp311-cp311-manylinux_2_28_x86_64.whl` → `--python-version
//! 311 --abi cp311 --platform manylinux_2_28_x86_64`), so the host's own Python
//! version does not matter.

use std::path::{Path, PathBuf};
use std::process::Command;

use super::context::{ContextError, WheelPin};
use crate::fetch::hash::sha256_file;

/// The wheel cache folder.
pub fn cache_dir() -> PathBuf {
    if let Some(p) = std::env::var_os("EVALCTL_WHEEL_CACHE") {
        return PathBuf::from(p);
    }
    crate::cache::cache_root().join("wheels")
}

/// The tags of a wheel file name (PEP 427): `(python, abi, platforms)`.
pub fn wheel_tags(file: &str) -> Option<(String, String, Vec<String>)> {
    let stem = file.strip_suffix(".whl")?;
    let parts: Vec<&str> = stem.split('-').collect();
    // name-version[-build]-python-abi-platform
    if parts.len() < 5 {
        return None;
    }
    let n = parts.len();
    Some((
        parts[n - 3].to_string(),
        parts[n - 2].to_string(),
        parts[n - 1].split('.').map(str::to_string).collect(),
    ))
}

/// Make sure every pinned wheel is in `cache` with the right sha256,
/// downloading the missing ones with `python3 -m pip download`.
pub fn fetch(pins: &[WheelPin], cache: &Path) -> Result<(), ContextError> {
    std::fs::create_dir_all(cache).map_err(|source| ContextError::Io {
        path: cache.to_path_buf(),
        source,
    })?;
    for w in pins {
        let dest = cache.join(&w.file);
        if dest.is_file() && sha256_file(&dest).is_ok_and(|h| h.eq_ignore_ascii_case(&w.sha256)) {
            continue;
        }
        let bad = |message: String| ContextError::Wheel {
            file: w.file.clone(),
            message,
        };
        let (py, abi, plats) = wheel_tags(&w.file).ok_or_else(|| {
            bad("not a wheel file name (name-version-python-abi-platform.whl)".into())
        })?;
        let tmp = tempfile::Builder::new()
            .prefix(".download-")
            .tempdir_in(cache)
            .map_err(|e| {
                bad(format!(
                    "cannot create a temporary folder in {}: {e}",
                    cache.display()
                ))
            })?;
        let mut cmd =
            Command::new(std::env::var_os("EVALCTL_PYTHON").unwrap_or_else(|| "python3".into()));
        cmd.args([
            "-m",
            "pip",
            "download",
            "--no-deps",
            "--only-binary=:all:",
            "--dest",
        ])
        .arg(tmp.path());
        if let Some(v) = py.strip_prefix("cp") {
            cmd.args([
                "--implementation",
                "cp",
                "--python-version",
                v,
                "--abi",
                &abi,
            ]);
        }
        for p in &plats {
            if p != "any" {
                cmd.args(["--platform", p]);
            }
        }
        cmd.arg(&w.requirement);
        let out = cmd
            .output()
            .map_err(|e| bad(format!("cannot run pip ({e}); install python3 with pip")))?;
        if !out.status.success() {
            return Err(bad(format!(
                "`pip download {}` failed ({}): {}",
                w.requirement,
                out.status,
                String::from_utf8_lossy(&out.stderr).trim()
            )));
        }
        let got = tmp.path().join(&w.file);
        if !got.is_file() {
            let names: Vec<String> = std::fs::read_dir(tmp.path())
                .map(|rd| {
                    rd.filter_map(|e| e.ok())
                        .map(|e| e.file_name().to_string_lossy().into_owned())
                        .collect()
                })
                .unwrap_or_default();
            return Err(bad(format!(
                "pip downloaded {names:?}, not the pinned file; update context.yaml"
            )));
        }
        let sha = sha256_file(&got).map_err(|e| bad(e.to_string()))?;
        if !sha.eq_ignore_ascii_case(&w.sha256) {
            return Err(bad(format!(
                "downloaded file has sha256 {sha}, context.yaml pins {}; refusing it",
                w.sha256
            )));
        }
        std::fs::rename(&got, &dest).map_err(|source| ContextError::Io {
            path: dest.clone(),
            source,
        })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_wheel_tags() {
        let (py, abi, plats) =
            wheel_tags("numpy-2.4.6-cp311-cp311-manylinux_2_27_x86_64.manylinux_2_28_x86_64.whl")
                .expect("tags");
        assert_eq!((py.as_str(), abi.as_str()), ("cp311", "cp311"));
        assert_eq!(plats, ["manylinux_2_27_x86_64", "manylinux_2_28_x86_64"]);
        let (py, abi, plats) = wheel_tags("six-1.16.0-py2.py3-none-any.whl").expect("tags");
        assert_eq!(
            (py.as_str(), abi.as_str(), plats[0].as_str()),
            ("py2.py3", "none", "any")
        );
        assert!(wheel_tags("foo.tar.gz").is_none());
        assert!(wheel_tags("a-1.whl").is_none());
    }

    #[test]
    fn cached_wheel_with_right_hash_needs_no_pip() {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("a-1-py3-none-any.whl"), b"abc").unwrap();
        let pin = WheelPin {
            file: "a-1-py3-none-any.whl".into(),
            // A requirement pip could never satisfy: proves no download happened.
            requirement: "evalctl-no-such-package==0".into(),
            sha256: crate::fetch::hash::sha256_hex(b"abc"),
        };
        fetch(&[pin], d.path()).expect("cached");
    }
}
