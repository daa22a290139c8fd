//! Table-driven tests: every row of the fr1/xyz fixture's reference table
//! (evo 1.38.1 and the TUM benchmark scripts on real TUM fr1/xyz runs) that our
//! options can express is recomputed and compared to 1e-6 relative, including
//! the rotation, translation and scale of the alignment. The command lines are
//! parsed from the table itself, so a new row is a new test case.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::ape::ape;
use super::rpe::{rpe, tum_fixed_delta, DeltaUnit, RpeOptions};
use super::{prepare, prepare_owned, Plane, PoseRelation, PrepareOptions};
use crate::io::tum;
use crate::register::align::{AlignMode, AlignWindow};
use crate::register::Sim3;
use crate::stats::Statistics;
use crate::sync::{SyncMethod, SyncOptions};
use crate::track::Track;

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/tum_fr1_xyz")
}

fn load(name: &str) -> Track {
    tum::read(&data_dir().join(name))
        .unwrap_or_else(|e| panic!("fixture {name}: {e}"))
        .track
}

/// Relative comparison with an absolute floor for values near 0 (min errors
/// like 2.2e-16 are rounding noise in both implementations).
fn close(got: f64, want: f64, what: &str, id: &str) {
    let tol = 1e-6 * want.abs().max(1e-9);
    let tol = if want.abs() < 1e-12 { 1e-12 } else { tol };
    assert!(
        (got - want).abs() <= tol,
        "{id}: {what} = {got:.12e}, reference {want:.12e} (rel. diff {:.2e})",
        (got - want).abs() / want.abs().max(1e-300)
    );
}

/// The reference's printed figures have 9 significant digits: compare to
/// 1e-6 relative, which their rounding allows.
#[allow(clippy::needless_range_loop)]
fn check_stats(s: &Statistics, row: &[f64], id: &str) {
    let names = ["rmse", "mean", "median", "std", "min", "max", "sse"];
    let vals = [s.rmse, s.mean, s.median, s.std, s.min, s.max, s.sse];
    for k in 0..7 {
        if k < row.len() {
            close(vals[k], row[k], names[k], id);
        }
    }
}

fn cells(line: &str) -> Vec<String> {
    line.trim()
        .trim_matches('|')
        .split('|')
        .map(|c| c.trim().to_string())
        .collect()
}

struct Row {
    id: String,
    cmd: String,
    n: usize,
    stats: Vec<f64>,
}

/// Parse the reference table's sections: (evo/TUM rows, alignment rows, rpg rows).
type Tables = (Vec<Row>, HashMap<String, Vec<String>>, Vec<Vec<String>>);

fn reference() -> Tables {
    let text = std::fs::read_to_string(data_dir().join("REFERENCE.md")).expect("REFERENCE.md");
    let mut rows = Vec::new();
    let mut align = HashMap::new();
    let mut rpg = Vec::new();
    let mut section = "";
    for line in text.lines() {
        if !line.starts_with('|') {
            continue;
        }
        let c = cells(line);
        if c[0] == "id" {
            section = match c.get(1).map(String::as_str) {
                Some("command") => "stats",
                Some("CLI") => "tum",
                Some("scale s") => "align",
                Some("align") => "rpg",
                _ => "",
            };
            continue;
        }
        match section {
            "stats" | "tum" => {
                let nums: Vec<f64> = c[3..10]
                    .iter()
                    .map(|v| v.parse().unwrap_or(f64::NAN))
                    .collect();
                let row = Row {
                    id: c[0].clone(),
                    cmd: c[1].trim_matches('`').to_string(),
                    n: c[2].parse().expect("count"),
                    stats: nums,
                };
                // The TUM table appears twice; keep the first.
                if !rows.iter().any(|r: &Row| r.id == row.id) {
                    rows.push(row);
                }
                // TUM rows carry a rotation rmse in the last column.
                if let (Some(rot), "tum") = (c.get(9), section) {
                    if rot != "-" {
                        align.insert(format!("{}#rot", c[0]), vec![rot.clone()]);
                    }
                }
            }
            "align" => {
                align.insert(c[0].clone(), c[1..].to_vec());
            }
            "rpg" => rpg.push(c),
            _ => {}
        }
    }
    (rows, align, rpg)
}

/// Options parsed from an evo command line.
struct EvoCase {
    est: String,
    is_rpe: bool,
    prep: PrepareOptions,
    relation: PoseRelation,
    rpe: RpeOptions,
}

fn parse_evo(cmd: &str) -> Result<EvoCase, String> {
    let toks: Vec<&str> = cmd.split_whitespace().collect();
    let is_rpe = toks[0] == "evo_rpe";
    let mut c = EvoCase {
        est: toks[3].to_string(),
        is_rpe,
        prep: PrepareOptions::default(),
        relation: PoseRelation::Trans,
        rpe: RpeOptions::default(),
    };
    let (mut align, mut scale, mut origin) = (false, false, false);
    let mut i = 4;
    while i < toks.len() {
        let arg = || toks.get(i + 1).copied().ok_or("missing value");
        match toks[i] {
            "-a" => align = true,
            "-s" => scale = true,
            "-as" => {
                align = true;
                scale = true
            }
            "--align_origin" => origin = true,
            "--n_to_align" => {
                c.prep.align_window = AlignWindow::FirstN(arg()?.parse().map_err(|_| "n")?);
                i += 1
            }
            "--t_max_diff" => {
                c.prep.sync.max_diff = arg()?.parse().map_err(|_| "max diff")?;
                i += 1
            }
            "--t_offset" => {
                c.prep.sync.offset = arg()?.parse().map_err(|_| "offset")?;
                i += 1
            }
            "--t_start" => {
                c.prep.t_start = Some(arg()?.parse().map_err(|_| "t_start")?);
                i += 1
            }
            "--t_end" => {
                c.prep.t_end = Some(arg()?.parse().map_err(|_| "t_end")?);
                i += 1
            }
            "--sync_method" => {
                if arg()? != "interpolation" {
                    return Err("sync method".into());
                }
                c.prep.sync.method = SyncMethod::Interpolate;
                // evo interpolates across any gap; we drop estimate poses inside a
                // ground-truth gap longer than max_gap (default 4× the median
                // interval = 0.04 s). fr1/xyz's ground truth has one 0.1101 s gap
                // (1305031108.8357 → .9458): with the default,
                // ape_fr1drift_se3_interp_tmaxdiff0.02 loses the estimate pose in it
                // (785 instead of 786 pairs), so evo's rows run with no gap limit;
                // through the CLI that row needs --max-gap ≥ 0.111 (tests/analysis.rs).
                c.prep.sync.max_gap = Some(f64::INFINITY);
                i += 1
            }
            "--project_to_plane" => {
                c.prep.project = Some(match arg()? {
                    "xy" => Plane::Xy,
                    "xz" => Plane::Xz,
                    _ => Plane::Yz,
                });
                i += 1
            }
            "-r" => {
                c.relation = match arg()? {
                    "trans_part" => PoseRelation::Trans,
                    "point_distance" => PoseRelation::PointDistance,
                    "rot_part" => PoseRelation::Rot,
                    "full" => PoseRelation::Full,
                    "angle_deg" => PoseRelation::AngleDeg,
                    "angle_rad" => PoseRelation::AngleRad,
                    other => return Err(format!("relation {other}")),
                };
                i += 1
            }
            "--delta" => {
                c.rpe.delta = arg()?.parse().map_err(|_| "delta")?;
                i += 1
            }
            "--delta_unit" => {
                c.rpe.unit = match arg()? {
                    "f" => DeltaUnit::Frames,
                    "m" => DeltaUnit::Meters,
                    "d" => DeltaUnit::Degrees,
                    "r" => DeltaUnit::Radians,
                    other => return Err(format!("unit {other}")),
                };
                i += 1
            }
            "--all_pairs" => c.rpe.all_pairs = true,
            "--pairs_from_reference" => c.rpe.pairs_from_reference = true,
            other => return Err(format!("unknown flag {other}")),
        }
        i += 1;
    }
    c.prep.align = match (align, scale, origin) {
        (_, _, true) => AlignMode::Origin,
        (true, true, _) => AlignMode::Sim3,
        (true, false, _) => AlignMode::Se3,
        (false, true, _) => AlignMode::Scale,
        _ => AlignMode::None,
    };
    c.rpe.relation = c.relation;
    Ok(c)
}

#[allow(clippy::needless_range_loop)]
fn check_alignment(tf: &Sim3, mode: AlignMode, cols: &[String], id: &str) {
    let scale: f64 = cols[0].parse().expect("scale");
    let angle: f64 = cols[1].parse().expect("angle");
    let t: Vec<f64> = cols[2]
        .split_whitespace()
        .map(|v| v.parse().expect("t"))
        .collect();
    let r: Vec<f64> = cols[3]
        .split(|c: char| c == ';' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(|v| v.parse().expect("R"))
        .collect();
    close(tf.scale, scale, "scale", id);
    if mode == AlignMode::Scale {
        // evo prints the Umeyama R, t it computed but applies only the scale.
        return;
    }
    close(tf.angle_deg(), angle, "rotation angle", id);
    for k in 0..3 {
        // printed with 9 decimals: absolute 1e-8 (t) is the best they allow.
        assert!(
            (tf.translation[k] - t[k]).abs() < 2e-9 + 1e-6 * t[k].abs(),
            "{id}: t[{k}]"
        );
    }
    let m = tf.rotation_matrix();
    for a in 0..3 {
        for b in 0..3 {
            assert!(
                (m[(a, b)] - r[3 * a + b]).abs() < 2e-9 + 1e-6 * r[3 * a + b].abs(),
                "{id}: R[{a}{b}] = {} vs {}",
                m[(a, b)],
                r[3 * a + b]
            );
        }
    }
}

/// Rows that cannot be expressed, with the reason (asserted, so the list stays true).
const NOT_EXPRESSIBLE: &[(&str, &str)] = &[(
    "rpe_fr1drift_allpairs_random10000",
    "evaluate_rpe.py without --fixed_delta samples 10000 random pairs (Python's random, seed 0)",
)];

#[test]
fn reference_rows_are_reproduced() {
    let (rows, align, rpg) = reference();
    let gt = load("groundtruth.txt");
    let mut checked = 0;
    let mut skipped = Vec::new();
    for row in &rows {
        let cmd = row.cmd.as_str();
        if cmd.starts_with("evo_") {
            let c =
                parse_evo(cmd).unwrap_or_else(|e| panic!("{}: cannot parse {cmd}: {e}", row.id));
            let est = load(&c.est);
            // The owned variant (what evalctl uses); TUM rows below use `prepare`.
            let p = prepare_owned(gt.clone(), est, &c.prep)
                .unwrap_or_else(|e| panic!("{}: {e}", row.id));
            let s = if c.is_rpe {
                rpe(&p.association, &c.rpe).expect("rpe").0.stats
            } else {
                assert_eq!(p.association.len(), row.n, "{}: matched", row.id);
                ape(&p.association, c.relation).expect("ape").stats
            };
            assert_eq!(s.n, row.n, "{}: count", row.id);
            check_stats(&s, &row.stats, &row.id);
            if let Some(cols) = align.get(&row.id) {
                check_alignment(&p.alignment, c.prep.align, cols, &row.id);
            }
            checked += 1;
        } else if cmd.starts_with("python evaluate_ate.py") {
            let toks: Vec<&str> = cmd.split_whitespace().collect();
            let val = |flag: &str| -> f64 {
                let k = toks.iter().position(|t| *t == flag).expect("flag");
                toks[k + 1].parse().expect("number")
            };
            let est = load(toks[3]);
            let prep = PrepareOptions {
                sync: SyncOptions {
                    method: SyncMethod::OneToOne,
                    max_diff: val("--max_difference"),
                    offset: val("--offset"),
                    max_gap: None,
                },
                align: AlignMode::Se3,
                ..Default::default()
            };
            let p = prepare(&gt, &est, &prep).expect("prepare");
            assert_eq!(p.association.len(), row.n, "{}: pairs", row.id);
            check_stats(
                &ape(&p.association, PoseRelation::Trans).expect("ape").stats,
                &row.stats[..6],
                &row.id,
            );
            checked += 1;
        } else if cmd.contains("evaluate_rpe.py") && cmd.contains("--fixed_delta") {
            let toks: Vec<&str> = cmd.split_whitespace().collect();
            let val = |flag: &str| -> &str {
                let k = toks.iter().position(|t| *t == flag).expect("flag");
                toks[k + 1]
            };
            let unit = match val("--delta_unit") {
                "s" => DeltaUnit::Seconds,
                "f" => DeltaUnit::Frames,
                "m" => DeltaUnit::Meters,
                "deg" => DeltaUnit::Degrees,
                _ => DeltaUnit::Radians,
            };
            let est = load(toks[3]);
            let r = tum_fixed_delta(
                &gt,
                &est,
                val("--delta").parse().expect("delta"),
                unit,
                val("--offset").parse().expect("offset"),
                val("--scale").parse().expect("scale"),
            )
            .expect("tum rpe");
            assert_eq!(r.trans.stats.n, row.n, "{}: pairs", row.id);
            check_stats(&r.trans.stats, &row.stats[..6], &row.id);
            let rot: f64 = align[&format!("{}#rot", row.id)][0].parse().expect("rot");
            close(r.rot.stats.rmse.to_degrees(), rot, "rot rmse deg", &row.id);
            checked += 1;
        } else {
            skipped.push(row.id.clone());
        }
    }
    // The rpg_trajectory_evaluation rows: ATE translation with the TUM
    // one-to-one association (max diff 0.02); only the posyaw row is new.
    for c in &rpg {
        let mode = match c[1].as_str() {
            "se3" => AlignMode::Se3,
            "sim3" => AlignMode::Sim3,
            "posyaw" => AlignMode::PosYaw,
            _ => AlignMode::None,
        };
        let prep = PrepareOptions {
            sync: SyncOptions {
                method: SyncMethod::OneToOne,
                max_diff: 0.02,
                ..Default::default()
            },
            align: mode,
            ..Default::default()
        };
        let p = prepare(&gt, &load("rgbdslam_drift.txt"), &prep).expect("prepare");
        let n: usize = c[2].parse().expect("n");
        assert_eq!(p.association.len(), n, "{}", c[0]);
        let s = ape(&p.association, PoseRelation::Trans).expect("ape").stats;
        let want: Vec<f64> = c[3..6].iter().map(|v| v.parse().expect("num")).collect();
        close(s.rmse, want[0], "rmse", &c[0]);
        close(s.mean, want[1], "mean", &c[0]);
        close(s.median, want[2], "median", &c[0]);
        close(
            p.alignment.scale,
            c[7].parse().expect("scale"),
            "scale",
            &c[0],
        );
        checked += 1;
    }
    let expected_skips: Vec<String> = NOT_EXPRESSIBLE
        .iter()
        .map(|(id, _)| id.to_string())
        .collect();
    assert_eq!(skipped, expected_skips);
    assert_eq!(checked + skipped.len(), rows.len() + rpg.len());
    assert!(checked >= 69, "only {checked} rows checked");
}

/// `--project_to_plane xz|yz` with rotation errors: not in the reference table;
/// measured here with evo 1.38.1 (`main_ape.ape(..., align=True,
/// project_to_plane=Plane("xz"))` on the same files), full precision.
#[test]
fn projection_to_other_planes_matches_evo() {
    let gt = load("groundtruth.txt");
    let est = load("rgbdslam_drift.txt");
    let cases = [
        (
            Plane::Xz,
            PoseRelation::AngleDeg,
            [1.137640185410586, 1.06712141057053, 2.2584005172086052],
        ),
        (
            Plane::Xz,
            PoseRelation::Trans,
            [
                0.011116949813381065,
                0.008520442369263772,
                0.029885317981157955,
            ],
        ),
        (
            Plane::Yz,
            PoseRelation::AngleDeg,
            [1.1327705236641303, 1.0008327122740879, 2.6199909777335333],
        ),
        (
            Plane::Yz,
            PoseRelation::Trans,
            [
                0.009019409712861172,
                0.006821364617280675,
                0.031247707481881753,
            ],
        ),
    ];
    for (plane, rel, want) in cases {
        let opts = PrepareOptions {
            align: AlignMode::Se3,
            project: Some(plane),
            ..Default::default()
        };
        let p = prepare(&gt, &est, &opts).expect("prepare");
        let s = ape(&p.association, rel).expect("ape").stats;
        let id = format!("{plane:?} {rel:?}");
        close(s.rmse, want[0], "rmse", &id);
        close(s.median, want[1], "median", &id);
        close(s.max, want[2], "max", &id);
    }
}

/// `--robust ls` is plain least squares: the same Sim3 as `--align sim3`
/// (wiring of the robust presets into `prepare`); LS* refits after dropping
/// the pairs beyond its fence, so its transform differs.
#[test]
fn robust_presets_are_wired_into_prepare() {
    use crate::register::presets::Preset;
    let gt = load("groundtruth.txt");
    let est = load("rgbdslam_drift.txt");
    let plain = PrepareOptions {
        align: AlignMode::Sim3,
        ..Default::default()
    };
    let ls = PrepareOptions {
        robust: Some(Preset::Ls),
        ..plain
    };
    let a = prepare(&gt, &est, &plain).expect("plain").alignment;
    let b = prepare(&gt, &est, &ls).expect("ls").alignment;
    assert!((a.scale - b.scale).abs() < 1e-12);
    assert!(a.rotation.angle_to(&b.rotation) < 1e-12);
    assert!((a.translation - b.translation).norm() < 1e-12);
    let star = PrepareOptions {
        robust: Some(Preset::LsStar),
        ..plain
    };
    let c = prepare(&gt, &est, &star).expect("ls*").alignment;
    assert!(
        c.rotation.angle_to(&a.rotation) > 0.0,
        "LS* refits on a subset"
    );
}
