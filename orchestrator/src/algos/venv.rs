//! Managed Python virtual environments: one per runner folder that holds a `requirements.txt`.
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

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use anyhow::{bail, Context};
use serde::{Deserialize, Serialize};

use crate::cache::cache_root;
use crate::fetch::hash::sha256_hex;
use crate::fsutil::write_json_atomic;
use crate::manifest::algorithms::Algorithm;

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
        let want = sha256_hex(&req);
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
pub(crate) struct InstallLock(#[allow(dead_code)] std::fs::File);

/// Take the lock at `path` (created if missing), waiting for another holder.
pub(crate) fn install_lock(path: &Path) -> anyhow::Result<InstallLock> {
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
    let _lock = install_lock(&venvs.join(format!("{}.lock", env.name)))?;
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
            requirements_sha256: sha256_hex(&req_bytes),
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
