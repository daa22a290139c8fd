//! The engine half of the images stage (feature `docker`): connecting to dockerd,
//! building images through the Engine API (bollard) and listing them.

use std::collections::{BTreeMap, HashMap};
use std::io::Write;
use std::path::{Path, PathBuf};

use bollard::query_parameters::{BuildImageOptionsBuilder, ListImagesOptionsBuilder};
use bollard::Docker;
use futures_util::StreamExt;

use super::context::BuildContext;
use super::image::{
    BuildOutcome, ImageError, ImageRow, LABEL_HASH, LABEL_IMAGE, LABEL_SOURCES, LABEL_VOCABULARY,
};
use super::{sources, wheels};
use crate::manifest::algorithms::Source;

/// Connect to the engine named by `DOCKER_HOST` (default: the local socket)
/// and negotiate the API version (bollard 0.21 asks for 1.53 by default, which
/// engine 20.10 refuses).
pub async fn connect() -> Result<Docker, ImageError> {
    let d = Docker::connect_with_defaults().map_err(|e| ImageError::Connect(e.to_string()))?;
    d.negotiate_version()
        .await
        .map_err(|e| ImageError::Connect(e.to_string()))
}

/// The images stage of one repository.
pub struct Images {
    pub docker: Docker,
    /// Repository root (holds `dockerfiles/` and `runners/`).
    pub repo: PathBuf,
    /// Where build logs go.
    pub log_dir: PathBuf,
    /// Where pinned wheels are cached.
    pub wheel_cache: PathBuf,
    /// Where upstream source archives are cached ([`sources::cache_dir`]).
    pub source_cache: PathBuf,
    /// How sources are fetched; its lock is `algorithms.lock` beside the manifest.
    pub fetch: crate::fetch::asset::FetchSettings,
}

impl Images {
    /// Connect to the engine; logs under `log_dir`, wheels in the default cache.
    pub async fn open(repo: &Path, log_dir: &Path) -> Result<Images, ImageError> {
        Ok(Images::with(connect().await?, repo, log_dir))
    }

    /// The images stage of the repository at `repo` (the manifest's folder)
    /// on engine `docker`: wheels and sources in the default caches, sources
    /// locked in `<repo>/algorithms.lock`.
    pub fn with(docker: Docker, repo: &Path, log_dir: &Path) -> Images {
        Images {
            docker,
            repo: repo.to_path_buf(),
            log_dir: log_dir.to_path_buf(),
            wheel_cache: wheels::cache_dir(),
            source_cache: sources::cache_dir(),
            fetch: crate::fetch::asset::FetchSettings::new(
                crate::manifest::algorithms::lock_path_for(repo),
            ),
        }
    }

    /// The tag image `name` would have now (no engine call, no download);
    /// `None` when a source's digest is not known yet (before its first
    /// download, trust on first use).
    pub fn tag_of(
        &self,
        name: &str,
        build_args: &BTreeMap<String, String>,
        sources: &[Source],
    ) -> Result<Option<String>, ImageError> {
        let lock = crate::fetch::Pins::load(&self.fetch.lock_path)
            .map_err(|e| ImageError::Source(format!("{e:#}")))?;
        let Some(pins) = sources
            .iter()
            .map(|s| sources::pin(s, &lock))
            .collect::<Option<Vec<_>>>()
        else {
            return Ok(None);
        };
        Ok(Some(
            BuildContext::assemble_with(&self.repo, name, build_args, &pins)?.tag(),
        ))
    }

    /// Fetch `source` of image `image` (see [`sources::fetch`]).
    fn fetch_source(
        &self,
        image: &str,
        source: &Source,
        progress: Option<&indicatif::ProgressBar>,
    ) -> Result<sources::SourceTree, ImageError> {
        if let Some(p) = progress {
            p.set_message(format!("{image}: fetching source {}", source.file_name()));
        }
        std::fs::create_dir_all(&self.source_cache).map_err(|e| ImageError::Io {
            path: self.source_cache.clone(),
            source: e,
        })?;
        let (cache, settings) = (self.source_cache.clone(), self.fetch.clone());
        let (image, source) = (image.to_string(), source.clone());
        // The downloader blocks on its own runtime: off this one's workers.
        let r = std::thread::scope(|s| {
            s.spawn(|| sources::fetch(&image, &source, &cache, &settings))
                .join()
                .unwrap_or_else(|_| Err(anyhow::anyhow!("the source fetch thread panicked")))
        });
        r.map_err(|e| match e.downcast::<crate::signals::Interrupted>() {
            Ok(i) => ImageError::Source(i.0),
            Err(e) => ImageError::Source(format!("{e:#}")),
        })
    }

    /// The image ID of `reference`, or `None` when the engine has no such image.
    pub async fn image_id(&self, reference: &str) -> Result<Option<String>, ImageError> {
        match self.docker.inspect_image(reference).await {
            Ok(i) => Ok(Some(i.id.unwrap_or_default())),
            Err(bollard::errors::Error::DockerResponseServerError {
                status_code: 404, ..
            }) => Ok(None),
            Err(e) => Err(e.into()),
        }
    }

    /// Build image `name` with its upstream `sources` unless its content tag
    /// exists already. A source whose digest is not known yet is fetched
    /// first (its digest enters the tag); the others only when a build runs.
    pub async fn ensure(
        &self,
        name: &str,
        build_args: &BTreeMap<String, String>,
        sources: &[Source],
        progress: Option<&indicatif::ProgressBar>,
    ) -> Result<BuildOutcome, ImageError> {
        let lock = crate::fetch::Pins::load(&self.fetch.lock_path)
            .map_err(|e| ImageError::Source(format!("{e:#}")))?;
        let mut trees: BTreeMap<String, sources::SourceTree> = BTreeMap::new();
        let mut pins = Vec::new();
        for s in sources {
            match sources::pin(s, &lock) {
                Some(p) => pins.push(p),
                None => {
                    let t = self.fetch_source(name, s, progress)?;
                    pins.push(t.pin.clone());
                    trees.insert(s.name.clone(), t);
                }
            }
        }
        let ctx = BuildContext::assemble_with(&self.repo, name, build_args, &pins)?;
        let tag = ctx.tag();
        if let Some(id) = self.image_id(&tag).await? {
            return Ok(BuildOutcome::Cached { tag, id });
        }
        for s in sources {
            if !trees.contains_key(&s.name) {
                let t = self.fetch_source(name, s, progress)?;
                trees.insert(s.name.clone(), t);
            }
        }
        let roots: BTreeMap<String, PathBuf> = trees
            .iter()
            .map(|(k, t)| (k.clone(), t.root.clone()))
            .collect();
        self.build_with(&ctx, &roots, progress).await
    }

    /// Build `ctx` (always invokes the engine's build; no upstream sources).
    pub async fn build(
        &self,
        ctx: &BuildContext,
        progress: Option<&indicatif::ProgressBar>,
    ) -> Result<BuildOutcome, ImageError> {
        self.build_with(ctx, &BTreeMap::new(), progress).await
    }

    /// Build `ctx` with the sources' extracted trees (source name → folder).
    pub async fn build_with(
        &self,
        ctx: &BuildContext,
        trees: &BTreeMap<String, PathBuf>,
        progress: Option<&indicatif::ProgressBar>,
    ) -> Result<BuildOutcome, ImageError> {
        let tag = ctx.tag();
        if !ctx.spec.wheels.is_empty() {
            if let Some(p) = progress {
                p.set_message(format!(
                    "{}: fetching {} pinned wheel(s)",
                    ctx.name,
                    ctx.spec.wheels.len()
                ));
            }
            wheels::fetch(&ctx.spec.wheels, &self.wheel_cache)?;
        }
        let tar = ctx.tar_with(Some(&self.wheel_cache), trees)?;
        std::fs::create_dir_all(&self.log_dir).map_err(|source| ImageError::Io {
            path: self.log_dir.clone(),
            source,
        })?;
        let log = self
            .log_dir
            .join(format!("{}-{}.log", ctx.name, &ctx.hash[..16]));
        let mut tmp = tempfile::Builder::new()
            .prefix(".evalctl-tmp-")
            .tempfile_in(&self.log_dir)
            .map_err(|source| ImageError::Io {
                path: self.log_dir.clone(),
                source,
            })?;
        let mut labels = HashMap::from([
            (LABEL_IMAGE.to_string(), ctx.name.clone()),
            (LABEL_HASH.to_string(), ctx.hash.clone()),
            (
                LABEL_SOURCES.to_string(),
                serde_json::to_string(&ctx.pins()).unwrap_or_else(|_| "[]".into()),
            ),
        ]);
        if let Some(v) = ctx.vocabulary_sha256() {
            labels.insert(LABEL_VOCABULARY.to_string(), v);
        }
        let args: HashMap<String, String> = ctx.build_args.clone().into_iter().collect();
        let opts = BuildImageOptionsBuilder::default()
            .dockerfile("Dockerfile")
            .t(&tag)
            .rm(true)
            .forcerm(true)
            .buildargs(&args)
            .labels(&labels)
            .build();
        let mut stream = self
            .docker
            .build_image(opts, None, Some(bollard::body_full(tar.into())));
        let mut shown = StepProgress::new(&ctx.name, progress);
        let consumed = consume_build_stream(&mut stream, tmp.as_file_mut(), &mut shown).await;
        // A transport error after the engine said it tagged the image (seen on
        // a fresh engine: "bytes remaining on stream", the connection ending
        // inside the last JSON line) leaves a finished image: the tag is
        // looked up, not the stream trusted either way.
        let now = match &consumed.end {
            StreamEnd::Transport(_) if consumed.tagged(&tag) => self.image_id(&tag).await?,
            _ => None,
        };
        if let (StreamEnd::Transport(e), Some(_)) = (&consumed.end, &now) {
            let _ = writeln!(
                tmp,
                "evalctl: the engine's output stream ended with an error after the image was \
                 tagged ({e}); {tag} exists, so the build is taken as done"
            );
        }
        let _ = tmp.as_file().sync_all();
        tmp.persist(&log).map_err(|e| ImageError::Io {
            path: log.clone(),
            source: e.error,
        })?;
        let id = match consumed.verdict(&tag, now) {
            Ok(id) => id,
            Err(message) => return Err(ImageError::Build { tag, message, log }),
        };
        let id = match id {
            Some(i) => i,
            None => self
                .image_id(&tag)
                .await?
                .ok_or_else(|| ImageError::Build {
                    tag: tag.clone(),
                    message: "the engine reported success but the tag does not exist".into(),
                    log: log.clone(),
                })?,
        };
        Ok(BuildOutcome::Built { tag, id, log })
    }

    /// Every image evalctl built (label `evalctl.image`), newest first, with
    /// whether it matches the repository's context now (`sources`: each
    /// image's upstream sources, from the manifest's `images:`).
    pub async fn list(
        &self,
        sources: &BTreeMap<String, Vec<Source>>,
    ) -> Result<Vec<ImageRow>, ImageError> {
        let filters = HashMap::from([("label", vec![LABEL_IMAGE])]);
        let opts = ListImagesOptionsBuilder::default()
            .filters(&filters)
            .build();
        let mut rows = Vec::new();
        let mut current_tags: HashMap<String, Option<String>> = HashMap::new();
        for img in self.docker.list_images(Some(opts)).await? {
            let Some(name) = img.labels.get(LABEL_IMAGE).cloned() else {
                continue;
            };
            // The current tag needs the context with its build args; list
            // compares against the no-argument context, the usual case.
            let cur = current_tags
                .entry(name.clone())
                .or_insert_with(|| {
                    self.tag_of(
                        &name,
                        &BTreeMap::new(),
                        sources.get(&name).map(Vec::as_slice).unwrap_or(&[]),
                    )
                    .ok()
                    .flatten()
                })
                .clone();
            let tags = if img.repo_tags.is_empty() {
                vec!["<none>".to_string()]
            } else {
                img.repo_tags.clone()
            };
            for t in tags {
                rows.push(ImageRow {
                    name: name.clone(),
                    current: cur.as_deref() == Some(t.as_str()),
                    tag: t,
                    id: img.id.clone(),
                    size: img.size,
                    created: img.created,
                });
            }
        }
        rows.sort_by(|a, b| b.created.cmp(&a.created).then(a.tag.cmp(&b.tag)));
        Ok(rows)
    }
}

/// How a build's output stream ended.
#[derive(Debug, Clone, PartialEq)]
enum StreamEnd {
    /// The engine closed the stream after its last message.
    Complete,
    /// The engine reported the build failed (a step's error, a bad Dockerfile).
    Daemon(String),
    /// The stream itself broke (connection, framing, JSON): the build may
    /// have finished or not.
    Transport(String),
}

/// What a build's output stream said.
#[derive(Debug)]
struct Consumed {
    end: StreamEnd,
    /// The image id from the engine's `aux` message.
    id: Option<String>,
    /// Every `Successfully tagged X` the stream printed.
    tagged: Vec<String>,
    /// The last output lines, for the error message.
    last_lines: Vec<String>,
}

impl Consumed {
    fn tagged(&self, tag: &str) -> bool {
        self.tagged.iter().any(|t| t == tag)
    }

    /// The build's result: `Ok(id)` (the id may still be unknown) or the
    /// failure's message. `now` is the tag's image id looked up after a
    /// transport error; a daemon error is a failure whatever exists.
    fn verdict(&self, tag: &str, now: Option<String>) -> Result<Option<String>, String> {
        let tail = self.last_lines.join("\n    ");
        match &self.end {
            StreamEnd::Complete => Ok(self.id.clone()),
            StreamEnd::Daemon(e) => Err(format!("{e}\n  last output:\n    {tail}")),
            StreamEnd::Transport(e) => match now {
                Some(id) if self.tagged(tag) => Ok(Some(id)),
                _ => Err(format!(
                    "the engine's output stream broke before the build finished: {e}\n  \
                     last output:\n    {tail}"
                )),
            },
        }
    }
}

/// Read a build's output stream to its end: the log gets every line, the
/// progress its steps.
async fn consume_build_stream<S>(
    stream: &mut S,
    log: &mut impl Write,
    shown: &mut StepProgress<'_>,
) -> Consumed
where
    S: futures_util::Stream<Item = Result<bollard::models::BuildInfo, bollard::errors::Error>>
        + Unpin,
{
    let mut out = Consumed {
        end: StreamEnd::Complete,
        id: None,
        tagged: Vec::new(),
        last_lines: Vec::new(),
    };
    while let Some(item) = stream.next().await {
        match item {
            Ok(info) => {
                if let Some(s) = info.stream.as_deref() {
                    let _ = log.write_all(s.as_bytes());
                    for line in s.lines().filter(|l| !l.trim().is_empty()) {
                        shown.line(line);
                        if let Some(t) = line.trim().strip_prefix("Successfully tagged ") {
                            out.tagged.push(t.trim().to_string());
                        }
                        out.last_lines.push(line.to_string());
                        if out.last_lines.len() > 8 {
                            out.last_lines.remove(0);
                        }
                    }
                }
                if let Some(st) = info.status.as_deref() {
                    let _ = writeln!(log, "{st}");
                }
                if let Some(aux) = info.aux.and_then(|a| a.id) {
                    out.id = Some(aux);
                }
            }
            Err(e) => {
                let _ = writeln!(log, "ERROR: {e}");
                out.end = match e {
                    bollard::errors::Error::DockerStreamError { .. }
                    | bollard::errors::Error::DockerResponseServerError { .. } => {
                        StreamEnd::Daemon(e.to_string())
                    }
                    other => StreamEnd::Transport(other.to_string()),
                };
                break;
            }
        }
    }
    out
}

/// What a build shows while it runs. On a terminal the spinner holds the
/// current Dockerfile step (`Step 12/29 : RUN …`) and under it the build's
/// latest output line; off a terminal (CI logs, cron) every step is one line
/// on stderr with the seconds since the build began, so a long build never
/// sits silent and a log shows where the time went.
struct StepProgress<'a> {
    name: &'a str,
    bar: Option<&'a indicatif::ProgressBar>,
    step: String,
    started: std::time::Instant,
}

impl<'a> StepProgress<'a> {
    fn new(name: &'a str, bar: Option<&'a indicatif::ProgressBar>) -> Self {
        StepProgress {
            name,
            bar,
            step: String::new(),
            started: std::time::Instant::now(),
        }
    }

    fn line(&mut self, line: &str) {
        let short = |s: &str, n: usize| -> String {
            let s = s.trim();
            if s.chars().count() > n {
                let mut t: String = s.chars().take(n - 1).collect();
                t.push('…');
                t
            } else {
                s.to_string()
            }
        };
        // Control characters of the build's output never reach the terminal.
        let clean: String = line.chars().filter(|c| !c.is_control()).collect();
        let terminal = self.bar.is_some_and(|b| !b.is_hidden());
        if clean.starts_with("Step ") {
            self.step = short(&clean, 100);
            if terminal {
                if let Some(b) = self.bar {
                    b.set_message(format!("{}: {}", self.name, self.step));
                }
            } else {
                eprintln!(
                    "[{:>5} s] {}: {}",
                    self.started.elapsed().as_secs(),
                    self.name,
                    short(&clean, 160)
                );
            }
        } else if terminal && !self.step.is_empty() {
            if let Some(b) = self.bar {
                b.set_message(format!(
                    "{}: {}\n  {}",
                    self.name,
                    self.step,
                    short(&clean, 100)
                ));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bollard::models::BuildInfo;

    fn line(text: &str) -> Result<BuildInfo, bollard::errors::Error> {
        Ok(BuildInfo {
            stream: Some(format!("{text}\n")),
            ..BuildInfo::default()
        })
    }

    /// bollard's JSON-line decoder ends a stream with this when a chunk
    /// boundary falls between the last message and its `\r\n`.
    fn bytes_remaining() -> Result<BuildInfo, bollard::errors::Error> {
        Err(bollard::errors::Error::IOError {
            err: std::io::Error::other("bytes remaining on stream"),
        })
    }

    fn consume(items: Vec<Result<BuildInfo, bollard::errors::Error>>) -> (Consumed, String) {
        let mut stream = futures_util::stream::iter(items);
        let mut log = Vec::new();
        let mut shown = StepProgress::new("t", None);
        let rt = tokio::runtime::Builder::new_current_thread()
            .build()
            .expect("runtime");
        let c = rt.block_on(consume_build_stream(&mut stream, &mut log, &mut shown));
        (c, String::from_utf8(log).expect("utf-8 log"))
    }

    #[test]
    fn a_stream_that_breaks_after_the_tag_line_is_a_built_image_when_the_tag_exists() {
        let (c, log) = consume(vec![
            line("Step 1/1 : FROM base"),
            line("Successfully built 5209b8629e95"),
            line("Successfully tagged evalctl/toy:fd21"),
            bytes_remaining(),
        ]);
        assert!(matches!(c.end, StreamEnd::Transport(ref e) if e.contains("bytes remaining")));
        assert!(log.contains("ERROR: bytes remaining on stream"), "{log}");
        assert_eq!(
            c.verdict("evalctl/toy:fd21", Some("sha256:abc".into())),
            Ok(Some("sha256:abc".into()))
        );
        // The tag must exist: a stream that broke after tagging an image
        // that is gone is still a failure.
        let e = c.verdict("evalctl/toy:fd21", None).unwrap_err();
        assert!(
            e.contains("stream broke") && e.contains("bytes remaining"),
            "{e}"
        );
        // Another tag's line proves nothing about this one.
        assert!(c
            .verdict("evalctl/toy:other", Some("sha256:abc".into()))
            .is_err());
    }

    #[test]
    fn a_stream_that_breaks_before_the_tag_line_fails_even_when_an_image_exists() {
        let (c, _) = consume(vec![line("Step 1/2 : FROM base"), bytes_remaining()]);
        let e = c
            .verdict("evalctl/toy:fd21", Some("sha256:old".into()))
            .unwrap_err();
        assert!(e.contains("Step 1/2"), "{e}");
    }

    #[test]
    fn an_engine_error_fails_the_build_whatever_exists() {
        let (c, _) = consume(vec![
            line("Successfully tagged evalctl/toy:fd21"),
            Err(bollard::errors::Error::DockerStreamError {
                error: "The command '/bin/sh -c false' returned a non-zero code: 1".into(),
            }),
        ]);
        let e = c
            .verdict("evalctl/toy:fd21", Some("sha256:abc".into()))
            .unwrap_err();
        assert!(e.contains("non-zero code: 1"), "{e}");
        let (ok, _) = consume(vec![line("Successfully tagged evalctl/toy:fd21")]);
        assert_eq!(ok.verdict("evalctl/toy:fd21", None), Ok(None));
    }
}
