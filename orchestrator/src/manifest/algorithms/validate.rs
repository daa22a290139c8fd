//! The cross-field rules of `algorithms.yaml` serde cannot express (an
//! executor listed without its invocation, a ladder that does not end in
//! SIGKILL, a bad glob, one vocabulary asset, the `images:` rules); errors
//! name the algorithm, or `file:line:column` of an image source.

use std::collections::BTreeMap;

use super::{glob_set, AlgorithmsManifest, Asset, AssetKind, Engine, Source};
use crate::manifest::ManifestError;

impl AlgorithmsManifest {
    /// Cross-field rules serde cannot express.
    pub fn validate(&self, label: &str) -> Result<(), ManifestError> {
        let bad = |name: &str, message: String| ManifestError::Invalid {
            path: label.to_string(),
            message: format!("algorithm {name:?}: {message}"),
        };
        for (group, members) in &self.groups {
            let bad = |message: String| ManifestError::Invalid {
                path: label.to_string(),
                message: format!("groups.{group}: {message}"),
            };
            if self.algorithms.contains_key(group) {
                return Err(bad("is also an algorithm's name; rename one".into()));
            }
            if members.is_empty() {
                return Err(bad("has no member".into()));
            }
            if let Some(m) = members.iter().find(|m| !self.algorithms.contains_key(*m)) {
                return Err(bad(format!(
                    "member {m:?} is not an algorithm of this manifest"
                )));
            }
        }
        for (name, a) in &self.algorithms {
            if name.is_empty()
                || !name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.')
                || name.starts_with('.')
            {
                return Err(bad(
                    name,
                    "names may use letters, digits, '_', '-', '.' only (they become folder names)"
                        .into(),
                ));
            }
            if a.executors.is_empty() {
                return Err(bad(
                    name,
                    "`executors` is empty; list local and/or docker".into(),
                ));
            }
            if a.supports(Engine::Local) {
                match &a.local {
                    None => {
                        return Err(bad(
                            name,
                            "executors lists `local` but there is no `local: { command: [...] }`"
                                .into(),
                        ))
                    }
                    Some(l) if l.command.is_empty() || l.command[0].is_empty() => {
                        return Err(bad(name, "`local.command` is empty".into()))
                    }
                    _ => {}
                }
            }
            if a.supports(Engine::Docker) && a.docker.is_none() {
                return Err(bad(
                    name,
                    "executors lists `docker` but there is no `docker: { image: ... }`".into(),
                ));
            }
            a.ladder.validate().map_err(|m| bad(name, m))?;
            if !(a.timeout.factor.is_finite()
                && a.timeout.factor >= 0.0
                && a.timeout.constant.is_finite()
                && a.timeout.constant > 0.0)
            {
                return Err(bad(
                    name,
                    "`timeout` needs factor ≥ 0 and constant > 0 (seconds)".into(),
                ));
            }
            if let Some(w) = a.watchdog {
                if !(w.idle.is_finite() && w.idle > 0.0) {
                    return Err(bad(name, "`watchdog.idle` must be > 0 seconds".into()));
                }
            }
            if let Some(c) = a.limits.cpus {
                if !(c.is_finite() && c > 0.0) {
                    return Err(bad(name, "`limits.cpus` must be > 0".into()));
                }
            }
            glob_set(&a.sequences.include).map_err(|m| bad(name, m))?;
            glob_set(&a.sequences.exclude).map_err(|m| bad(name, m))?;
            for (role, asset) in &a.assets {
                asset
                    .validate()
                    .map_err(|m| bad(name, format!("asset {role:?}: {m}")))?;
            }
            if a.assets
                .values()
                .filter(|x| x.kind == AssetKind::OrbVocabulary)
                .count()
                > 1
            {
                return Err(bad(
                    name,
                    "more than one `orb_vocabulary` asset (the runner reads one)".into(),
                ));
            }
        }
        self.validate_images(label)?;
        // One download file, one definition: assets share the download cache
        // and the lock by file name, so two different definitions under one
        // name would fight over both.
        let mut seen: BTreeMap<String, (&str, &Asset)> = BTreeMap::new();
        for (name, a) in &self.algorithms {
            for (role, asset) in &a.assets {
                let key = asset.pin_key();
                match seen.get(&key) {
                    Some((other, first)) if *first != asset => {
                        return Err(bad(
                            name,
                            format!(
                                "asset {role:?} downloads {key} like algorithm {other:?} \
                                 but is defined differently; make the two definitions \
                                 identical or give one a `file_name`"
                            ),
                        ));
                    }
                    Some(_) => {}
                    None => {
                        seen.insert(key, (name.as_str(), asset));
                    }
                }
            }
        }
        Ok(())
    }

    /// The `images:` rules: context names, each source valid, names and
    /// `into` paths unique in an image (no `into` inside another), and one
    /// definition per cached file name across images (they share the cache
    /// and the lock). Errors name `file:line:column` of the source entry.
    fn validate_images(&self, label: &str) -> Result<(), ManifestError> {
        let at = |loc: &serde_saphyr::Location, what: String| {
            let path = if loc.line() > 0 {
                format!("{label}:{}:{}", loc.line(), loc.column())
            } else {
                label.to_string()
            };
            ManifestError::Invalid {
                path,
                message: what,
            }
        };
        let mut files: BTreeMap<String, (String, &Source)> = BTreeMap::new();
        for (image, spec) in &self.images {
            if image.is_empty()
                || image.starts_with('.')
                || image == "fragments"
                || !image
                    .chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "_-.".contains(c))
            {
                return Err(ManifestError::Invalid {
                    path: label.to_string(),
                    message: format!(
                        "images.{image}: image names are folders under dockerfiles/ \
                         (lower-case letters, digits, '_', '-', '.')"
                    ),
                });
            }
            let mut names: Vec<&str> = Vec::new();
            let mut intos: Vec<&str> = Vec::new();
            for (i, sp) in spec.sources.iter().enumerate() {
                let s = &sp.value;
                let loc = &sp.referenced;
                let here = format!("images.{image}.sources[{i}] ({})", s.name);
                s.validate().map_err(|m| at(loc, format!("{here}: {m}")))?;
                if names.contains(&s.name.as_str()) {
                    return Err(at(
                        loc,
                        format!("{here}: another source of image {image:?} has this name"),
                    ));
                }
                names.push(&s.name);
                let nested = |a: &str, b: &str| a == b || a.starts_with(&format!("{b}/"));
                if let Some(o) = intos
                    .iter()
                    .find(|o| nested(&s.into, o) || nested(o, &s.into))
                {
                    return Err(at(
                        loc,
                        format!(
                            "{here}: into {:?} overlaps {o:?} of another source of image {image:?}",
                            s.into
                        ),
                    ));
                }
                intos.push(&s.into);
                let f = s.file_name();
                match files.get(&f) {
                    Some((other, first))
                        if (&first.commit, &first.sha256, first.size)
                            != (&s.commit, &s.sha256, s.size) =>
                    {
                        return Err(at(
                            loc,
                            format!(
                                "{here}: file name {f:?} is also used by {other} with another \
                                 commit, sha256 or size; they share the cache and \
                                 algorithms.lock: give one a different `file_name`"
                            ),
                        ));
                    }
                    Some(_) => {}
                    None => {
                        files.insert(f, (here.clone(), s));
                    }
                }
            }
        }
        Ok(())
    }
}
