//! The canonical layout's own files: `calibration.yaml` ([`Calibration`]) and
//! `sequence.json` ([`SequenceMeta`], with each source's [`SourceInfo`]), and
//! the version of the adapter that wrote them (see the module docs of
//! [`super`] for both schemas).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::manifest::datasets::{Camera, DatasetKind};

/// Provenance of one downloaded file, recorded in `sequence.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SourceInfo {
    pub file: String,
    pub url: Option<String>,
    pub urls: Vec<String>,
    pub sha256: String,
    pub size: u64,
    #[serde(default)]
    pub members: Vec<String>,
}

/// The canonical `calibration.yaml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    pub schema: u32,
    pub camera_model: String,
    pub width: u32,
    pub height: u32,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
    pub distortion_model: String,
    pub k1: f64,
    pub k2: f64,
    pub p1: f64,
    pub p2: f64,
    pub k3: f64,
    /// Kannala–Brandt's fourth coefficient; only with `distortion_model: equidistant`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k4: Option<f64>,
    pub fps: f64,
    pub depth_factor: Option<f64>,
    pub color: String,
}

impl Calibration {
    /// Build from a manifest camera; size and rate fall back to the given values.
    pub fn from_camera(c: &Camera, size: (u32, u32), fps: f64, color: &str) -> Self {
        Self {
            schema: 1,
            camera_model: "pinhole".into(),
            width: c.width.unwrap_or(size.0),
            height: c.height.unwrap_or(size.1),
            fx: c.fx,
            fy: c.fy,
            cx: c.cx,
            cy: c.cy,
            distortion_model: "radtan".into(),
            k1: c.k1,
            k2: c.k2,
            p1: c.p1,
            p2: c.p2,
            k3: c.k3,
            k4: None,
            fps: c.fps.unwrap_or(fps),
            depth_factor: c.depth_factor,
            color: color.into(),
        }
    }

    /// Read a `calibration.yaml` (errors carry line and column).
    pub fn load(path: &Path) -> Result<Self, crate::manifest::ManifestError> {
        crate::manifest::load_yaml(path)
    }

    /// The YAML text, with a comment naming the schema.
    pub fn to_yaml(&self) -> String {
        let depth = match self.depth_factor {
            Some(d) => format!("{d}"),
            None => "null".into(),
        };
        // k4 only exists for the equidistant model, so pinhole files stay byte-identical.
        let k4 = match self.k4 {
            Some(k) => format!("k4: {k}\n"),
            None => String::new(),
        };
        // Pinhole files keep their original header, byte for byte (run keys hash the file).
        let header = if self.k4.is_some() || self.camera_model == "equidistant" {
            "# evalctl canonical calibration (schema 1): intrinsics as published,\n\
             # equidistant (Kannala-Brandt) distortion k1 k2 k3 k4 (p1 = p2 = 0), depth_factor = depth PNG units per metre.\n"
        } else {
            "# evalctl canonical calibration (schema 1): pinhole intrinsics as published,\n\
             # radtan distortion in OpenCV order (k1 k2 p1 p2 k3), depth_factor = depth PNG units per metre.\n"
        };
        format!(
            "{header}schema: 1\ncamera_model: {}\nwidth: {}\nheight: {}\nfx: {}\nfy: {}\ncx: {}\ncy: {}\n\
             distortion_model: {}\nk1: {}\nk2: {}\np1: {}\np2: {}\nk3: {}\n{k4}fps: {}\ndepth_factor: {depth}\ncolor: {}\n",
            self.camera_model,
            self.width,
            self.height,
            self.fx,
            self.fy,
            self.cx,
            self.cy,
            self.distortion_model,
            self.k1,
            self.k2,
            self.p1,
            self.p2,
            self.k3,
            self.fps,
            self.color
        )
    }
}

/// The canonical `sequence.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceMeta {
    pub schema: u32,
    pub dataset: String,
    pub sequence: String,
    pub kind: DatasetKind,
    pub adapter_version: u32,
    pub tags: Vec<String>,
    pub source_url: Option<String>,
    pub sha256: String,
    pub sources: Vec<SourceInfo>,
    pub frames: usize,
    pub duration: f64,
    pub has_depth: bool,
    pub has_groundtruth: bool,
    pub groundtruth_frame: String,
    #[serde(default)]
    pub extrinsics: Option<serde_json::Value>,
    /// What the adapter states about units, quaternion order, frames and
    /// the conversions it did (the newer adapters; absent for the others).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub conventions: Option<serde_json::Value>,
    pub notes: Vec<String>,
}

impl SequenceMeta {
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow::anyhow!("cannot read {}: {e}", path.display()))?;
        serde_json::from_str(&text)
            .map_err(|e| anyhow::anyhow!("{}:{}:{}: {e}", path.display(), e.line(), e.column()))
    }
}

/// Bumped when an adapter's output changes; a sequence written by another
/// version is re-adapted by `fetch`.
pub fn adapter_version(kind: DatasetKind) -> u32 {
    match kind {
        DatasetKind::Tum => 1,
        DatasetKind::IclNuim => 1,
        DatasetKind::Euroc => 1,
        DatasetKind::Kitti => 1,
        DatasetKind::Local => 1,
        DatasetKind::Synthetic => 1,
        DatasetKind::TumVi => 1,
        DatasetKind::Eth3d => 1,
        DatasetKind::Bonn => 1,
        DatasetKind::SevenScenes => 1,
        DatasetKind::Replica => 1,
        DatasetKind::TartanAir => 1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calibration_round_trips_through_yaml() {
        let c = Calibration::from_camera(
            &Camera {
                fx: 481.2,
                fy: -480.0,
                cx: 319.5,
                cy: 239.5,
                depth_factor: Some(5000.0),
                ..Default::default()
            },
            (640, 480),
            30.0,
            "rgb",
        );
        let back: Calibration = crate::manifest::from_yaml_str(&c.to_yaml(), "c").expect("parse");
        assert_eq!(back, c);
        assert_eq!(back.fy, -480.0);
    }

    #[test]
    fn equidistant_calibration_carries_k4_and_pinhole_files_keep_their_bytes() {
        let pinhole = Calibration::from_camera(
            &Camera {
                fx: 500.0,
                fy: 500.0,
                cx: 320.0,
                cy: 240.0,
                ..Default::default()
            },
            (640, 480),
            30.0,
            "rgb",
        );
        let text = pinhole.to_yaml();
        assert!(!text.contains("k4"), "{text}");
        assert!(text.starts_with("# evalctl canonical calibration (schema 1): pinhole intrinsics as published,\n# radtan distortion in OpenCV order (k1 k2 p1 p2 k3)"));
        let fisheye = Calibration {
            camera_model: "equidistant".into(),
            distortion_model: "equidistant".into(),
            k1: 0.0034823894022493434,
            k2: 0.0007150348452162257,
            k3: -0.0020532361418706202,
            k4: Some(0.00020293673591811182),
            ..pinhole.clone()
        };
        let text = fisheye.to_yaml();
        assert!(
            text.contains("\nk3: -0.0020532361418706202\nk4: 0.00020293673591811182\nfps: 30\n"),
            "{text}"
        );
        let back: Calibration = crate::manifest::from_yaml_str(&text, "c").expect("parse");
        assert_eq!(back, fisheye);
        // A file without k4 (every calibration.yaml written before) still loads.
        let old: Calibration =
            crate::manifest::from_yaml_str(&pinhole.to_yaml(), "c").expect("parse");
        assert_eq!(old.k4, None);
    }
}
