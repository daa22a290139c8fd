//! `images:` of `algorithms.yaml`: what a build context needs besides its own
//! files — the pinned upstream source archives ([`Source`]) and the rules one
//! source must follow.

use serde::{Deserialize, Serialize};

/// `images.<name>:` — what the build context `dockerfiles/<name>/` needs
/// besides its own files.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImageSpec {
    /// Upstream source archives, fetched on the host (the datasets'
    /// downloader: mirrors, resume, sha256 or trust on first use in
    /// `algorithms.lock` under `sources/<file name>`), extracted safely and put
    /// into the build context at their `into` path.
    #[serde(default)]
    pub sources: Vec<serde_saphyr::Spanned<Source>>,
}

/// One upstream source archive of an image (`images.<name>.sources[i]`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Source {
    /// Unique within the image; the default file name's stem.
    pub name: String,
    /// Mirrors in order (the GitHub archive of the commit first).
    pub urls: Vec<String>,
    /// The pinned upstream commit (40 hex digits).
    pub commit: String,
    /// sha256 of the archive; absent: trust on first use (`algorithms.lock`,
    /// key `sources/<file name>`, recorded only after a safe extraction).
    #[serde(default)]
    pub sha256: Option<String>,
    /// Size of the archive in bytes, when known.
    #[serde(default)]
    pub size: Option<u64>,
    /// The archive's top folder, whose contents go to `into` (absent: the
    /// archive's root is the tree).
    #[serde(default)]
    pub strip: Option<String>,
    /// Where the tree goes inside the build context: `src/<...>`.
    pub into: String,
    /// Cache and mirror file name (default `<name>-<commit>.tar.gz`).
    #[serde(default)]
    pub file_name: Option<String>,
}

impl Source {
    /// The file the cache and a mirror hold: `file_name`, else `<name>-<commit>.tar.gz`.
    pub fn file_name(&self) -> String {
        self.file_name
            .clone()
            .unwrap_or_else(|| format!("{}-{}.tar.gz", self.name, self.commit))
    }

    /// The download as the fetcher sees it.
    pub fn download(&self) -> crate::manifest::datasets::Download {
        crate::manifest::datasets::Download {
            urls: self.urls.clone(),
            sha256: self.sha256.as_ref().map(|s| s.to_ascii_lowercase()),
            size: self.size,
            file_name: Some(self.file_name()),
            extracted_size: None,
        }
    }

    /// Its key in `algorithms.lock`: `sources/<file name>`.
    pub fn pin_key(&self) -> String {
        format!("sources/{}", self.file_name())
    }

    /// The rules one source must follow; the message names the field.
    pub(super) fn validate(&self) -> Result<(), String> {
        let plain = |s: &str| {
            !s.is_empty()
                && !s.starts_with('.')
                && s.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "._-".contains(c))
        };
        if !plain(&self.name) {
            return Err(format!(
                "name {:?} may use letters, digits, '_', '-', '.' only (it names the cached file)",
                self.name
            ));
        }
        if self.urls.is_empty() {
            return Err("`urls` is empty; list at least one mirror".into());
        }
        for u in &self.urls {
            if !(u.starts_with("https://") || u.starts_with("http://")) {
                return Err(format!("url {u:?} must start with https:// or http://"));
            }
        }
        if !(self.commit.len() == 40 && self.commit.chars().all(|c| c.is_ascii_hexdigit())) {
            return Err(format!(
                "commit {:?} must be the full 40-hex-digit commit id",
                self.commit
            ));
        }
        crate::manifest::datasets::check_sha(self.sha256.as_deref())?;
        if let Some(f) = &self.file_name {
            if !plain(f) {
                return Err(format!(
                    "file_name {f:?} must be one plain file name (letters, digits, '_', '-', '.')"
                ));
            }
        }
        if let Some(s) = &self.strip {
            if crate::archive::clean_rel(s).is_none_or(|p| p.components().count() != 1) {
                return Err(format!(
                    "strip {s:?} must be the archive's top folder (one path component)"
                ));
            }
        }
        let into_ok = !self.into.starts_with('/')
            && self
                .into
                .split('/')
                .all(|c| !c.is_empty() && c != "." && c != "..")
            && self.into.split('/').count() >= 2
            && self.into.starts_with("src/");
        if !into_ok {
            return Err(format!(
                "into {:?} must be a path under src/ (e.g. src/{}) without `..`",
                self.into, self.name
            ));
        }
        Ok(())
    }
}
