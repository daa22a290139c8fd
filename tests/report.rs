//! End-to-end tests: report, plot and nightly (drive the real `evalctl` binary).
//!
//! The fixture batch is a results tree written with the store's own types
//! (`RunRecord`, `Metrics`) so it cannot drift from what `evalctl run` writes:
//! 2 sequences × 3 algorithms × 3 trials (the demo's trial count), seeded metric
//! values, and failures in several states. Every number of the report is checked
//! against the `metrics.json` file it came from; the HTML is opened in headless
//! Chromium (Debian's `chromium`, installed by `.ci/setup.d/40-chromium.sh`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use evalctl::manifest::algorithms::Alignment;
use evalctl::store::{ErrorStats, Metrics, RunRecord, RunState};
use rand::{Rng, SeedableRng};
use serde_json::Value;

use crate::support::bin::{evalctl_in, interrupt, run_evalctl, wait_until};
use crate::support::chromium;
use crate::support::files::write_executable;
use crate::support::results as results_fixture;
use crate::support::sequence::{write_sinusoid_sequence, Z_LIKE_XY};

fn stats(rng: &mut impl Rng, scale: f64) -> ErrorStats {
    let rmse = scale * rng.random_range(0.8..1.2);
    ErrorStats {
        n: 300,
        rmse,
        mean: 0.9 * rmse,
        median: 0.85 * rmse,
        std: 0.3 * rmse,
        min: 0.01 * rmse,
        max: 2.5 * rmse,
        sse: 300.0 * rmse * rmse,
    }
}

/// What one fixture run ends as.
#[derive(Clone, Copy)]
enum Outcome {
    Analysed { ate: f64 },
    Failed(RunState),
}

/// Write one run directory with the store's types; returns its directory.
fn write_run(
    root: &Path,
    seq: &str,
    algo: &str,
    trial: u32,
    outcome: Outcome,
    rng: &mut impl Rng,
) -> PathBuf {
    let key = format!("{algo}-{seq}-{trial}-{:08x}", rng.random::<u32>());
    let spec = results_fixture::synth_run_spec(
        algo,
        seq,
        trial,
        &root.join("data").join(seq),
        10.0,
        Alignment::Sim3,
    );
    let mut rec = RunRecord::planned(key.clone(), spec, "local");
    let dir = evalctl::store::run_dir(root, "synth", seq, algo, &key);
    match outcome {
        Outcome::Failed(state) => {
            rec.state = state;
            rec.message = Some(format!("fixture {}", state.as_str()));
        }
        Outcome::Analysed { ate } => {
            rec.state = RunState::Analysed;
            rec.execution_state = Some(RunState::Succeeded);
            let m1: f64 = rng.random_range(0.85..1.0);
            let m3: f64 = (5.0 - 20.0 * ate).clamp(0.0, 5.0) * rng.random_range(0.9..1.0);
            let m = Metrics {
                algorithm: algo.into(),
                dataset: "synth".into(),
                sequence: seq.into(),
                trial,
                run_key: key.clone(),
                alignment: "sim3".into(),
                u1: 0.01,
                u2: 0.1,
                n_groundtruth: 300,
                n_estimate: (300.0 * m1) as usize,
                n_matched: (300.0 * m1) as usize,
                counted: None,
                m1: Some(m1),
                m2_u1: Some(rng.random_range(0.0..0.5)),
                m2_u2: Some(rng.random_range(0.5..1.0)),
                m3: Some(m3),
                m3_star: Some(m3 / m1),
                m4: Some(ate * 0.9),
                m5: Some(rng.random_range(0.0..1.0)),
                // One trial in three never converges (m6 null).
                m6: Some((trial != 1).then(|| rng.random_range(0.5..3.0))),
                ate: Some(stats(rng, ate)),
                rpe: Some(stats(rng, ate / 4.0)),
                path_length: Some(5.75),
                registration: None,
                offset: None,
                keyframes: None,
            };
            evalctl::fsutil::write_json_atomic(&dir.join("analysis/metrics.json"), &m)
                .expect("write metrics");
        }
    }
    rec.save(&dir).expect("write run.json");
    dir
}

/// The fixture batch: `good` (ATE ~1 cm), `noisy` (ATE ~5 cm, or ~15 cm when
/// `degraded`), `fragile` (one trial per sequence analysed, the others timed out or
/// crashed), plus `dead` on seq_b only (every trial crashed).
fn write_batch(root: &Path, seed: u64, degraded: bool) -> Vec<PathBuf> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut dirs = Vec::new();
    for seq in ["seq_a", "seq_b"] {
        for trial in 0..3 {
            let noisy = if degraded { 0.15 } else { 0.05 };
            for (algo, outcome) in [
                ("good", Outcome::Analysed { ate: 0.01 }),
                ("noisy", Outcome::Analysed { ate: noisy }),
                (
                    "fragile",
                    match trial {
                        0 => Outcome::Analysed { ate: 0.03 },
                        1 => Outcome::Failed(RunState::TimedOut),
                        _ => Outcome::Failed(RunState::Crashed),
                    },
                ),
            ] {
                dirs.push(write_run(root, seq, algo, trial, outcome, &mut rng));
            }
            if seq == "seq_b" {
                dirs.push(write_run(
                    root,
                    seq,
                    "dead",
                    trial,
                    Outcome::Failed(RunState::Crashed),
                    &mut rng,
                ));
            }
        }
    }
    dirs
}

fn metrics_files(dirs: &[PathBuf]) -> BTreeMap<String, Value> {
    dirs.iter()
        .filter_map(|d| {
            let text = std::fs::read_to_string(d.join("analysis/metrics.json")).ok()?;
            let v: Value = serde_json::from_str(&text).expect("metrics json");
            Some((v["run_key"].as_str().expect("key").to_string(), v))
        })
        .collect()
}

/// A metric's value in a metrics.json value, as the report defines its columns.
fn metric(v: &Value, key: &str) -> Option<f64> {
    match key {
        "ate_rmse" => v["ate"]["rmse"].as_f64(),
        "kf_ate_rmse" => v["keyframes"]["ate"]["rmse"].as_f64(),
        "rpe_rmse" => v["rpe"]["rmse"].as_f64(),
        k => v.get(k).and_then(Value::as_f64),
    }
}

const KEYS: [&str; 10] = [
    "m1", "m2_u1", "m2_u2", "m3", "m3_star", "m4", "m5", "m6", "ate_rmse", "rpe_rmse",
];

fn median_min_max(mut v: Vec<f64>) -> Option<(f64, f64, f64)> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    let med = if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    };
    Some((med, v[0], v[n - 1]))
}

/// Attribute `name="…"` inside one tag's text.
fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let pat = format!(" {name}=\"");
    let start = tag.find(&pat)? + pat.len();
    let end = tag[start..].find('"')? + start;
    Some(&tag[start..end])
}

/// Rows of an HTML document: (the `<tr …>` tag, the `<td …>` tags of the row).
fn rows(html: &str) -> Vec<(String, Vec<String>)> {
    html.split("<tr")
        .skip(1)
        .map(|chunk| {
            let row = chunk.split("</tr>").next().unwrap_or("");
            let tag = format!("<tr{}", &row[..row.find('>').unwrap_or(0)]);
            let tds = row
                .split("<td")
                .skip(1)
                .map(|td| format!("<td{}", &td[..td.find('>').unwrap_or(0)]))
                .collect();
            (tag, tds)
        })
        .collect()
}

fn generate(root: &Path) -> PathBuf {
    let out = run_evalctl(&[
        "report",
        "--results",
        root.to_str().expect("utf8"),
        "--name",
        "batch",
    ]);
    assert!(
        out.status.success(),
        "report failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dir = root.join("reports/batch");
    // For looking at the page by hand: REPORT_TEST_KEEP=/some/dir keeps a copy.
    if let Ok(keep) = std::env::var("REPORT_TEST_KEEP") {
        let _ = Command::new("cp").arg("-r").arg(&dir).arg(&keep).status();
    }
    dir
}

#[test]
fn every_number_in_the_report_equals_its_metrics_json() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path().join("results");
    let dirs = write_batch(&root, 7, false);
    let files = metrics_files(&dirs);
    assert_eq!(files.len(), 2 * (3 + 3 + 1));
    let dir = generate(&root);
    for f in [
        "report.md",
        "report.csv",
        "runs.csv",
        "report.json",
        "report.tex",
        "report.html",
        "charts/synth-ate_box.png",
        "charts/synth-ate_box.svg",
        "charts/synth-m3_bar.png",
        "charts/synth-m3_bar.svg",
    ] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }

    // report.json: every run with its metrics, byte-for-byte the same values.
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).expect("read"))
            .expect("report json");
    let runs = json["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), dirs.len(), "failures are not dropped");
    for r in runs {
        let key = r["run_key"].as_str().expect("key");
        match files.get(key) {
            Some(m) => assert_eq!(&r["metrics"], m, "run {key}"),
            None => {
                assert!(r["metrics"].is_null());
                let s = r["state"].as_str().expect("state");
                assert!(s == "timed_out" || s == "crashed", "{key}: {s}");
            }
        }
    }

    // Cells: median / min / max recomputed from the metrics.json files.
    let by_cell = |seq: Option<&str>, algo: &str| -> Vec<&Value> {
        files
            .values()
            .filter(|m| {
                m["algorithm"] == algo && seq.is_none_or(|s| m["sequence"].as_str() == Some(s))
            })
            .collect()
    };
    let tables = json["tables"].as_array().expect("tables");
    assert_eq!(tables.len(), 3, "seq_a, seq_b, dataset-wide");
    let mut checked = 0;
    for t in tables {
        let seq = t["sequence"].as_str();
        let cells = t["cells"].as_array().expect("cells");
        // Ranked by median M3, failures last and unranked.
        let m3s: Vec<Option<f64>> = cells
            .iter()
            .map(|c| c["metrics"]["m3"]["median"].as_f64())
            .collect();
        for w in m3s.windows(2) {
            match (w[0], w[1]) {
                (Some(a), Some(b)) => assert!(a >= b, "ranked by M3: {m3s:?}"),
                (None, Some(_)) => panic!("a failed cell above a ranked one: {m3s:?}"),
                _ => {}
            }
        }
        for c in cells {
            let algo = c["algorithm"].as_str().expect("algo");
            let ms = by_cell(seq, algo);
            assert_eq!(c["analysed"].as_u64(), Some(ms.len() as u64));
            for key in KEYS {
                let vals: Vec<f64> = ms.iter().filter_map(|m| metric(m, key)).collect();
                match median_min_max(vals) {
                    Some((med, lo, hi)) => {
                        let s = &c["metrics"][key];
                        assert_eq!(s["median"].as_f64(), Some(med), "{seq:?}/{algo}/{key}");
                        assert_eq!(s["min"].as_f64(), Some(lo));
                        assert_eq!(s["max"].as_f64(), Some(hi));
                        checked += 1;
                    }
                    None => assert!(c["metrics"].get(key).is_none(), "{algo}/{key}"),
                }
            }
            if algo == "dead" {
                assert!(c["rank"].is_null());
                assert_eq!(c["states"]["crashed"], 3);
            }
            if algo == "fragile" && seq.is_some() {
                assert_eq!(c["states"]["timed_out"], 1);
                assert_eq!(c["states"]["crashed"], 1);
                assert_eq!(c["states"]["analysed"], 1);
            }
        }
    }
    assert!(checked > 80, "{checked} summaries checked");
    let seq_a = &tables[0];
    assert_eq!(seq_a["sequence"], "seq_a");
    assert_eq!(seq_a["cells"][0]["algorithm"], "good", "best M3 first");
    assert_eq!(seq_a["cells"][0]["rank"], 1);

    // report.html: the same numbers in the data attributes.
    let html = std::fs::read_to_string(dir.join("report.html")).expect("html");
    let mut run_rows = 0;
    let mut cell_rows = 0;
    for (tr, tds) in rows(&html) {
        if let Some(key) = attr(&tr, "data-run-key") {
            run_rows += 1;
            for td in &tds {
                let Some(mk) = attr(td, "data-metric") else {
                    continue;
                };
                let want = files.get(key).and_then(|m| metric(m, mk));
                let got = attr(td, "data-v").map(|v| v.parse::<f64>().expect("number"));
                assert_eq!(got, want, "html run {key} {mk}");
            }
        } else if let (Some(seq), Some(algo)) =
            (attr(&tr, "data-sequence"), attr(&tr, "data-algorithm"))
        {
            if attr(&tr, "data-regressions").is_some() {
                continue;
            }
            cell_rows += 1;
            let ms = by_cell((seq != "*").then_some(seq), algo);
            for td in &tds {
                let Some(mk) = attr(td, "data-metric") else {
                    continue;
                };
                let want = median_min_max(ms.iter().filter_map(|m| metric(m, mk)).collect());
                let got = attr(td, "data-v").map(|_| {
                    let p = |a: &str| attr(td, a).expect(a).parse::<f64>().expect("number");
                    (p("data-v"), p("data-min"), p("data-max"))
                });
                assert_eq!(got, want, "html cell {seq}/{algo}/{mk}");
            }
        }
    }
    assert_eq!(run_rows, dirs.len());
    assert_eq!(
        cell_rows,
        3 + 4 + 4,
        "seq_a: 3 algorithms, seq_b and all: 4"
    );
    assert!(html.contains("timed_out ×1") && html.contains("crashed ×3"));

    // report.csv: full-precision medians.
    let csv = std::fs::read_to_string(dir.join("report.csv")).expect("csv");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let seq = f[col("sequence")];
        let ms = by_cell((seq != "*").then_some(seq), f[col("algorithm")]);
        let want = median_min_max(ms.iter().filter_map(|m| metric(m, "m3")).collect());
        let got = f[col("m3_median")].parse::<f64>().ok();
        assert_eq!(got, want.map(|w| w.0), "csv {line}");
    }

    // Markdown and LaTeX: every algorithm of every table, failures with their state.
    let md = std::fs::read_to_string(dir.join("report.md")).expect("md");
    assert!(md.contains("## synth / seq_a") && md.contains("## synth (all sequences)"));
    assert!(md.contains("| – | dead | 0/3 |"), "dead shown unranked");
    let tex = std::fs::read_to_string(dir.join("report.tex")).expect("tex");
    assert_eq!(tex.matches("\\begin{tabular}").count(), 3);
    assert!(tex.contains("seq\\_a") && tex.contains("timed\\_out"));
}

#[test]
fn the_html_report_is_self_contained_and_renders_in_headless_chromium() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path().join("results");
    let dirs = write_batch(&root, 11, false);
    let dir = generate(&root);
    let html_path = dir.join("report.html");
    let html = std::fs::read_to_string(&html_path).expect("html");
    // Nothing to fetch: no external URL in any src/href, images are data: URIs.
    for bad in [
        "src=\"http",
        "href=\"http",
        "src=\"//",
        "<link",
        "@import",
        "url(http",
    ] {
        assert!(!html.contains(bad), "the page fetches something: {bad}");
    }
    assert_eq!(html.matches("src=\"data:image/png;base64,").count(), 2);

    let Some(bin) = chromium::find_or_skip() else {
        return;
    };
    let url = format!("file://{}", html_path.display());
    let dom = chromium::run(&bin, &["--dump-dom", &url], tmp.path());
    let dom = String::from_utf8_lossy(&dom.stdout);
    assert_eq!(
        dom.matches("data-run-key=").count(),
        dirs.len(),
        "every run is a row of the rendered DOM"
    );
    assert_eq!(dom.matches("class=\"sortable ranked\"").count(), 3);
    assert_eq!(dom.matches("data:image/png;base64,").count(), 2);

    let shot = tmp.path().join("shot.png");
    let arg = format!("--screenshot={}", shot.display());
    chromium::run(&bin, &[&arg, "--window-size=1400,2400", &url], tmp.path());
    let bytes = std::fs::read(&shot).expect("screenshot written");
    let mut reader = png::Decoder::new(std::io::Cursor::new(&bytes))
        .read_info()
        .expect("png");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("frame");
    assert_eq!((info.width, info.height), (1400, 2400));
    let px = info.color_type.samples();
    let ink = buf[..info.buffer_size()]
        .chunks(px)
        .filter(|p| p.iter().take(3).any(|&c| c < 160))
        .count();
    // Tables and charts put ink on a good share of the page (a blank page: 0).
    assert!(
        ink > 20_000,
        "only {ink} dark pixels: the page did not render"
    );
}

#[test]
fn plot_draws_several_tracks() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let mut paths = Vec::new();
    for (k, r) in [1.0, 1.5].iter().enumerate() {
        let mut text = String::from("# t tx ty tz qx qy qz qw\n");
        for i in 0..100 {
            let a = i as f64 * 0.06;
            let (s, c) = (a / 2.0).sin_cos();
            text.push_str(&format!(
                "{:.3} {} {} 0.1 0 0 {s} {c}\n",
                i as f64 / 30.0,
                r * a.cos(),
                r * a.sin()
            ));
        }
        let p = tmp.path().join(format!("t{k}.txt"));
        std::fs::write(&p, text).expect("write");
        paths.push(p.to_str().expect("utf8").to_string());
    }
    let svg = tmp.path().join("both.svg");
    let out = run_evalctl(&[
        "plot",
        &paths[0],
        &paths[1],
        "--names",
        "inner,outer",
        "--orientation-every",
        "10",
        "--out",
        svg.to_str().expect("utf8"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).expect("svg");
    assert!(text.contains("inner") && text.contains("outer"));
    // 2 tracks × (1 line + 10 arrows) × 2 views at least.
    assert!(text.matches("<polyline").count() >= 44);

    let png = tmp.path().join("both.png");
    let out = run_evalctl(&["plot", &paths[0], "--out", png.to_str().expect("utf8")]);
    assert!(out.status.success());
    assert_eq!(&std::fs::read(&png).expect("png")[1..4], b"PNG");

    let bad = run_evalctl(&["plot", &paths[0], &paths[1], "--names", "one"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("one name per track"));
    let missing = run_evalctl(&["plot", "/nonexistent/track.txt"]);
    assert!(!missing.status.success());
    assert!(String::from_utf8_lossy(&missing.stderr).contains("/nonexistent/track.txt"));
}

/// Runs of two configurations of one algorithm (here: another build identity,
/// as another ORB vocabulary gives) are merged by `report`, which says so.
#[test]
fn report_warns_when_an_algorithm_has_runs_of_several_configurations() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path();
    let dirs = write_batch(root, 3, false);
    let quiet = run_evalctl(&["report", "--results", root.to_str().expect("utf8")]);
    assert!(quiet.status.success());
    assert!(
        !String::from_utf8_lossy(&quiet.stderr).contains("configurations"),
        "{}",
        String::from_utf8_lossy(&quiet.stderr)
    );
    let good = dirs
        .iter()
        .find(|d| d.to_string_lossy().contains("/good/"))
        .expect("a run of `good`");
    let mut rec: Value =
        serde_json::from_str(&std::fs::read_to_string(good.join("run.json")).expect("read"))
            .expect("json");
    rec["spec"]["build_identity"] = "test+vocabulary:sha256:00".into();
    std::fs::write(good.join("run.json"), rec.to_string()).expect("write");
    let out = run_evalctl(&["report", "--results", root.to_str().expect("utf8")]);
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning: good on synth has runs of 2 configurations"),
        "{err}"
    );
    assert!(!err.contains("noisy on synth"), "{err}");
}

#[test]
fn report_of_an_empty_tree_is_a_clear_error() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = run_evalctl(&["report", "--results", tmp.path().to_str().expect("utf8")]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no run found"));
}

/// A runner that "tracks" by copying the ground truth with seeded uniform noise
/// of the amplitude (metres) read from `noise_file` at run time — the switch the
/// test flips to degrade the algorithm between two nightlies. The seed is the
/// run directory's checksum, so a re-run (`--force`, same key) repeats its output.
fn write_noise_runner(path: &Path, noise_file: &Path) {
    let script = format!(
        "#!/bin/sh\nset -eu\nnoise=$(cat '{}')\nseed=$(printf '%s' \"$3\" | cksum | cut -d' ' -f1)\n\
         awk -v n=\"$noise\" -v s=\"$seed\" 'BEGIN {{ srand(s % 100000) }} /^#/ {{ next }} NF == 8 {{ \
         printf \"%s %.6f %.6f %.6f %s %s %s %s\\n\", $1, $2 + n*(2*rand()-1), $3 + n*(2*rand()-1), \
         $4 + n*(2*rand()-1), $5, $6, $7, $8 }}' \"$1/groundtruth.txt\" > \"$3/poses.txt\"\n",
        noise_file.display()
    );
    write_executable(path, &script);
}

fn nightly(config: &Path) -> (i32, String) {
    nightly_in(Path::new("."), config)
}

/// `evalctl nightly --config CONFIG` run in working directory `cwd`.
fn nightly_in(cwd: &Path, config: &Path) -> (i32, String) {
    let out = evalctl_in(cwd)
        .args(["nightly", "--config"])
        .arg(config)
        .stdin(std::process::Stdio::null())
        .output()
        .expect("start evalctl nightly");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.code().unwrap_or(-1), text)
}

#[test]
fn a_degraded_algorithm_is_flagged_by_the_second_nightly() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path();
    for (i, seq) in ["seq_a", "seq_b"].iter().enumerate() {
        write_sinusoid_sequence(
            &root.join("data"),
            "synth",
            seq,
            60,
            40 + i as u64,
            Z_LIKE_XY,
            &[],
        );
    }
    std::fs::create_dir_all(root.join("runners")).expect("runners");
    for algo in ["steady", "drifty"] {
        let noise = root.join(format!("{algo}.noise"));
        std::fs::write(&noise, "0.004").expect("noise");
        write_noise_runner(&root.join("runners").join(algo), &noise);
    }
    let ladder = "[ { signal: SIGINT, grace: 0.3 }, { signal: SIGTERM, grace: 0.3 }, { signal: SIGKILL, grace: 0.5 } ]";
    let mut manifest = String::from("algorithms:\n");
    for algo in ["steady", "drifty"] {
        manifest += &format!(
            "  {algo}:\n    description: GT plus seeded noise\n    sensor: mono\n    executors: [local]\n    \
             local: {{ command: [runners/{algo}] }}\n    ladder: {ladder}\n"
        );
    }
    std::fs::write(root.join("algorithms.yaml"), manifest).expect("manifest");
    let config = root.join("nightly.yaml");
    std::fs::write(
        &config,
        "results: results\nalgorithms_manifest: algorithms.yaml\ndata_root: data\nverify_datasets: false\n\
         matrix:\n  - algorithms: [steady, drifty]\n    dataset: synth\n    trials: 3\n\
         trend_nights: 5\n",
    )
    .expect("config");

    let (code, text) = nightly(&config);
    assert_eq!(code, 0, "first night has nothing to compare: {text}");
    let results = root.join("results");
    let history = std::fs::read_to_string(results.join("nightly/history.jsonl")).expect("history");
    assert_eq!(history.lines().count(), 1);

    // The first night's report is a demo-like batch (3 trials) from real runs:
    // every number equals its metrics.json, and every run has its plots.
    let runs: Vec<PathBuf> = evalctl::store::scan::run_dirs(&results);
    assert_eq!(runs.len(), 2 * 2 * 3);
    for d in &runs {
        for f in ["position_error", "orientation_error", "trajectory"] {
            for ext in ["png", "svg"] {
                let p = d.join(format!("analysis/plots/{f}.{ext}"));
                assert!(p.is_file(), "missing {}", p.display());
            }
        }
    }
    let files = metrics_files(&runs);
    assert_eq!(files.len(), runs.len(), "all analysed: {text}");
    let night1: Vec<PathBuf> = std::fs::read_dir(results.join("reports"))
        .expect("reports")
        .map(|e| e.expect("entry").path())
        .collect();
    assert_eq!(night1.len(), 1);
    let json: Value = serde_json::from_str(
        &std::fs::read_to_string(night1[0].join("report.json")).expect("report.json"),
    )
    .expect("json");
    for r in json["runs"].as_array().expect("runs") {
        let key = r["run_key"].as_str().expect("key");
        assert_eq!(&r["metrics"], &files[key], "run {key}");
    }

    // Degrade one algorithm: 20× the noise.
    std::fs::write(root.join("drifty.noise"), "0.08").expect("noise");
    let (code, text) = nightly(&config);
    assert_eq!(code, 3, "regressions give exit code 3: {text}");
    assert!(text.contains("REGRESSION synth/seq_a/drifty"), "{text}");
    assert!(!text.contains("/steady"), "steady did not change: {text}");
    let history = std::fs::read_to_string(results.join("nightly/history.jsonl")).expect("history");
    assert_eq!(history.lines().count(), 2);
    let mut reports: Vec<PathBuf> = std::fs::read_dir(results.join("reports"))
        .expect("reports")
        .map(|e| e.expect("entry").path())
        .collect();
    reports.sort();
    assert_eq!(reports.len(), 2);
    let json: Value = serde_json::from_str(
        &std::fs::read_to_string(reports[1].join("report.json")).expect("report.json"),
    )
    .expect("json");
    let n = &json["nightly"];
    assert_eq!(n["regressions"], 2, "drifty on seq_a and seq_b");
    for c in n["cells"].as_array().expect("cells") {
        let flagged = !c["regressions"].as_array().expect("list").is_empty();
        assert_eq!(flagged, c["algorithm"] == "drifty", "{c}");
        assert_eq!(c["trend"].as_array().expect("trend").len(), 2);
        if c["algorithm"] == "drifty" {
            assert!(c["delta_m3"].as_f64().expect("ΔM3") < -0.25);
            assert!(c["delta_ate_rmse"].as_f64().expect("ΔATE") > 0.0);
        } else {
            assert_eq!(c["delta_m3"].as_f64(), Some(0.0), "same seed, same output");
        }
    }
    let html = std::fs::read_to_string(reports[1].join("report.html")).expect("html");
    assert_eq!(
        html.matches("<tr class=\"regression\" data-dataset=\"synth\"")
            .count(),
        2
    );
    assert!(html.contains("data-algorithm=\"drifty\" data-regressions=\"m3,ate_rmse"));

    // A run of an earlier configuration (another build identity, e.g. another
    // vocabulary: another run key) left in the tree, with much worse figures.
    let worse = runs
        .iter()
        .find(|d| d.starts_with(results.join("synth/seq_a/drifty")))
        .expect("a drifty run");
    results_fixture::plant_stale_run(&results.join("synth/seq_a/steady"), worse);
    // Tonight's report holds exactly the runs tonight's matrix planned, also
    // when the results root is relative (config given relative to the working
    // directory) while the planned run directories are absolute.
    let (code, text) = nightly_in(root, Path::new("nightly.yaml"));
    assert_eq!(code, 0, "nothing changed since night 2: {text}");
    assert!(!text.contains("warning"), "{text}");
    let newest = |results: &Path| {
        let mut r: Vec<PathBuf> = std::fs::read_dir(results.join("reports"))
            .expect("reports")
            .map(|e| e.expect("entry").path())
            .collect();
        r.sort();
        let json: Value = serde_json::from_str(
            &std::fs::read_to_string(r.last().expect("a report").join("report.json"))
                .expect("report.json"),
        )
        .expect("json");
        json
    };
    let json = newest(&results);
    let keys: Vec<&str> = json["runs"]
        .as_array()
        .expect("runs")
        .iter()
        .map(|r| r["run_key"].as_str().expect("key"))
        .collect();
    assert_eq!(keys.len(), 2 * 2 * 3, "{keys:?}");
    assert!(
        !keys.contains(&results_fixture::STALE_KEY),
        "the stale run is in the report"
    );
    // Reporting without re-running covers the whole tree: the stale run is in,
    // and the mixed configurations are named.
    let report_only = root.join("report-only.yaml");
    std::fs::write(
        &report_only,
        "results: results\nrun: false\ntrend_nights: 5\n",
    )
    .expect("config");
    let (_, text) = nightly(&report_only);
    assert!(
        text.contains("warning: steady on synth has runs of 2 configurations"),
        "{text}"
    );
    assert!(!text.contains("drifty on synth has"), "{text}");
    assert_eq!(newest(&results)["runs"].as_array().expect("runs").len(), 13);
}

/// A tree where `easy_only` ran fr1_xyz only (easy); the long-named
/// algorithm ran fr1_xyz (better than easy_only there) and fr1_rpy (hard).
const LONG: &str = "orb_slam3_rgbd_docker_tried_on_both_sequences";

fn write_uneven_tree(root: &Path) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(15);
    for trial in 0..3 {
        write_run(
            root,
            "fr1_xyz",
            "easy_only",
            trial,
            Outcome::Analysed { ate: 0.03 },
            &mut rng,
        );
        write_run(
            root,
            "fr1_xyz",
            LONG,
            trial,
            Outcome::Analysed { ate: 0.01 },
            &mut rng,
        );
        write_run(
            root,
            "fr1_rpy",
            LONG,
            trial,
            Outcome::Analysed { ate: 0.2 },
            &mut rng,
        );
    }
}

#[test]
fn dataset_tables_compare_only_the_sequences_every_algorithm_ran() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path().join("results");
    write_uneven_tree(&root);
    let dir = generate(&root);
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).expect("read"))
            .expect("report json");
    let tables = json["tables"].as_array().expect("tables");
    let all = tables
        .iter()
        .find(|t| t["sequence"].is_null())
        .expect("dataset-wide table");
    assert_eq!(all["sequences"], serde_json::json!(["fr1_rpy", "fr1_xyz"]));
    assert_eq!(all["compared"], serde_json::json!(["fr1_xyz"]));
    assert_eq!(all["coverage"]["easy_only"], serde_json::json!(["fr1_xyz"]));
    assert_eq!(
        all["coverage"][LONG],
        serde_json::json!(["fr1_rpy", "fr1_xyz"])
    );
    // Over fr1_xyz alone the long-named algorithm is better (ATE 1 cm vs 3 cm);
    // over all its runs (median M3 pulled down by fr1_rpy) it ranked second.
    let cells = all["cells"].as_array().expect("cells");
    let order: Vec<(&str, i64, i64)> = cells
        .iter()
        .map(|c| {
            (
                c["algorithm"].as_str().expect("algo"),
                c["rank"].as_i64().expect("rank"),
                c["runs"].as_i64().expect("runs"),
            )
        })
        .collect();
    assert_eq!(order, vec![(LONG, 1, 3), ("easy_only", 2, 3)]);
    // The runs on fr1_rpy are listed apart, unranked.
    let apart = all["apart"].as_array().expect("apart");
    assert_eq!(apart.len(), 1);
    assert_eq!(apart[0]["algorithm"], LONG);
    assert_eq!(apart[0]["runs"], 3);
    assert!(apart[0]["rank"].is_null());
    // The per-sequence table of fr1_xyz agrees with the compared cells.
    let xyz = tables
        .iter()
        .find(|t| t["sequence"] == "fr1_xyz")
        .expect("fr1_xyz");
    for (c, x) in cells.iter().zip(xyz["cells"].as_array().expect("cells")) {
        assert_eq!(c["algorithm"], x["algorithm"]);
        assert_eq!(c["metrics"], x["metrics"]);
    }
    // People see which sequences were compared and each algorithm's coverage.
    let md = std::fs::read_to_string(dir.join("report.md")).expect("md");
    assert!(
        md.contains("## synth (1 of 2 sequences: those every algorithm ran)"),
        "{md}"
    );
    assert!(md.contains("Ranked only over the 1 of 2 sequences every algorithm ran: fr1_xyz."));
    assert!(md.contains(&format!("Not compared (listed apart): {LONG} on fr1_rpy.")));
    assert!(md.contains("| 2 | easy_only | 3/3 | 1/2 |"), "{md}");
    let html = std::fs::read_to_string(dir.join("report.html")).expect("html");
    for (tag, tds) in rows(&html) {
        if attr(&tag, "data-sequence") == Some("*") {
            let algo = attr(&tag, "data-algorithm").expect("algorithm");
            let want = if algo == "easy_only" { "1/2" } else { "2/2" };
            assert!(
                tds.iter().any(|td| attr(td, "data-coverage") == Some(want)),
                "{algo}: {tds:?}"
            );
        }
    }
    assert_eq!(html.matches("data-apart=\"1\"").count(), 1);
    assert!(html.contains("class=\"sortable apart\""));
}

/// pdflatex (Debian's texlive, `.ci/setup.d/50-texlive.sh`).
fn pdflatex() -> PathBuf {
    let p = std::env::var("PDFLATEX").map_or_else(|_| PathBuf::from("pdflatex"), PathBuf::from);
    let ok = Command::new(&p)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    assert!(
        ok,
        "pdflatex not found ({}): install it with `source .ci/setup` \
         (.ci/setup.d/50-texlive.sh: texlive-latex-base texlive-latex-recommended)",
        p.display()
    );
    p
}

/// Compile `report.tex` of `dir` in a portrait A4 article; returns the log.
fn compile_tex(dir: &Path, tmp: &Path, name: &str) -> String {
    let doc = tmp.join(format!("{name}.tex"));
    let report = dir.join("report.tex");
    std::fs::write(
        &doc,
        format!(
            "\\documentclass[a4paper]{{article}}\n\\usepackage{{booktabs}}\n\
             \\usepackage{{graphicx}}\n\\begin{{document}}\n\\input{{{}}}\n\\end{{document}}\n",
            report.display()
        ),
    )
    .expect("write document");
    let out = Command::new(pdflatex())
        .args(["-interaction=nonstopmode", "-halt-on-error"])
        .arg(format!("-output-directory={}", tmp.display()))
        .arg(&doc)
        .current_dir(tmp)
        .output()
        .expect("run pdflatex");
    let log = std::fs::read_to_string(tmp.join(format!("{name}.log"))).unwrap_or_default();
    assert!(
        out.status.success(),
        "pdflatex failed on {}:\n{}",
        report.display(),
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(tmp.join(format!("{name}.pdf")).is_file());
    log
}

#[test]
fn report_tex_compiles_on_portrait_a4_without_overfull_boxes() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path().join("results");
    write_batch(&root, 7, false);
    write_uneven_tree(&root);
    // The compact default, every column (20 in a sequence table: rank,
    // algorithm, runs, eleven metrics, five costs, states), and a chosen set.
    for (name, columns) in [
        ("compact", None),
        ("every", Some("all")),
        ("chosen", Some("m1,m3,m3_star,ate,rpe,states")),
    ] {
        let mut args = vec![
            "report",
            "--results",
            root.to_str().expect("utf8"),
            "--name",
            name,
        ];
        if let Some(c) = columns {
            args.extend(["--columns", c]);
        }
        let out = run_evalctl(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let dir = root.join("reports").join(name);
        let tex = std::fs::read_to_string(dir.join("report.tex")).expect("tex");
        let header_of_first = tex
            .lines()
            .find(|l| l.starts_with("\\#"))
            .expect("a header line");
        match columns {
            None => assert_eq!(
                header_of_first,
                "\\# & algorithm & runs & M1 [\\%] & M3 & ATE rmse [m] \\\\"
            ),
            Some("all") => assert_eq!(header_of_first.matches(" & ").count(), 19),
            _ => assert!(header_of_first.contains("M3* & ATE rmse [m] & RPE rmse [m] & states")),
        }
        // Failures stay visible without the states column.
        assert!(tex.contains("timed\\_out"), "{name}");
        let log = compile_tex(&dir, tmp.path(), name);
        assert!(
            !log.contains("Overfull \\hbox"),
            "{name}: a table is wider than \\linewidth:\n{}",
            log.lines()
                .filter(|l| l.contains("Overfull"))
                .collect::<Vec<_>>()
                .join("\n")
        );
    }
    // An unknown column is a clear error naming the accepted ones.
    let out = run_evalctl(&[
        "report",
        "--results",
        root.to_str().expect("utf8"),
        "--columns",
        "m1,speed",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown column \"speed\"") && err.contains("m3_star"),
        "{err}"
    );
}

/// Three significant digits, as the report prints costs (the test's own copy:
/// the expected texts are computed here, not taken from evalctl).
fn sig3(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let d = (2 - v.abs().log10().floor() as i32).clamp(0, 3) as usize;
    format!("{v:.d$}")
}

/// `median [min–max]` of values in display units, the value alone when all are equal.
fn range_text(v: &[f64], show: impl Fn(f64) -> String) -> String {
    let (med, lo, hi) = median_min_max(v.to_vec()).expect("values");
    if lo == hi {
        show(med)
    } else {
        format!("{} [{}–{}]", show(med), show(lo), show(hi))
    }
}

/// One trial's cost, as the executor records it.
struct Cost {
    cpu_s: f64,
    peak: u64,
    latency_s: f64,
    p95_s: f64,
    rtf: f64,
    paced: bool,
}

/// The cost fixture on one sequence (fr1_xyz): per algorithm (name, ATE
/// scale, median latency scale [s], paced; None: no resources recorded).
/// `fast` and `accurate` trade speed for accuracy (both on the Pareto
/// front), `dominated` is slower and less accurate than `accurate`,
/// `unmeasured` has no resources (listed under the chart).
/// (latency scale [s], paced) of an algorithm with resources.
type Speed = Option<(f64, bool)>;

const COST_ALGOS: [(&str, f64, Speed); 4] = [
    ("fast", 0.05, Some((0.010, false))),
    ("accurate", 0.01, Some((0.040, true))),
    ("dominated", 0.06, Some((0.050, false))),
    ("unmeasured", 0.02, None),
];

/// A resources.csv of `rows` samples every 0.5 s from `rng`: (text,
/// elapsed, cumulative CPU, memory).
fn resource_series(rng: &mut impl Rng, rows: usize) -> (String, Vec<(f64, f64, f64)>) {
    let mut text = String::from("elapsed_s,cpu_s,memory_bytes\n");
    let (mut cpu, mut mem) = (0.0f64, 200e6f64);
    let mut v = Vec::new();
    for i in 0..rows {
        let t = 0.5 * i as f64;
        if i > 0 {
            cpu += 0.5 * rng.random_range(0.2..1.9);
            mem += rng.random_range(-5e6..15e6);
        }
        let m = mem.round();
        text.push_str(&format!("{t},{cpu},{m}\n"));
        v.push((t, cpu, m));
    }
    (text, v)
}

#[test]
fn cost_columns_pareto_front_and_resource_series() {
    use evalctl::store::resources::{Latency, Resources, Sampling};
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path().join("results");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(23);
    // Per algorithm, the costs of the trials that ran to their end.
    let mut costs: BTreeMap<&str, Vec<Cost>> = BTreeMap::new();
    let mut series_run = None;
    let mut hostile_run = None;
    for (algo, ate, lat) in COST_ALGOS {
        for trial in 0..3 {
            let dir = write_run(
                &root,
                "fr1_xyz",
                algo,
                trial,
                Outcome::Analysed { ate },
                &mut rng,
            );
            let Some((lat, paced)) = lat else { continue };
            let c = Cost {
                cpu_s: rng.random_range(5.0..60.0),
                peak: rng.random_range(100_000_000..900_000_000),
                latency_s: lat * rng.random_range(0.9..1.1),
                p95_s: lat * rng.random_range(1.3..1.8),
                rtf: if paced {
                    rng.random_range(0.97..1.0)
                } else {
                    rng.random_range(0.5..3.0)
                },
                paced,
            };
            let mut rec = RunRecord::load(&dir).expect("run.json");
            rec.resources = Some(Resources {
                wall_s: 30.0,
                cpu_s: Some(c.cpu_s),
                cpu_user_s: Some(0.8 * c.cpu_s),
                cpu_system_s: Some(0.2 * c.cpu_s),
                peak_memory_bytes: Some(c.peak),
                latency: Some(Latency {
                    frames: 798,
                    median_s: c.latency_s,
                    p95_s: c.p95_s,
                    max_s: 2.0 * c.p95_s,
                    file: "extra/frame_times.txt".into(),
                }),
                real_time_factor: Some(c.rtf),
                paced: Some(paced),
                samples: Some(Sampling {
                    period_s: 0.5,
                    count: 40,
                    file: "extra/resources.csv".into(),
                    cost_s: Some(0.01),
                }),
                ..Default::default()
            });
            rec.save(&dir).expect("save");
            costs.entry(algo).or_default().push(c);
            if algo == "fast" && trial == 0 {
                series_run = Some((dir.clone(), rec.run_key.clone()));
            }
            if algo == "fast" && trial == 1 {
                hostile_run = Some((dir, rec.run_key));
            }
        }
    }
    // A crashed trial of `fast`, cheap because cut short: not in the cost cells.
    let crashed = write_run(
        &root,
        "fr1_xyz",
        "fast",
        3,
        Outcome::Failed(RunState::Crashed),
        &mut rng,
    );
    let mut rec = RunRecord::load(&crashed).expect("run.json");
    rec.resources = Some(Resources {
        wall_s: 1.0,
        cpu_s: Some(0.01),
        peak_memory_bytes: Some(1000),
        ..Default::default()
    });
    rec.save(&crashed).expect("save");
    let (series_dir, series_key) = series_run.expect("series run");
    let (text, samples) = resource_series(&mut rng, 40);
    std::fs::create_dir_all(series_dir.join("extra")).expect("mkdir");
    std::fs::write(series_dir.join("extra/resources.csv"), text).expect("write");
    let (hostile_dir, hostile_key) = hostile_run.expect("hostile run");
    std::fs::create_dir_all(hostile_dir.join("extra")).expect("mkdir");
    std::fs::write(
        hostile_dir.join("extra/resources.csv"),
        "elapsed_s,cpu_s,memory_bytes\n0,0,1\n0.5,0.1,2\n1.0,0.2,3\n0.7,0.3,4\n",
    )
    .expect("write");

    let dir = generate(&root);
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).expect("read"))
            .expect("report json");
    let tables = json["tables"].as_array().expect("tables");
    assert_eq!(tables.len(), 2, "fr1_xyz and the dataset-wide table");

    // report.json: each cost summary recomputed from the fixture.
    type Pick = fn(&Cost) -> f64;
    let picks: [(&str, Pick); 5] = [
        ("cpu_s", |c| c.cpu_s),
        ("peak_memory_bytes", |c| c.peak as f64),
        ("latency_median_s", |c| c.latency_s),
        ("latency_p95_s", |c| c.p95_s),
        ("real_time_factor", |c| c.rtf),
    ];
    for t in tables {
        for c in t["cells"].as_array().expect("cells") {
            let algo = c["algorithm"].as_str().expect("algo");
            match costs.get(algo) {
                None => {
                    assert!(
                        c["cost"].as_object().is_none_or(|o| o.is_empty()),
                        "{algo}: not measured is absent, not 0: {}",
                        c["cost"]
                    );
                }
                Some(cs) => {
                    for (key, pick) in picks {
                        let want = median_min_max(cs.iter().map(pick).collect()).expect("some");
                        let s = &c["cost"][key];
                        let got = (
                            s["median"].as_f64().expect("median"),
                            s["min"].as_f64().expect("min"),
                            s["max"].as_f64().expect("max"),
                        );
                        assert_eq!(got, want, "{algo} {key}");
                        assert_eq!(s["n"], 3, "{algo} {key}: the crashed trial is left out");
                    }
                    let paced = cs.iter().filter(|c| c.paced).count();
                    assert_eq!(c["paced"].as_u64(), Some(paced as u64), "{algo}");
                }
            }
        }
    }
    // The Pareto front: fast and accurate trade off; dominated is beaten by
    // accurate on both; unmeasured is listed apart.
    let pareto = &json["pareto"][0];
    assert_eq!(pareto["dataset"], "synth");
    let front: BTreeMap<&str, bool> = pareto["points"]
        .as_array()
        .expect("points")
        .iter()
        .map(|p| {
            (
                p["algorithm"].as_str().expect("algo"),
                p["on_front"].as_bool().expect("bool"),
            )
        })
        .collect();
    assert_eq!(
        front,
        BTreeMap::from([("accurate", true), ("dominated", false), ("fast", true)])
    );
    assert_eq!(pareto["no_latency"], serde_json::json!(["unmeasured"]));

    // report.md: the cost columns of the fr1_xyz table in display units.
    let md = std::fs::read_to_string(dir.join("report.md")).expect("md");
    let table: Vec<&str> = md
        .split("## synth / fr1_xyz")
        .nth(1)
        .expect("fr1_xyz table")
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .collect();
    let cells = |l: &str| -> Vec<String> {
        l.trim_matches('|')
            .split(" | ")
            .map(|c| c.trim().to_string())
            .collect()
    };
    let header = cells(table[0]);
    let col = |h: &str| header.iter().position(|x| x == h).expect(h);
    let mut seen = 0;
    for line in &table[2..] {
        let row = cells(line);
        let algo = row[col("algorithm")].as_str();
        let Some(cs) = costs.get(algo) else {
            assert_eq!(algo, "unmeasured");
            for h in [
                "CPU [s]",
                "peak [MB]",
                "latency median [ms]",
                "latency p95 [ms]",
                "RTF",
            ] {
                assert_eq!(row[col(h)], "—", "{algo} {h}");
            }
            continue;
        };
        seen += 1;
        let v = |f: Pick| cs.iter().map(f).collect::<Vec<f64>>();
        assert_eq!(row[col("CPU [s]")], range_text(&v(|c| c.cpu_s), sig3));
        assert_eq!(
            row[col("peak [MB]")],
            range_text(&v(|c| c.peak as f64), |b| sig3(b / 1e6))
        );
        assert_eq!(
            row[col("latency median [ms]")],
            range_text(&v(|c| c.latency_s), |s| sig3(s * 1e3))
        );
        assert_eq!(
            row[col("latency p95 [ms]")],
            range_text(&v(|c| c.p95_s), |s| sig3(s * 1e3))
        );
        let rtf = range_text(&v(|c| c.rtf), |x| format!("{}×", sig3(x)));
        let want = if cs[0].paced {
            format!("{rtf} (paced)")
        } else {
            rtf
        };
        assert_eq!(row[col("RTF")], want, "{algo}");
    }
    assert_eq!(seen, 3);
    assert!(md.contains("no latency measured: unmeasured"), "{md}");

    // report.csv: full precision, and the dataset-wide rows' front membership.
    let csv = std::fs::read_to_string(dir.join("report.csv")).expect("csv");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let algo = f[col("algorithm")];
        let want = costs.get(algo).map(|cs| {
            median_min_max(cs.iter().map(|c| c.latency_s).collect())
                .expect("some")
                .0
        });
        assert_eq!(
            f[col("latency_median_s_median")].parse::<f64>().ok(),
            want,
            "{line}"
        );
        let front = match (f[col("sequence")], algo) {
            ("*", "fast" | "accurate") => "true",
            ("*", "dominated") => "false",
            _ => "",
        };
        assert_eq!(f[col("pareto_front")], front, "{line}");
    }

    // The chart: every point labelled, the front's points filled in its colour.
    let svg = std::fs::read_to_string(dir.join("charts/synth-pareto.svg")).expect("svg");
    // Labels in their point's colour: the front's red, the others' blue.
    for (name, colour) in [
        ("fast", "#D62728"),
        ("accurate", "#D62728"),
        ("dominated", "#1F77B4"),
    ] {
        assert!(
            svg.contains(&format!("fill=\"{colour}\">\n{name}\n</text>")),
            "{name} labelled in {colour}"
        );
    }
    assert!(
        svg.contains("Pareto front (filled, step line; no other variant is both more accurate and faster): fast, accurate"),
        "front note"
    );
    assert!(svg.contains("no latency measured: unmeasured"));
    assert!(svg.contains("(log scale)"));
    let filled_front = svg
        .split("<circle")
        .skip(1)
        .filter(|c| {
            c.split("/>")
                .next()
                .unwrap_or("")
                .contains("fill=\"#D62728\"")
        })
        .count();
    assert_eq!(filled_front, 2, "two front points filled");
    let html = std::fs::read_to_string(dir.join("report.html")).expect("html");
    assert!(html.contains("data-chart=\"pareto\""));
    assert!(html.contains("no latency measured: unmeasured"));

    // The run page: the series summarised and both charts; the hostile file named.
    let page = std::fs::read_to_string(dir.join(format!("runs/{series_key}.html"))).expect("page");
    let field = |k: &str| -> f64 {
        let tr = page
            .split(&format!("data-series-field=\"{k}\""))
            .nth(1)
            .unwrap_or_else(|| panic!("{k} in the summary"));
        attr(tr, "data-v").expect("data-v").parse().expect("number")
    };
    let n = samples.len();
    assert_eq!(field("samples"), n as f64);
    let peak = samples.iter().map(|s| s.2).fold(f64::MIN, f64::max);
    assert_eq!(field("peak_memory_bytes"), peak);
    let mean = (samples[n - 1].1 - samples[0].1) / (samples[n - 1].0 - samples[0].0);
    assert_eq!(field("mean_cores"), mean);
    let top = samples
        .windows(2)
        .map(|w| (w[1].1 - w[0].1) / (w[1].0 - w[0].0))
        .fold(f64::MIN, f64::max);
    assert_eq!(field("peak_cores"), top);
    assert!(page.contains("data-series=\"memory\"") && page.contains("data-series=\"cpu\""));
    assert!(page.contains("frame latency") && page.contains("over 798 frames"));
    let hostile =
        std::fs::read_to_string(dir.join(format!("runs/{hostile_key}.html"))).expect("page");
    assert!(
        hostile.contains("data-series-error"),
        "hostile series refused"
    );
    assert!(
        hostile.contains("extra/resources.csv, line 5: elapsed_s 0.7 does not come after"),
        "names file and line"
    );
    assert!(!hostile.contains("data-series=\"memory\""));
}

#[test]
fn an_interrupted_nightly_exits_130_and_writes_no_report_and_no_history() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path();
    write_sinusoid_sequence(&root.join("data"), "synth", "seq_a", 30, 7, Z_LIKE_XY, &[]);
    std::fs::create_dir_all(root.join("runners")).expect("runners");
    // Marks that it started, then runs until it is stopped.
    write_executable(
        &root.join("runners/sleeper"),
        "#!/bin/sh\n: > \"$3/started\"\nexec sleep 600\n",
    );
    let ladder = "[ { signal: SIGINT, grace: 0.3 }, { signal: SIGTERM, grace: 0.3 }, { signal: SIGKILL, grace: 0.5 } ]";
    std::fs::write(
        root.join("algorithms.yaml"),
        format!(
            "algorithms:\n  sleeper:\n    description: never ends\n    sensor: mono\n    \
             executors: [local]\n    local: {{ command: [runners/sleeper] }}\n    ladder: {ladder}\n"
        ),
    )
    .expect("manifest");
    let config = root.join("nightly.yaml");
    std::fs::write(
        &config,
        "results: results\nalgorithms_manifest: algorithms.yaml\ndata_root: data\nverify_datasets: false\n\
         matrix:\n  - algorithms: [sleeper]\n    dataset: synth\n    trials: 1\n",
    )
    .expect("config");
    let results = root.join("results");
    let child = evalctl_in(Path::new("."))
        .args(["nightly", "--config"])
        .arg(&config)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start evalctl nightly");
    let mut started = None;
    wait_until(
        "the run to start",
        std::time::Duration::from_secs(60),
        || {
            started = evalctl::store::scan::run_dirs(&results)
                .into_iter()
                .find(|d| d.join("started").exists());
            started.is_some()
        },
    );
    let started = started.expect("started");
    interrupt(&child);
    let out = child.wait_with_output().expect("evalctl ends");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "interrupted → 130: {err}");
    assert!(err.contains("interrupted"), "{err}");
    assert!(
        !err.contains("error:"),
        "an interruption is no error: {err}"
    );
    assert!(
        !results.join("nightly/history.jsonl").exists(),
        "no history for an interrupted night"
    );
    let reports = std::fs::read_dir(results.join("reports")).map_or(0, |d| d.count());
    assert_eq!(reports, 0, "no report for an interrupted night");
    let runs = evalctl::store::scan::scan(&results);
    assert_eq!(runs.len(), 1);
    let rec = runs[0].record.as_ref().expect("run.json");
    assert_eq!(rec.state, RunState::Interrupted, "{}", started.display());
}
