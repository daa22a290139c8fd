//! `evalctl init [DIR]`: a workspace for one's own study.
//!
//! What `cargo new` is to Rust: manifests that extend evalctl's built-in ones
//! (`extends: builtin`, see [`crate::manifest`]) with commented examples of
//! one's own algorithm and dataset entries, `runners/` for one's own runners,
//! `results/`, `data/` (or a data root elsewhere, set in `evalctl.toml`), the
//! workspace's `evalctl.toml` ([`crate::config`]) and a README. The locks
//! (`datasets.lock`, `algorithms.lock`) are written beside the workspace's
//! manifests on first use, for its own entries and the built-in ones alike:
//! they pin what this study downloaded, so they belong in its version control.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};

/// The files `init` writes (relative to the workspace), in order.
pub const FILES: &[&str] = &[
    "algorithms.yaml",
    "datasets.yaml",
    crate::config::WORKSPACE_FILE,
    "README.md",
    "runners/README.md",
    ".gitignore",
];

/// What `init` made.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Created {
    pub dir: PathBuf,
    pub files: Vec<PathBuf>,
    /// Folders made (results/, data/ unless the data root is elsewhere, runners/).
    pub folders: Vec<PathBuf>,
}

const ALGORITHMS_YAML: &str = "\
# algorithms.yaml of this workspace: your own algorithms.
#
# `extends: builtin` adds evalctl's built-in algorithms (ORB-SLAM2/3, LSD-SLAM, SVO, DSO, …);
# `evalctl algorithms list` shows every algorithm and where it comes from. An entry here with
# the name of a built-in one replaces it. A runner given relative (runners/…) is looked up in
# this folder first, then in evalctl's built-in tree; the runner contract is docs/runner-api.md
# of evalctl's repository (run SEQUENCE_DIR CALIBRATION OUTPUT_DIR PARAMS, writes poses.txt).
extends: builtin
# To add an algorithm, replace {} with entries like the example below.
algorithms: {}
#  my_slam:
#    description: my SLAM system
#    sensor: mono                        # mono | stereo | rgbd
#    executors: [local]
#    local: {command: [runners/my_slam/run]}   # relative to this folder; chmod +x it
#    parameters: {n_features: 1000}      # written to the runner's params.yaml (part of the run key)
#    timeout: {factor: 5, constant: 60}  # seconds: 5 x the sequence's duration + 60
#    limits: {memory: 4G}
";

const DATASETS_YAML: &str = "\
# datasets.yaml of this workspace: your own datasets.
#
# `extends: builtin` adds evalctl's built-in datasets (TUM RGB-D, KITTI, EuRoC, …, the synthetic
# room); `evalctl datasets list` shows every dataset and where it comes from. An entry here with
# the name of a built-in one replaces it. `evalctl datasets add NAME --path FOLDER` writes a
# folder on disk into datasets.local.yaml beside this file instead.
extends: builtin
# To add a dataset, replace {} with entries like the examples below.
datasets: {}
#  my_lab:                               # a sequence folder on disk (TUM-like: rgb.txt, rgb/, groundtruth.txt)
#    kind: local
#    cameras:
#      cam0: {fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5, fps: 30}
#    sequences:
#      - name: corridor
#        camera: cam0
#        path: /data/recordings/corridor  # relative paths are relative to this folder
#  my_room:                              # a synthetic room rendered by evalctl
#    kind: synthetic
#    sequences:
#      - name: room_s7
#        params: {seed: 7, frames: 120, fps: 30}
#  my_archive:                           # a downloaded archive (TUM layout inside)
#    kind: tum
#    cameras:
#      cam0: {fx: 525.0, fy: 525.0, cx: 319.5, cy: 239.5, fps: 30}
#    sequences:
#      - name: take1
#        camera: cam0
#        urls: [https://example.org/take1.tgz]  # mirrors, in order
#        sha256: null                    # null: trust on first use, recorded in datasets.lock here
";

const RUNNERS_README: &str = "\
# runners/

One folder per algorithm of this workspace, holding its executable `run`:

    run SEQUENCE_DIR CALIBRATION_YAML OUTPUT_DIR PARAMS_YAML

It reads the sequence in evalctl's canonical layout (rgb.txt, rgb/, depth/, groundtruth.txt)
and writes OUTPUT_DIR/poses.txt (TUM format, one pose per tracked frame, stamped with the
frame's timestamp). The full contract is docs/runner-api.md of evalctl's repository. A folder
named like a built-in runner (runners/orb_slam3/, …) replaces that runner for this workspace.
";

fn readme(name: &str, data: &str) -> String {
    format!(
        "# {name}\n\n\
         An evalctl workspace (made by `evalctl init`): run evalctl in this folder.\n\n\
         | path | what |\n\
         |---|---|\n\
         | `algorithms.yaml` | your algorithms; extends evalctl's built-in ones (`evalctl algorithms list`) |\n\
         | `datasets.yaml` | your datasets; extends evalctl's built-in ones (`evalctl datasets list`) |\n\
         | `runners/` | the runners of your algorithms (`runners/<name>/run`) |\n\
         | `evalctl.toml` | this workspace's settings (data root, results, mirror, executor, jobs, Slurm); `evalctl config show` |\n\
         | `{data}` | fetched datasets in the canonical layout |\n\
         | `results/` | one folder per run, and reports under `results/reports/` |\n\
         | `datasets.lock`, `algorithms.lock` | written on first download: the sha256 of every file fetched without a published one; commit them |\n\n\
         ## Use\n\n\
         ```sh\n\
         evalctl algorithms list                 # every algorithm, and where it comes from\n\
         evalctl datasets list                   # every dataset, and where it comes from\n\
         evalctl run --algo my_slam --dataset my_room   # fetch, run, analyse\n\
         evalctl status                          # the runs and their states\n\
         evalctl report                          # ranked tables → results/reports/latest/report.html\n\
         ```\n"
    )
}

const GITIGNORE: &str = "\
# fetched datasets are large and reproducible from datasets.yaml + datasets.lock
/data/
";

/// Make a workspace in `dir` (created when missing). `data_root`: keep the
/// data elsewhere (written into `evalctl.toml`; no `data/` is made). Refuses
/// a folder that already holds one of the files it writes.
pub fn init(dir: &Path, data_root: Option<&Path>) -> anyhow::Result<Created> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let dir = std::fs::canonicalize(dir).with_context(|| format!("{}", dir.display()))?;
    let taken: Vec<&str> = FILES
        .iter()
        .copied()
        .filter(|f| dir.join(f).exists())
        .collect();
    if !taken.is_empty() {
        bail!(
            "{} already holds {}: `evalctl init` only writes into a folder without them \
             (choose another folder, or move them away)",
            dir.display(),
            taken.join(", ")
        );
    }
    let data_root = match data_root {
        Some(p) => Some(std::path::absolute(p).with_context(|| format!("{}", p.display()))?),
        None => None,
    };
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "workspace".into());
    let data_text = match &data_root {
        Some(p) => p.display().to_string(),
        None => "data/".into(),
    };
    let mut folders = vec![dir.join("results"), dir.join("runners")];
    if data_root.is_none() {
        folders.push(dir.join("data"));
    }
    for f in &folders {
        std::fs::create_dir_all(f).with_context(|| format!("cannot create {}", f.display()))?;
    }
    let contents: [(&str, String); 6] = [
        ("algorithms.yaml", ALGORITHMS_YAML.into()),
        ("datasets.yaml", DATASETS_YAML.into()),
        (
            crate::config::WORKSPACE_FILE,
            crate::config::workspace_template(data_root.as_deref()),
        ),
        ("README.md", readme(&name, &data_text)),
        ("runners/README.md", RUNNERS_README.into()),
        (".gitignore", GITIGNORE.into()),
    ];
    let mut files = Vec::new();
    for (rel, text) in contents {
        let p = dir.join(rel);
        crate::fsutil::write_atomic(&p, text.as_bytes())
            .with_context(|| format!("cannot write {}", p.display()))?;
        files.push(p);
    }
    Ok(Created {
        dir,
        files,
        folders,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_workspace_manifests_extend_the_builtin_ones_and_refuse_to_overwrite() {
        let tmp = tempfile::tempdir().unwrap();
        let ws = tmp.path().join("study");
        let c = init(&ws, None).expect("init");
        for f in FILES {
            assert!(ws.join(f).is_file(), "{f}");
        }
        for d in ["results", "data", "runners"] {
            assert!(ws.join(d).is_dir(), "{d}");
        }
        assert_eq!(c.files.len(), FILES.len());
        assert!(crate::manifest::extends_builtin(
            &ws.join("algorithms.yaml")
        ));
        assert!(crate::manifest::extends_builtin(&ws.join("datasets.yaml")));
        let ws_cfg = crate::config::read_file(&ws.join("evalctl.toml")).unwrap();
        assert_eq!(ws_cfg, Some(crate::config::File::default()));
        // A second init names what is there and changes nothing.
        std::fs::write(ws.join("algorithms.yaml"), "mine").unwrap();
        let e = init(&ws, None).unwrap_err().to_string();
        assert!(
            e.contains("algorithms.yaml") && e.contains("datasets.yaml"),
            "{e}"
        );
        assert_eq!(std::fs::read(ws.join("algorithms.yaml")).unwrap(), b"mine");

        // A data root elsewhere: written into evalctl.toml, no data/.
        let other = tmp.path().join("other");
        let elsewhere = tmp.path().join("disk/data");
        init(&other, Some(&elsewhere)).expect("init");
        assert!(!other.join("data").exists());
        let f = crate::config::read_file(&other.join("evalctl.toml"))
            .unwrap()
            .unwrap();
        assert_eq!(f.data_root, Some(elsewhere));
    }
}
