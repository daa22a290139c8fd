//! Algorithms installed locally: Python virtual environments evalctl manages.
//!
//! The built-in algorithms (`orb_slam3_mono`, `orb_slam3_rgbd`, `colmap_sfm`)
//! are PyPI wheels run by a Python runner on the `local` executor. A runner
//! directory that holds a `requirements.txt` (exact `==` pins) names a managed
//! environment after the directory: `runners/orb_slam3/` → the venv
//! `<cache>/venvs/orb_slam3`, where `<cache>` is `$EVALCTL_CACHE`, else
//! `$XDG_CACHE_HOME/evalctl`, else `~/.cache/evalctl`. The runner finds the
//! same folder by the same rule (or `$EVALCTL_VENV`) and re-executes itself
//! with its interpreter.
//!
//! [`ensure_env`] creates the venv on first use (`evalctl algorithms install
//! NAME` does it explicitly): `python3 -m venv` into `<name>.partial`, `pip
//! install -r requirements.txt`, an import check, a stamp file recording the
//! sha256 of the requirements, then a rename into place — so an interrupted
//! install never looks finished, and changing a pin re-installs. A lock file
//! serialises concurrent installs (two `evalctl` processes, or tests).
//! Like uv, the stamp is the cache key: the environment is reused while the
//! requirements are byte-identical.
//!
//! The ORB vocabulary the ORB-SLAM3 runner needs is in [`vocab`]: the
//! official file (an `orb_vocabulary` asset of the algorithm in
//! algorithms.yaml, fetched and verified like a dataset) or a trained one.
//! [`vocabulary_binding`] names the file a run will read by its sha256, for
//! the run key, and hands path and digest to the runner.

pub mod vocab;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use anyhow::{bail, Context};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::fsutil::write_json_atomic;
use crate::manifest::algorithms::Algorithm;
use crate::store::Invocation;

// The cache root moved to `crate::cache`; re-exported for existing callers.
pub use crate::cache::cache_root;

/// A managed Python environment: its name, folder and pinned requirements.
#[derive(Debug, Clone, PartialEq)]
pub struct PythonEnv {
    pub name: String,
    pub dir: PathBuf,
    pub requirements: PathBuf,
}

/// Contents of `<venv>/evalctl-env.json`.
#[derive(Debug, Serialize, Deserialize)]
struct Stamp {
    requirements_sha256: String,
    python: String,
    installed_at: String,
}

impl PythonEnv {
    /// The interpreter of the environment.
    pub fn python(&self) -> PathBuf {
        self.dir.join("bin/python")
    }

    fn stamp_path(&self) -> PathBuf {
        self.dir.join("evalctl-env.json")
    }

    /// Whether the environment exists and matches its requirements.
    pub fn is_installed(&self) -> bool {
        let Ok(req) = std::fs::read(&self.requirements) else {
            return false;
        };
        let want = hex::encode(Sha256::digest(&req));
        let Ok(text) = std::fs::read_to_string(self.stamp_path()) else {
            return false;
        };
        match serde_json::from_str::<Stamp>(&text) {
            Ok(s) => s.requirements_sha256 == want && self.python().exists(),
            Err(_) => false,
        }
    }
}

/// The managed environment of a runner directory, if it has a requirements.txt.
pub fn env_for_runner_dir(runner_dir: &Path) -> Option<PythonEnv> {
    let requirements = runner_dir.join("requirements.txt");
    if !requirements.is_file() {
        return None;
    }
    let name = runner_dir.file_name()?.to_string_lossy().into_owned();
    Some(PythonEnv {
        dir: cache_root().join("venvs").join(&name),
        name,
        requirements,
    })
}

/// The managed environment of an algorithm (from its `local.command[0]`,
/// relative to the manifest folder), if any.
pub fn env_for_algorithm(algo: &Algorithm, manifest_dir: &Path) -> Option<PythonEnv> {
    let cmd = algo.local.as_ref()?.command.first()?;
    if !cmd.contains('/') {
        return None;
    }
    let path = manifest_dir.join(cmd);
    env_for_runner_dir(path.parent()?)
}

/// The base interpreter used to create environments: `$EVALCTL_PYTHON`, else `python3`.
pub fn base_python() -> String {
    std::env::var("EVALCTL_PYTHON").unwrap_or_else(|_| "python3".to_string())
}

/// Lines of the requirements file that are `# check: import x, y` (modules
/// the install must be able to import, e.g. to catch missing GL libraries).
fn import_checks(requirements: &str) -> Vec<String> {
    requirements
        .lines()
        .filter_map(|l| l.trim().strip_prefix("# check:"))
        .map(|s| s.trim().to_string())
        .collect()
}

fn run_logged(cmd: &mut Command, what: &str, log: &Path) -> anyhow::Result<()> {
    let out = cmd
        .stdin(Stdio::null())
        .output()
        .with_context(|| format!("cannot start {what}"))?;
    let mut text = String::from_utf8_lossy(&out.stdout).into_owned();
    text.push_str(&String::from_utf8_lossy(&out.stderr));
    let _ = crate::fsutil::write_atomic(log, text.as_bytes());
    if !out.status.success() {
        let tail: Vec<&str> = text.lines().rev().take(15).collect();
        let tail: Vec<&str> = tail.into_iter().rev().collect();
        bail!(
            "{what} failed ({}); log: {}\n{}",
            out.status,
            log.display(),
            tail.join("\n")
        );
    }
    Ok(())
}

/// An exclusive lock held while installing (flock on `<venvs>/<name>.lock`).
struct InstallLock(#[allow(dead_code)] std::fs::File);

fn lock(path: &Path) -> anyhow::Result<InstallLock> {
    use std::os::fd::AsRawFd;
    if let Some(d) = path.parent() {
        std::fs::create_dir_all(d).with_context(|| format!("cannot create {}", d.display()))?;
    }
    let f = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(path)
        .with_context(|| format!("cannot open {}", path.display()))?;
    // SAFETY: flock on a descriptor we own; blocks until the lock is granted.
    let rc = unsafe { libc::flock(f.as_raw_fd(), libc::LOCK_EX) };
    if rc != 0 {
        bail!(
            "cannot lock {}: {}",
            path.display(),
            std::io::Error::last_os_error()
        );
    }
    Ok(InstallLock(f))
}

/// Create (or re-create after a pin change) the environment. Returns `true`
/// when it installed something, `false` when it was already up to date.
/// `say` receives one-line progress messages.
pub fn ensure_env(env: &PythonEnv, say: &dyn Fn(&str)) -> anyhow::Result<bool> {
    if env.is_installed() {
        return Ok(false);
    }
    let venvs = env.dir.parent().unwrap_or(Path::new("."));
    let _lock = lock(&venvs.join(format!("{}.lock", env.name)))?;
    if env.is_installed() {
        return Ok(false); // another process finished it while we waited
    }
    let req_bytes = std::fs::read(&env.requirements)
        .with_context(|| format!("cannot read {}", env.requirements.display()))?;
    let req_text = String::from_utf8_lossy(&req_bytes).into_owned();
    let partial = venvs.join(format!("{}.partial", env.name));
    if partial.exists() {
        std::fs::remove_dir_all(&partial)
            .with_context(|| format!("cannot remove {}", partial.display()))?;
    }
    let python = base_python();
    say(&format!(
        "creating the Python environment {} ({python} -m venv)",
        env.dir.display()
    ));
    let logs = venvs.join(format!("{}.logs", env.name));
    std::fs::create_dir_all(&logs).with_context(|| format!("cannot create {}", logs.display()))?;
    run_logged(
        Command::new(&python).arg("-m").arg("venv").arg(&partial),
        &format!("`{python} -m venv` (on Debian: apt-get install python3-venv)"),
        &logs.join("venv.log"),
    )?;
    let py = partial.join("bin/python");
    say(&format!(
        "installing {} into it (pip)",
        env.requirements.display()
    ));
    run_logged(
        Command::new(&py)
            .args([
                "-m",
                "pip",
                "install",
                "--no-input",
                "--disable-pip-version-check",
                "-q",
                "-r",
            ])
            .arg(&env.requirements),
        "pip install",
        &logs.join("pip.log"),
    )?;
    for check in import_checks(&req_text) {
        say(&format!("checking `{check}`"));
        run_logged(
            Command::new(&py).arg("-c").arg(&check),
            &format!(
                "`{check}` in the new environment (ORB-SLAM3 wheels need the GL/X \
                      runtime: apt-get install libgl1 libegl1 libopengl0 libsm6 libice6 \
                      libx11-6 libxext6)"
            ),
            &logs.join("check.log"),
        )?;
    }
    let version = Command::new(&py)
        .arg("--version")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    write_json_atomic(
        &partial.join("evalctl-env.json"),
        &Stamp {
            requirements_sha256: hex::encode(Sha256::digest(&req_bytes)),
            python: version,
            installed_at: chrono::Utc::now().to_rfc3339(),
        },
    )?;
    if env.dir.exists() {
        std::fs::remove_dir_all(&env.dir)
            .with_context(|| format!("cannot remove the outdated {}", env.dir.display()))?;
    }
    std::fs::rename(&partial, &env.dir)
        .with_context(|| format!("cannot move {} into place", partial.display()))?;
    Ok(true)
}

/// Make the host files an image's build context copies from the cache
/// (`host_files` of `dockerfiles/IMAGE/context.yaml`) when evalctl can make
/// them: today the ORB vocabulary ([`vocab::default_path`]), made as
/// `evalctl vocab ensure` makes it — the official file through the first
/// algorithm of the manifest that declares an `orb_vocabulary` asset, else
/// (source `auto`, GitHub unreachable) one trained in that algorithm's
/// environment. `evalctl images build` and the docker executor call this
/// before they assemble the context, so building an image never asks for a
/// manual step first. Other missing host files are left to the context's own
/// error, which carries the file's hint.
pub fn ensure_image_host_files(
    manifest: &crate::manifest::algorithms::AlgorithmsManifest,
    manifest_dir: &Path,
    context: &str,
    say: &dyn Fn(&str),
) -> anyhow::Result<()> {
    let spec_path = crate::manifest::find(manifest_dir, &Path::new("dockerfiles").join(context))
        .join("context.yaml");
    if !spec_path.is_file() {
        return Ok(());
    }
    let spec: crate::images::context::ContextSpec = crate::manifest::load_yaml(&spec_path)?;
    let vocabulary = vocab::default_path();
    for hf in &spec.host_files {
        let path = crate::cache::cache_root().join(&hf.cache);
        if path != vocabulary || vocab::cached(&path).is_some() {
            continue;
        }
        let (name, algo) = manifest
            .algorithms
            .iter()
            .find(|(_, a)| a.vocabulary_asset().is_some())
            .with_context(|| {
                format!(
                    "image {context} needs the ORB vocabulary {} and no algorithm of the manifest                      declares an `orb_vocabulary` asset to make it from",
                    path.display()
                )
            })?;
        say(&format!(
            "image {context} needs the ORB vocabulary: making it as `evalctl vocab ensure --algo {name}` does"
        ));
        let source = vocab::source()?;
        let env = env_for_algorithm(algo, manifest_dir);
        if source != vocab::VocabSource::Official {
            if let Some(env) = &env {
                ensure_env(env, say)?;
            }
        }
        vocab::ensure_vocabulary(
            env.as_ref(),
            algo.vocabulary_asset(),
            &path,
            source,
            &vocab::FetchSettings::new(crate::manifest::algorithms::lock_path_for(manifest_dir)),
            &vocab::TrainOptions::default(),
            say,
        )
        .with_context(|| format!("making the ORB vocabulary image {context} needs"))?;
    }
    Ok(())
}

/// Does the algorithm read an ORB vocabulary? Those that declare an
/// `orb_vocabulary` asset, and those run by the ORB-SLAM3 runner
/// (`runners/orb_slam3/`, managed environment `orb_slam3`).
pub fn needs_vocabulary(algo: &Algorithm, manifest_dir: &Path) -> bool {
    algo.vocabulary_asset().is_some()
        || env_for_algorithm(algo, manifest_dir).is_some_and(|e| e.name == "orb_slam3")
}

/// The vocabulary a local run will read, bound at planning time.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VocabularyBinding {
    /// The file, as the runner resolves it ([`vocab::runner_vocabulary`]).
    pub path: PathBuf,
    /// Its sha256; `None` when it does not exist yet (a `--dry-run` before
    /// the first install).
    pub sha256: Option<String>,
}

impl VocabularyBinding {
    /// The part of the build identity: `vocabulary:sha256:<hex>` or
    /// `vocabulary:missing`.
    pub fn identity(&self) -> String {
        match &self.sha256 {
            Some(d) => format!("vocabulary:sha256:{d}"),
            None => "vocabulary:missing".to_string(),
        }
    }

    /// Hand the file to the runner explicitly: `EVALCTL_ORB_VOCAB` (the path)
    /// and `EVALCTL_ORB_VOCAB_SHA256` (checked by the runner before loading,
    /// so a vocabulary replaced between planning and execution fails the run
    /// instead of producing results under the wrong key). Not in the key:
    /// the path is machine-specific, the digest is in the build identity.
    pub fn apply(&self, invocation: &mut Invocation) {
        if let Invocation::Local { env, .. } = invocation {
            env.insert(
                "EVALCTL_ORB_VOCAB".into(),
                std::path::absolute(&self.path)
                    .unwrap_or_else(|_| self.path.clone())
                    .display()
                    .to_string(),
            );
            if let Some(d) = &self.sha256 {
                env.insert("EVALCTL_ORB_VOCAB_SHA256".into(), d.clone());
            }
        }
    }
}

/// The vocabulary a local run of `algo` with `parameters` will read, or
/// `None` for runs that read none and for docker runs (their image holds the
/// vocabulary, so the image digest covers it). `invocation` is the resolved
/// one of [`crate::exec::Executor::prepare`].
pub fn vocabulary_binding(
    algo: &Algorithm,
    parameters: &std::collections::BTreeMap<String, serde_json::Value>,
    invocation: &Invocation,
) -> Option<VocabularyBinding> {
    let Invocation::Local { command, env } = invocation else {
        return None;
    };
    // The command is resolved (absolute runner path): its folder is the runner's.
    let runner_dir = Path::new(command.first()?).parent()?;
    let orb_runner = env_for_runner_dir(runner_dir).is_some_and(|e| e.name == "orb_slam3");
    if !(orb_runner || algo.vocabulary_asset().is_some()) {
        return None;
    }
    let path = vocab::runner_vocabulary(parameters, env);
    let sha256 = vocab::sha256_file(&path).ok();
    Some(VocabularyBinding { path, sha256 })
}

/// Everything a built-in algorithm needs before its first run: its Python
/// environment and, for ORB-SLAM3, a vocabulary (official asset or trained,
/// by [`vocab::source`]). A no-op for algorithms without a managed
/// environment. Safe to call from several processes.
pub fn prepare(
    name: &str,
    algo: &Algorithm,
    manifest_dir: &Path,
    say: &dyn Fn(&str),
) -> anyhow::Result<()> {
    let Some(env) = env_for_algorithm(algo, manifest_dir) else {
        return Ok(());
    };
    ensure_env(&env, say).with_context(|| format!("installing algorithm {name}"))?;
    if needs_vocabulary(algo, manifest_dir) {
        let env_map = algo
            .local
            .as_ref()
            .map(|l| l.env.clone())
            .unwrap_or_default();
        let path = vocab::runner_vocabulary(&algo.parameters, &env_map);
        if path != vocab::default_path() {
            // The user chose the file (parameter or EVALCTL_ORB_VOCAB): check it, keep it.
            let info = vocab::VocabInfo::parse(&path)
                .with_context(|| format!("the vocabulary of {name}"))?;
            say(&format!(
                "{name}: vocabulary {} (k={} L={}, chosen by the `vocabulary` parameter or EVALCTL_ORB_VOCAB)",
                path.display(),
                info.k,
                info.levels
            ));
            return Ok(());
        }
        vocab::ensure(&env, algo.vocabulary_asset(), manifest_dir, say)
            .with_context(|| format!("preparing the vocabulary of {name}"))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn import_checks_are_read_from_comments() {
        let r = "numpy==2.4.6\n# check: import pyorbslam3, cv2\n#check: x\n";
        assert_eq!(import_checks(r), vec!["import pyorbslam3, cv2".to_string()]);
    }

    #[test]
    fn runner_dir_without_requirements_has_no_env() {
        let d = tempfile::tempdir().expect("tempdir");
        assert!(env_for_runner_dir(d.path()).is_none());
        std::fs::write(d.path().join("requirements.txt"), "numpy==2\n").expect("write");
        let env = env_for_runner_dir(d.path()).expect("env");
        assert!(env.dir.ends_with(format!("venvs/{}", env.name)));
        assert!(!env.is_installed());
    }
}
