//! `nightly.yaml`: the matrix a nightly re-runs, its thresholds and paths,
//! loaded with every relative path resolved against the file's folder and
//! checked before anything runs; and what the configured trials let the
//! report's tests decide.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::report::compare::Thresholds;

/// One `evalctl run` of the nightly matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MatrixEntry {
    pub algorithms: Vec<String>,
    pub dataset: String,
    #[serde(default)]
    pub sequences: Vec<String>,
    #[serde(default)]
    pub exclude: Vec<String>,
    #[serde(default)]
    pub trials: Option<u32>,
    #[serde(default)]
    pub executor: Option<String>,
    #[serde(default)]
    pub jobs: Option<u32>,
}

/// `nightly.yaml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NightlyConfig {
    /// Results root (relative to the config file's directory).
    #[serde(default = "default_results")]
    pub results: PathBuf,
    /// Report name prefix: reports go to `<results>/reports/<name>-<night>/`.
    #[serde(default = "default_name")]
    pub name: String,
    /// Run `evalctl datasets verify` first.
    #[serde(default = "yes")]
    pub verify_datasets: bool,
    /// Re-run the matrix (false: only report and compare what is there).
    #[serde(default = "yes")]
    pub run: bool,
    /// The runs to re-execute, each with `--force`.
    #[serde(default)]
    pub matrix: Vec<MatrixEntry>,
    #[serde(default)]
    pub thresholds: Thresholds,
    /// How many nights the trend shows (including tonight).
    #[serde(default = "default_trend")]
    pub trend_nights: usize,
    /// Working directory of the evalctl commands (relative to the config file's
    /// directory; default: that directory), where the manifests are found.
    #[serde(default)]
    pub workdir: Option<PathBuf>,
    /// `--manifest` of `evalctl run` (default: its own, `algorithms.yaml`).
    #[serde(default)]
    pub algorithms_manifest: Option<PathBuf>,
    /// `--manifest` of `evalctl datasets verify` (default: `datasets.yaml`).
    #[serde(default)]
    pub datasets_manifest: Option<PathBuf>,
    /// `--data-root` of both (default: `data`).
    #[serde(default)]
    pub data_root: Option<PathBuf>,
}

fn default_results() -> PathBuf {
    PathBuf::from("results")
}
fn default_name() -> String {
    "nightly".into()
}
fn yes() -> bool {
    true
}
fn default_trend() -> usize {
    7
}

impl NightlyConfig {
    /// Load and validate a config; relative paths are resolved against its directory.
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let mut cfg: NightlyConfig = crate::manifest::load_yaml(path)?;
        let base = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        if cfg.results.is_relative() {
            cfg.results = base.join(&cfg.results);
        }
        for p in [
            &mut cfg.algorithms_manifest,
            &mut cfg.datasets_manifest,
            &mut cfg.data_root,
        ] {
            if let Some(x) = p.as_mut().filter(|x| x.is_relative()) {
                *x = base.join(&*x);
            }
        }
        cfg.workdir = Some(match cfg.workdir.take() {
            Some(w) if w.is_relative() => base.join(w),
            Some(w) => w,
            None => base,
        });
        cfg.validate()
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        Ok(cfg)
    }

    fn validate(&self) -> Result<(), String> {
        if self.run && self.matrix.is_empty() {
            return Err("`matrix` is empty: list at least one {algorithms, dataset} entry, or set `run: false`".into());
        }
        for (i, m) in self.matrix.iter().enumerate() {
            if m.algorithms.is_empty() || m.dataset.is_empty() {
                return Err(format!("matrix[{i}]: needs `algorithms` and `dataset`"));
            }
        }
        let t = &self.thresholds;
        for (name, v) in [
            ("m3_drop", t.m3_drop),
            ("ate_increase", t.ate_increase),
            ("ate_min_increase", t.ate_min_increase),
            ("m1_drop", t.m1_drop),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("thresholds.{name} must be a number ≥ 0, got {v}"));
            }
        }
        if self.trend_nights == 0 {
            return Err("trend_nights must be ≥ 1".into());
        }
        if !self
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_".contains(c))
        {
            return Err(format!(
                "name {:?}: use letters, digits, '-' or '_'",
                self.name
            ));
        }
        Ok(())
    }
}

/// What each matrix entry's trials let the report's tests decide between its
/// algorithms (entries of one algorithm compare nothing and say nothing).
pub fn decidability_notes(cfg: &NightlyConfig) -> Vec<String> {
    cfg.matrix
        .iter()
        .enumerate()
        .filter_map(|(i, e)| {
            crate::report::confidence::decidability(
                e.algorithms.len(),
                e.trials.unwrap_or(1) as usize,
            )
            .map(|t| {
                format!(
                    "matrix[{i}] ({} on {}): {t}",
                    e.algorithms.join(", "),
                    e.dataset
                )
            })
        })
        .collect()
}
