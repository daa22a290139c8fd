//! `evalctl datasets add`: a sequence folder on disk made a dataset of the
//! user manifest (datasets.local.yaml beside the shipped one), after the
//! adapter of its layout has read it into a throw-away output.

use std::path::PathBuf;

use anyhow::{bail, Context};

use crate::manifest::datasets::{
    user_manifest_path, Camera, Dataset, DatasetKind, DatasetsManifest, Sequence,
};

/// What `datasets add` adds.
#[derive(Debug, Clone)]
pub struct AddRequest {
    /// The shipped dataset manifest (the user manifest is written beside it).
    pub manifest: PathBuf,
    /// Name of the new dataset.
    pub name: String,
    /// The sequence folder.
    pub path: PathBuf,
    /// Its layout.
    pub kind: DatasetKind,
    /// Sequence name (default: the folder's name).
    pub sequence: Option<String>,
    /// Intrinsics `fx,fy,cx,cy[,k1,k2,p1,p2,k3]`.
    pub camera: Option<String>,
    /// Frame rate in Hz (with `camera`).
    pub fps: Option<f64>,
}

/// `fx,fy,cx,cy[,k1,k2,p1,p2,k3]` → a manifest camera.
fn parse_camera(text: &str, fps: Option<f64>) -> anyhow::Result<Camera> {
    let v: Vec<f64> = text
        .split(',')
        .map(|t| {
            let t = t.trim();
            t.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| anyhow::anyhow!("--camera: `{t}` is not a finite number"))
        })
        .collect::<anyhow::Result<_>>()?;
    if v.len() != 4 && v.len() != 9 {
        bail!(
            "--camera takes fx,fy,cx,cy or fx,fy,cx,cy,k1,k2,p1,p2,k3 (4 or 9 numbers), got {}",
            v.len()
        );
    }
    if let Some(f) = fps {
        if !(f.is_finite() && f > 0.0) {
            bail!("--fps must be a positive number of frames per second, got {f}");
        }
    }
    let k = |i: usize| v.get(i).copied().unwrap_or(0.0);
    Ok(Camera {
        fx: v[0],
        fy: v[1],
        cx: v[2],
        cy: v[3],
        k1: k(4),
        k2: k(5),
        p1: k(6),
        p2: k(7),
        k3: k(8),
        fps,
        ..Camera::default()
    })
}

/// Check the folder of `a` with the adapter of its layout, write the entry
/// into the user manifest beside `a.manifest` and print the `evalctl run`
/// line.
pub fn add(a: &AddRequest) -> anyhow::Result<()> {
    let shipped = &a.manifest;
    let user_path = user_manifest_path(shipped);
    // The working directory's own manifest (never the built-in tree in the
    // cache: the user manifest is written beside it).
    let all = DatasetsManifest::load(shipped)?;
    if all.knows(&a.name) {
        let owner = match all.origin(&all.canonical_name(&a.name)) {
            crate::manifest::Origin::Builtin => "evalctl's built-in datasets.yaml".to_string(),
            crate::manifest::Origin::Local => user_path.display().to_string(),
            _ => shipped.display().to_string(),
        };
        bail!(
            "dataset `{}` already exists in {owner}: choose another name (names may not collide)",
            a.name,
        );
    }
    let folder =
        std::fs::canonicalize(&a.path).with_context(|| format!("--path {}", a.path.display()))?;
    if !folder.is_dir() {
        bail!("--path {}: not a folder", folder.display());
    }
    let seq_name = match &a.sequence {
        Some(s) => s.clone(),
        None => folder
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
    };
    let camera = a
        .camera
        .as_deref()
        .map(|c| parse_camera(c, a.fps))
        .transpose()?;
    let mut cameras = std::collections::BTreeMap::new();
    if let Some(c) = camera {
        cameras.insert(a.name.clone(), c);
    }
    let dataset = Dataset {
        kind: a.kind,
        aliases: Vec::new(),
        description: Some(format!(
            "added by `evalctl datasets add` from {}",
            folder.display()
        )),
        licence: None,
        homepage: None,
        archives: Default::default(),
        sequences: vec![Sequence {
            name: seq_name.clone(),
            camera: (!cameras.is_empty()).then(|| a.name.clone()),
            tags: vec!["user".into()],
            path: Some(folder.clone()),
            ..Sequence::default()
        }],
        cameras,
    };
    // The user manifest as it is on disk (not merged), plus the new entry.
    let mut user = if user_path.is_file() {
        DatasetsManifest::load_one(&user_path)?
    } else {
        DatasetsManifest {
            extends: None,
            datasets: Default::default(),
            source_path: Some(user_path.clone()),
            origins: Default::default(),
        }
    };
    user.datasets.insert(a.name.clone(), dataset);
    user.validate(&user_path.display().to_string())?;
    let d = &user.datasets[&a.name];
    // The adapter of the layout checks the folder (into a throw-away output).
    let scratch = tempfile::tempdir().context("cannot create a temporary folder")?;
    let out = scratch.path().join("out");
    std::fs::create_dir_all(&out)?;
    let meta =
        crate::adapt::adapt_folder(&a.name, d, &d.sequences[0], &folder, scratch.path(), &out)
            .with_context(|| {
                format!(
                    "{} is not a usable `{}` sequence folder",
                    folder.display(),
                    d.kind.as_str()
                )
            })?;
    let text = format!(
        "# {}: your own sequences, written by `evalctl datasets add` (schema: the\n\
         # comments of {}), read together with it; names may not collide.\n{}",
        user_path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        shipped.display(),
        user.to_yaml()?
    );
    crate::fsutil::write_atomic(&user_path, text.as_bytes())
        .with_context(|| format!("cannot write {}", user_path.display()))?;
    println!(
        "added {}/{} ({} frames, {:.1} s, ground truth: {}, depth: {}) to {}",
        a.name,
        seq_name,
        meta.frames,
        meta.duration,
        if meta.has_groundtruth { "yes" } else { "no" },
        if meta.has_depth { "yes" } else { "no" },
        user_path.display()
    );
    let dir = shipped.parent().filter(|p| !p.as_os_str().is_empty());
    let manifest_arg = match dir {
        Some(d) => format!(" --manifest {}", d.join("algorithms.yaml").display()),
        None => String::new(),
    };
    println!(
        "run it with:\n  evalctl run --algo orb_slam3_mono --dataset {} --sequence {seq_name}{manifest_arg}",
        a.name
    );
    Ok(())
}
