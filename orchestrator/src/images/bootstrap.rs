//! `evalctl images bootstrap`: a base image for machines with no registry.
//!
//! `debootstrap --variant=minbase --include=python3 bookworm ROOT MIRROR`
//! builds a Debian root filesystem from the apt mirror the host already uses
//! (the only package source reachable here); `tar -C ROOT -c .` streams it to
//! the engine's image-create endpoint with `fromSrc=-` — the API behind
//! `docker import`. python3 is included because runners are Python. The result
//! (~160 MB, ~45 s) is `evalctl/base:bookworm`, which every Dockerfile evalctl
//! builds here starts `FROM`; `.ci/setup.d/20-docker.sh` does the same steps
//! in shell before evalctl is compiled.
//!
//! Both programs are spawned with argument vectors (no shell); the mirror and
//! suite are checked to be plain URL/word strings first.

use std::path::Path;
use std::process::Stdio;

use bollard::query_parameters::CreateImageOptions;
use futures_util::StreamExt;
use tokio::io::AsyncReadExt;

use super::engine::Images;
use super::image::{ImageError, BASE_IMAGE};

/// What to bootstrap.
#[derive(Debug, Clone)]
pub struct BootstrapOptions {
    /// Image reference to create, `repo:tag`.
    pub image: String,
    pub suite: String,
    /// Debian mirror; `None` = the one apt is configured with.
    pub mirror: Option<String>,
    /// Extra packages (`--include`).
    pub include: Vec<String>,
    /// Re-create even when the image exists.
    pub force: bool,
}

impl Default for BootstrapOptions {
    fn default() -> Self {
        BootstrapOptions {
            image: BASE_IMAGE.to_string(),
            suite: "bookworm".into(),
            mirror: None,
            include: vec!["python3".into()],
            force: false,
        }
    }
}

/// The Debian mirror apt uses: the first `URIs:` of a deb822 `.sources` file
/// ending in `/debian`, else the first `deb` line of `sources.list`, else
/// `http://deb.debian.org/debian`.
pub fn apt_mirror(etc_apt: &Path) -> String {
    let mut sources: Vec<_> = std::fs::read_dir(etc_apt.join("sources.list.d"))
        .map(|rd| rd.filter_map(|e| e.ok()).map(|e| e.path()).collect())
        .unwrap_or_default();
    sources.sort();
    for p in sources
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "sources"))
    {
        let Ok(text) = std::fs::read_to_string(p) else {
            continue;
        };
        for line in text.lines() {
            if let Some(rest) = line.trim().strip_prefix("URIs:") {
                for uri in rest.split_whitespace() {
                    if uri.trim_end_matches('/').ends_with("/debian") {
                        return uri.trim_end_matches('/').to_string();
                    }
                }
            }
        }
    }
    if let Ok(text) = std::fs::read_to_string(etc_apt.join("sources.list")) {
        for line in text.lines() {
            let mut words = line.split_whitespace().filter(|w| !w.starts_with('['));
            if words.next() == Some("deb") {
                if let Some(uri) = words.next() {
                    if uri.trim_end_matches('/').ends_with("/debian") {
                        return uri.trim_end_matches('/').to_string();
                    }
                }
            }
        }
    }
    "http://deb.debian.org/debian".to_string()
}

fn plain(s: &str, what: &str) -> Result<(), ImageError> {
    let ok = !s.is_empty()
        && !s.starts_with('-')
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/:._-+~@".contains(c));
    if ok {
        Ok(())
    } else {
        Err(ImageError::Bootstrap(format!(
            "{what} {s:?} has unexpected characters"
        )))
    }
}

/// Create the base image; returns its ID. Needs root (debootstrap chroots).
pub async fn bootstrap(images: &Images, opts: &BootstrapOptions) -> Result<String, ImageError> {
    if !opts.force {
        if let Some(id) = images.image_id(&opts.image).await? {
            return Ok(id);
        }
    }
    let (repo, tag) = opts
        .image
        .rsplit_once(':')
        .filter(|(r, t)| !r.is_empty() && !t.is_empty() && !t.contains('/'))
        .ok_or_else(|| ImageError::Bootstrap(format!("image {:?} must be repo:tag", opts.image)))?;
    let mirror = opts
        .mirror
        .clone()
        .unwrap_or_else(|| apt_mirror(Path::new("/etc/apt")));
    plain(&mirror, "mirror")?;
    plain(&opts.suite, "suite")?;
    for p in &opts.include {
        plain(p, "package")?;
    }
    let root = tempfile::Builder::new()
        .prefix("evalctl-rootfs-")
        .tempdir()
        .map_err(|e| ImageError::Bootstrap(format!("cannot create a temporary folder: {e}")))?;
    let mut cmd = tokio::process::Command::new("debootstrap");
    cmd.arg("--variant=minbase");
    if !opts.include.is_empty() {
        cmd.arg(format!("--include={}", opts.include.join(",")));
    }
    cmd.arg(&opts.suite).arg(root.path()).arg(&mirror);
    let out = cmd.output().await.map_err(|e| {
        ImageError::Bootstrap(format!(
            "cannot run debootstrap ({e}); apt-get install debootstrap"
        ))
    })?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = err.lines().rev().take(10).collect();
        return Err(ImageError::Bootstrap(format!(
            "debootstrap {} {} failed ({}; it needs root):\n{}",
            opts.suite,
            mirror,
            out.status,
            tail.into_iter().rev().collect::<Vec<_>>().join("\n")
        )));
    }
    // Package caches are not part of a base image.
    for sub in ["var/cache/apt/archives", "var/lib/apt/lists"] {
        if let Ok(rd) = std::fs::read_dir(root.path().join(sub)) {
            for e in rd.flatten() {
                if e.path().is_file() {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
    }
    let mut child = tokio::process::Command::new("tar")
        .arg("-C")
        .arg(root.path())
        .args(["--numeric-owner", "-c", "."])
        .stdout(Stdio::piped())
        .spawn()
        .map_err(|e| ImageError::Bootstrap(format!("cannot run tar: {e}")))?;
    let stdout = child
        .stdout
        .take()
        .ok_or_else(|| ImageError::Bootstrap("tar has no stdout".into()))?;
    let body = futures_util::stream::unfold(stdout, |mut out| async move {
        let mut buf = vec![0u8; 1 << 20];
        match out.read(&mut buf).await {
            Ok(0) => None,
            Ok(n) => {
                buf.truncate(n);
                Some((Ok(buf.into()), out))
            }
            Err(e) => Some((Err(e), out)),
        }
    });
    let create = CreateImageOptions {
        from_src: Some("-".into()),
        repo: Some(repo.to_string()),
        tag: Some(tag.to_string()),
        message: Some(format!(
            "evalctl images bootstrap: debootstrap minbase {}",
            opts.suite
        )),
        changes: vec!["ENV LANG=C.UTF-8".into(), "CMD [\"/bin/bash\"]".into()],
        ..Default::default()
    };
    let mut stream =
        images
            .docker
            .create_image(Some(create), Some(bollard::body_try_stream(body)), None);
    while let Some(item) = stream.next().await {
        item?;
    }
    let status = child
        .wait()
        .await
        .map_err(|e| ImageError::Bootstrap(format!("tar: {e}")))?;
    if !status.success() {
        return Err(ImageError::Bootstrap(format!(
            "tar of the root filesystem failed ({status})"
        )));
    }
    images
        .image_id(&opts.image)
        .await?
        .ok_or_else(|| ImageError::Bootstrap(format!("the engine did not create {}", opts.image)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_apt_mirror() {
        let d = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(d.path().join("sources.list.d")).unwrap();
        assert_eq!(apt_mirror(d.path()), "http://deb.debian.org/debian");
        std::fs::write(
            d.path().join("sources.list"),
            "# c\ndeb [arch=amd64] http://mirror.example/debian/ bookworm main\n",
        )
        .unwrap();
        assert_eq!(apt_mirror(d.path()), "http://mirror.example/debian");
        std::fs::write(
            d.path().join("sources.list.d/debian.sources"),
            "Types: deb\nURIs: http://other.example/debian\nSuites: bookworm\n\nURIs: http://other.example/debian-security\n",
        )
        .unwrap();
        assert_eq!(apt_mirror(d.path()), "http://other.example/debian");
    }

    #[test]
    fn refuses_odd_arguments() {
        assert!(plain("http://deb.debian.org/debian", "m").is_ok());
        assert!(plain("--foo", "m").is_err());
        assert!(plain("a b", "m").is_err());
        assert!(plain("a;b", "m").is_err());
    }
}
