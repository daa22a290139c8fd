//! End-to-end tests of the report's drill-down pages (run pages, sequence pages,
//! the 3D view) and of `evalctl plot --ref` (drive the real `evalctl` binary).
//!
//! The fixture is a results tree whose runs are analysed by evalctl's own
//! analysis hand-off (`evaluate::analyse_and_record`, the code `evalctl run`
//! calls): a seeded synthetic sequence, two algorithms whose estimates are the
//! ground truth in another frame (SE3 / Sim3) with seeded noise, three trials
//! each, and one timed-out run. Pages are checked against the files they come
//! from; the 3D view is opened in headless Chromium (Debian's `chromium`,
//! `.ci/setup.d/40-chromium.sh`) and its screenshots decoded with `png`.

use std::path::{Path, PathBuf};
use std::process::Output;

use evalctl::exec::ladder::{SignalName, SignalSent};
use evalctl::manifest::algorithms::Alignment;
use evalctl::store::{ExitStatus, RunRecord, RunSpec, RunState, StopReason};
use nalgebra::{UnitQuaternion, Vector3};
use posetools::{Sim3, Track};
use rand::{Rng, SeedableRng};
use serde_json::Value;

use crate::support::bin::{evalctl_in, run_evalctl};
use crate::support::chromium;
use crate::support::results::synth_run_spec;
use crate::support::sequence::write_synthetic_track_sequence;

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "evalctl failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn spec(algo: &str, trial: u32, seq_dir: &Path, alignment: Alignment) -> RunSpec {
    synth_run_spec(algo, "loop", trial, seq_dir, 24.0, alignment)
}

/// stdout.log of a run: 100 numbered lines, one of them hostile markup and
/// terminal escapes.
fn stdout_text(key: &str) -> String {
    let mut s = String::new();
    for i in 0..100 {
        if i == 90 {
            s += "<script>alert('x')</script> \u{1b}[31mred\u{1b}[0m & <b>bold</b>\n";
        } else {
            s += &format!("{key} line {i}\n");
        }
    }
    s
}

/// The fixture tree; returns the results root.
fn write_tree(root: &Path) -> PathBuf {
    let results = root.join("results");
    let (seq_dir, gt) = write_synthetic_track_sequence(root);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    // (algorithm, alignment, frame of the estimate, noise σ in metres)
    let algos = [
        (
            "steady",
            Alignment::Se3,
            Sim3::new(
                UnitQuaternion::from_euler_angles(0.2, 0.1, 1.0),
                Vector3::new(1.3, -0.5, 0.4),
                1.0,
            ),
            0.01,
        ),
        (
            "wobbly",
            Alignment::Sim3,
            Sim3::new(
                UnitQuaternion::from_euler_angles(-0.4, 0.3, -2.0),
                Vector3::new(-2.0, 0.7, 1.0),
                0.6,
            ),
            0.06,
        ),
    ];
    for (algo, alignment, frame, sigma) in algos {
        for trial in 0..3u32 {
            let key = format!("{algo}{trial}{:08x}", rng.random::<u32>());
            let dir = evalctl::store::run_dir(&results, "synth", "loop", algo, &key);
            std::fs::create_dir_all(&dir).expect("mkdir");
            // Noise grows with the trial, so the median-ATE trial is trial 1.
            let s = sigma * (1.0 + trial as f64);
            // Drift-like error: a damped random walk plus a little jitter.
            let mut est = Track::new();
            let mut walk = Vector3::zeros();
            for i in 0..gt.len() {
                let mut u = || rng.random_range(-s..s);
                walk = 0.93 * walk + 0.35 * Vector3::new(u(), u(), u());
                let jitter = 0.1 * Vector3::new(u(), u(), u());
                est.push(
                    gt.stamps[i],
                    gt.positions[i] + walk + jitter,
                    gt.orientations[i],
                );
            }
            let est = est.transformed(&frame.inverse());
            std::fs::write(dir.join("poses.txt"), posetools::io::tum::to_string(&est))
                .expect("poses");
            std::fs::write(dir.join("stdout.log"), stdout_text(&key)).expect("stdout");
            std::fs::write(dir.join("stderr.log"), "warning: few features\n").expect("stderr");
            let mut rec =
                RunRecord::planned(key.clone(), spec(algo, trial, &seq_dir, alignment), "local");
            rec.state = RunState::Succeeded;
            rec.attempt = 1;
            rec.exit = Some(ExitStatus {
                code: Some(0),
                signal: None,
                signal_name: None,
            });
            rec.timings.duration_s = Some(24.5 + trial as f64);
            rec.peak_memory_bytes = Some(123 << 20);
            evalctl::evaluate::analyse_and_record(&dir, &mut rec).expect("analyse");
            assert_eq!(rec.state, RunState::Analysed, "{:?}", rec.analysis_error);
        }
    }
    // A run stopped by the timeout ladder.
    let key = "stuck0deadbeef";
    let dir = evalctl::store::run_dir(&results, "synth", "loop", "stuck", key);
    std::fs::create_dir_all(&dir).expect("mkdir");
    std::fs::write(dir.join("stdout.log"), "loading vocabulary\n").expect("stdout");
    let mut rec = RunRecord::planned(
        key.into(),
        spec("stuck", 0, &seq_dir, Alignment::Se3),
        "docker",
    );
    rec.state = RunState::TimedOut;
    rec.attempt = 2;
    rec.stop_reason = Some(StopReason::Timeout);
    rec.exit = Some(ExitStatus {
        code: None,
        signal: Some(9),
        signal_name: Some("SIGKILL".into()),
    });
    let now = chrono::Utc::now();
    rec.signals_sent = vec![
        SignalSent {
            signal: "SIGTERM".parse::<SignalName>().expect("signal"),
            at: now,
            after_s: 0.0,
        },
        SignalSent {
            signal: "SIGKILL".parse::<SignalName>().expect("signal"),
            at: now,
            after_s: 5.0,
        },
    ];
    rec.message = Some("timed out after 60 s".into());
    rec.save(&dir).expect("run.json");
    results
}

fn report(results: &Path) -> PathBuf {
    ok(&run_evalctl(&[
        "report",
        "--results",
        results.to_str().expect("utf8"),
        "--name",
        "t",
    ]));
    results.join("reports/t")
}

/// Every run directory of the tree with its run.json and metrics.json.
fn runs(results: &Path) -> Vec<(PathBuf, Value, Option<Value>)> {
    let mut out = Vec::new();
    for algo in std::fs::read_dir(results.join("synth/loop")).expect("algos") {
        for run in std::fs::read_dir(algo.expect("e").path()).expect("runs") {
            let dir = run.expect("e").path();
            let rec: Value =
                serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).expect("rj"))
                    .expect("json");
            let m = std::fs::read_to_string(dir.join("analysis/metrics.json"))
                .ok()
                .map(|t| serde_json::from_str(&t).expect("metrics json"));
            out.push((dir, rec, m));
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

fn flatten(prefix: &str, v: &Value, out: &mut Vec<(String, Value)>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, x, out);
            }
        }
        other => out.push((prefix.to_string(), other.clone())),
    }
}

/// The `<tr …>` element of a page's table with `data-<attr>="<value>"`.
fn tr<'a>(html: &'a str, attr: &str, value: &str) -> &'a str {
    let needle = format!("<tr data-{attr}=\"{value}\">");
    let start = html
        .find(&needle)
        .unwrap_or_else(|| panic!("no row {needle}"));
    let end = start + html[start..].find("</tr>").expect("row end");
    &html[start..end]
}

/// The JSON the 3D view draws.
fn view_data(html: &str) -> Value {
    let start = html
        .find("<script type=\"application/json\" id=\"view3d-data\">")
        .expect("view data")
        + "<script type=\"application/json\" id=\"view3d-data\">".len();
    let end = start + html[start..].find("</script>").expect("end");
    serde_json::from_str(&html[start..end]).expect("view json")
}

#[test]
fn every_run_and_sequence_has_its_page_with_the_facts_of_its_files() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let results = write_tree(tmp.path());
    let dir = report(&results);
    let index = std::fs::read_to_string(dir.join("report.html")).expect("report.html");
    let all = runs(&results);
    assert_eq!(all.len(), 7);

    for (run_dir, rec, metrics) in &all {
        let key = rec["run_key"].as_str().expect("key");
        let href = format!("runs/{key}.html");
        assert!(
            index.contains(&format!("href=\"{href}\"")),
            "report.html links {href}"
        );
        let page = std::fs::read_to_string(dir.join(&href)).expect("run page");
        for bad in ["src=\"http", "href=\"http", "src=\"//", "<link", "@import"] {
            assert!(!page.contains(bad), "{href} fetches something: {bad}");
        }
        assert!(
            page.contains(&format!("{}", run_dir.display())),
            "folder path"
        );
        let field = |name: &str| tr(&page, "field", name).to_string();
        assert!(field("state").contains(rec["state"].as_str().expect("state")));
        assert!(field("executor").contains(rec["executor"].as_str().expect("executor")));
        assert!(field("attempt").contains(&format!("<td>{}</td>", rec["attempt"])));
        // Logs: the last 40 lines, escaped.
        let stdout = std::fs::read_to_string(run_dir.join("stdout.log")).expect("stdout");
        let lines: Vec<&str> = stdout.lines().collect();
        if lines.len() == 100 {
            assert!(page.contains(&format!("{key} line 99")));
            assert!(page.contains(&format!("{key} line 60\n")));
            assert!(!page.contains(&format!("{key} line 59\n")), "only 40 lines");
            assert!(!page.contains("<script>alert"), "runner markup is escaped");
            assert!(
                !page.contains('\u{1b}'),
                "terminal escapes are not passed on"
            );
            assert!(page.contains(
                "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; \u{241b}[31mred\u{241b}[0m &amp; &lt;b&gt;bold&lt;/b&gt;"
            ));
        }
        match metrics {
            Some(m) => {
                // Every field of metrics.json, numbers at full precision.
                let mut fields = Vec::new();
                flatten("", m, &mut fields);
                assert!(fields.len() > 30, "{} fields", fields.len());
                for (k, v) in fields {
                    let row = tr(&page, "metric", &k);
                    match v {
                        Value::Number(n) => {
                            let shown: f64 = row
                                .split("data-v=\"")
                                .nth(1)
                                .and_then(|s| s.split('"').next())
                                .and_then(|s| s.parse().ok())
                                .unwrap_or_else(|| panic!("{k}: no data-v in {row}"));
                            assert_eq!(shown, n.as_f64().expect("f64"), "{k}");
                        }
                        // Shown HTML-escaped (e.g. the apostrophe of counted.description).
                        Value::String(s) => assert!(
                            row.contains(&evalctl::report::escape::html(&s)),
                            "{k}: {row}"
                        ),
                        _ => {}
                    }
                }
                for plot in ["trajectory", "position_error", "orientation_error"] {
                    assert!(
                        page.contains(&format!(
                            "data-plot=\"{plot}\" src=\"data:image/png;base64,"
                        )),
                        "{href}: plot {plot}"
                    );
                }
                assert!(field("peak memory").contains("123.0 MiB"));
                assert!(field("exit code").contains("<td>0</td>"));
            }
            None => {
                assert!(field("stop reason").contains("timeout"));
                assert!(
                    field("signals sent").contains("SIGTERM after 0.00 s, SIGKILL after 5.00 s")
                );
                assert!(field("exit signal").contains("9 SIGKILL"));
                assert!(field("message").contains("timed out after 60 s"));
                assert!(!page.contains("data-plot="));
            }
        }
    }

    // The sequence page: linked, every analysed trial in the 3D data, registered
    // exactly as its analysis registered it.
    let href = "sequences/synth--loop.html";
    assert!(index.contains(&format!("href=\"{href}\"")));
    let page = std::fs::read_to_string(dir.join(href)).expect("sequence page");
    assert!(page.contains("data-plot=\"tracks\" src=\"data:image/png;base64,"));
    for bad in ["src=\"http", "href=\"http", "src=\"//", "<link", "@import"] {
        assert!(
            !page.contains(bad),
            "sequence page fetches something: {bad}"
        );
    }
    let view = view_data(&page);
    let tracks = view["tracks"].as_array().expect("tracks");
    assert_eq!(tracks.len(), 6, "every analysed trial");
    assert_eq!(view["groundtruth"].as_array().expect("gt").len(), 3 * 240);
    let gt = posetools::io::tum::read(&tmp.path().join("data/synth/loop/groundtruth.txt"))
        .expect("gt")
        .track;
    for algo in ["steady", "wobbly"] {
        let mine: Vec<&(PathBuf, Value, Option<Value>)> = all
            .iter()
            .filter(|(_, r, _)| r["spec"]["algorithm"] == algo)
            .collect();
        let ate = |m: &Value| m["ate"]["rmse"].as_f64().expect("ate");
        let mut by_ate: Vec<(f64, u64)> = mine
            .iter()
            .map(|(_, r, m)| {
                (
                    ate(m.as_ref().expect("m")),
                    r["spec"]["trial"].as_u64().expect("t"),
                )
            })
            .collect();
        by_ate.sort_by(|a, b| a.0.total_cmp(&b.0));
        let shown: Vec<&Value> = tracks
            .iter()
            .filter(|t| t["algorithm"] == algo && t["shown"] == true)
            .collect();
        assert_eq!(shown.len(), 1, "{algo}: one median trial shown");
        assert_eq!(
            shown[0]["trial"].as_u64(),
            Some(by_ate[1].1),
            "{algo}: median ATE trial"
        );
        for t in tracks.iter().filter(|t| t["algorithm"] == algo) {
            let (_, _, m) = mine
                .iter()
                .find(|(_, r, _)| r["spec"]["trial"] == t["trial"])
                .expect("its run");
            let want = ate(m.as_ref().expect("m"));
            assert_eq!(t["ate"].as_f64(), Some(want));
            // The per-pose errors of the page give the analysis's ATE back
            // (positions rounded to 0.1 mm on the page).
            let e: Vec<f64> = t["e"]
                .as_array()
                .expect("e")
                .iter()
                .map(|v| v.as_f64().expect("f"))
                .collect();
            assert_eq!(e.len(), 240);
            assert!(e.iter().all(|&v| v >= 0.0), "every pose matched");
            let rms = (e.iter().map(|v| v * v).sum::<f64>() / e.len() as f64).sqrt();
            assert!((rms - want).abs() < 2e-4, "{algo}: {rms} vs {want}");
            // …and the registered positions sit on the ground truth (not in the
            // estimate's own frame, metres away).
            let p: Vec<f64> = t["p"]
                .as_array()
                .expect("p")
                .iter()
                .map(|v| v.as_f64().expect("f"))
                .collect();
            let far = (0..240)
                .filter(|&i| {
                    let q = Vector3::new(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
                    (q - gt.positions[i]).norm() > 8.0 * want
                })
                .count();
            assert_eq!(far, 0, "{algo} trial {}", t["trial"]);
        }
    }
    // Each trial row links its run page.
    for (_, rec, _) in &all {
        let key = rec["run_key"].as_str().expect("key");
        assert!(page.contains(&format!("href=\"../runs/{key}.html\"")));
    }

    // A relative --results root gives the same pages (folders shown absolute).
    let rel = evalctl_in(tmp.path())
        .args(["report", "--results", "results", "--name", "rel"])
        .output()
        .expect("start evalctl");
    ok(&rel);
    let rel_dir = results.join("reports/rel");
    let page = std::fs::read_to_string(rel_dir.join(href)).expect("sequence page");
    assert_eq!(view_data(&page)["tracks"].as_array().expect("t").len(), 6);
    let (run_dir, rec, _) = &all[0];
    let key = rec["run_key"].as_str().expect("key");
    let run_page = std::fs::read_to_string(rel_dir.join(format!("runs/{key}.html"))).expect("page");
    assert!(run_page.contains(&format!("<code data-run-dir>{}</code>", run_dir.display())));
    assert!(run_page.contains("data-plot=\"trajectory\""));
}

/// Write a TUM file of `t` under `dir`.
fn tum(dir: &Path, name: &str, t: &Track) -> String {
    let p = dir.join(name);
    std::fs::write(&p, posetools::io::tum::to_string(t)).expect("write");
    p.to_str().expect("utf8").to_string()
}

#[test]
fn plot_ref_registers_every_track_as_ape_does() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let gt = Track::synthetic(300, 30.0, 50.0, 9);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut noisy = |s: f64, frame: Sim3| {
        let mut t = Track::new();
        for i in (0..gt.len()).step_by(2) {
            let n = Vector3::new(
                rng.random_range(-s..s),
                rng.random_range(-s..s),
                rng.random_range(-s..s),
            );
            t.push(
                gt.stamps[i] + 0.002,
                gt.positions[i] + n,
                gt.orientations[i],
            );
        }
        t.transformed(&frame)
    };
    let a = noisy(
        0.01,
        Sim3::new(
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.8),
            Vector3::new(1.3, 0.0, 0.2),
            1.0,
        ),
    );
    let b = noisy(
        0.05,
        Sim3::new(
            UnitQuaternion::from_euler_angles(0.3, 0.0, -1.1),
            Vector3::new(-1.0, 2.0, 0.0),
            0.5,
        ),
    );
    let g = tum(tmp.path(), "gt.txt", &gt);
    let fa = tum(tmp.path(), "a.txt", &a);
    let fb = tum(tmp.path(), "b.txt", &b);
    let svg = tmp.path().join("ref.svg");
    for align in ["none", "se3", "sim3"] {
        let out = ok(&run_evalctl(&[
            "plot",
            &fa,
            &fb,
            "--ref",
            &g,
            "--align",
            align,
            "--names",
            "alpha,beta",
            "--out",
            svg.to_str().expect("utf8"),
        ]));
        let text = std::fs::read_to_string(&svg).expect("svg");
        assert!(
            text.contains("gt.txt (reference)"),
            "the reference is drawn"
        );
        for (name, file) in [("alpha", &fa), ("beta", &fb)] {
            let ape: Value = serde_json::from_str(&ok(&run_evalctl(&[
                "ape", &g, file, "--align", align, "--json",
            ])))
            .expect("ape json");
            let want = ape["rmse"].as_f64().expect("rmse");
            // The printed ATE is ape's, to the printed precision.
            let line = out
                .lines()
                .find(|l| l.starts_with(&format!("{name}: ATE rmse ")))
                .unwrap_or_else(|| panic!("no ATE line for {name}: {out}"));
            let got: f64 = line
                .split_whitespace()
                .nth(3)
                .and_then(|s| s.parse().ok())
                .expect("number");
            assert!(
                (got - want).abs() <= 5e-7,
                "{align} {name}: {got} vs ape {want}"
            );
            assert!(
                text.contains(&format!("{name} (ATE {want:.4} m)")),
                "{align}: legend of {name} carries its ATE {want:.4}"
            );
        }
    }
    // sim3 registers both onto the truth; none leaves them metres away.
    let ate_of = |align: &str, f: &str| -> f64 {
        let v: Value = serde_json::from_str(&ok(&run_evalctl(&[
            "ape", &g, f, "--align", align, "--json",
        ])))
        .expect("json");
        v["rmse"].as_f64().expect("rmse")
    };
    assert!(ate_of("sim3", &fb) < 0.06 && ate_of("none", &fb) > 0.5);

    // Other formats the analysis commands read: EuRoC csv (nanosecond stamps).
    let mut csv = String::from("#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n");
    for i in 0..a.len() {
        let (p, q) = (a.positions[i], a.orientations[i]);
        csv += &format!(
            "{},{},{},{},{},{},{},{}\n",
            (a.stamps[i] * 1e9).round() as i64,
            p.x,
            p.y,
            p.z,
            q.w,
            q.i,
            q.j,
            q.k
        );
    }
    let fc = tmp.path().join("a.csv");
    std::fs::write(&fc, csv).expect("csv");
    let out = ok(&run_evalctl(&[
        "plot",
        fc.to_str().expect("utf8"),
        "--ref",
        &g,
        "--align",
        "se3",
        "--out",
        svg.to_str().expect("utf8"),
    ]));
    assert!(out.contains("a.csv: ATE rmse "), "{out}");

    // Errors name the file and what to do.
    let bad = run_evalctl(&["plot", &fa, "--align", "se3"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--ref"));
    let far = tum(tmp.path(), "late.txt", &{
        let mut t = a.clone();
        t.shift_time(1e4);
        t
    });
    let bad = run_evalctl(&["plot", &far, "--ref", &g, "--align", "se3"]);
    assert!(!bad.status.success());
    let e = String::from_utf8_lossy(&bad.stderr);
    assert!(e.contains("late.txt") && e.contains("gt.txt"), "{e}");
}

/// An RGB screenshot of `url` at `w`×`h`.
struct Shot {
    w: usize,
    rgb: Vec<[u8; 3]>,
}

impl Shot {
    fn take(bin: &Path, url: &str, (w, h): (u32, u32), tmp: &Path, keep: Option<&Path>) -> Shot {
        let path = tmp.join(format!("shot-{}.png", rand::random::<u32>()));
        let shot = format!("--screenshot={}", path.display());
        let size = format!("--window-size={w},{h}");
        chromium::run_with_software_webgl(bin, &[&shot, &size, url], tmp);
        let bytes = std::fs::read(&path).expect("screenshot written");
        if let Some(k) = keep {
            std::fs::write(k, &bytes).expect("keep screenshot");
        }
        let mut reader = png::Decoder::new(std::io::Cursor::new(&bytes))
            .read_info()
            .expect("png");
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).expect("frame");
        assert_eq!((info.width, info.height), (w, h));
        let n = info.color_type.samples();
        let rgb = buf[..info.buffer_size()]
            .chunks(n)
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        Shot { w: w as usize, rgb }
    }

    /// Pixels within `tol` of `c` in every channel.
    fn count(&self, c: [u8; 3], tol: u8) -> usize {
        self.rgb
            .iter()
            .filter(|p| (0..3).all(|k| p[k].abs_diff(c[k]) <= tol))
            .count()
    }

    /// Non-white pixels.
    fn ink(&self) -> usize {
        self.rgb
            .iter()
            .filter(|p| p.iter().any(|&c| c < 235))
            .count()
    }

    /// The bounding box (x0, y0, x1, y1) of the pixels near `c`.
    fn bbox(&self, c: [u8; 3], tol: u8) -> Option<(usize, usize, usize, usize)> {
        let mut b: Option<(usize, usize, usize, usize)> = None;
        for (i, p) in self.rgb.iter().enumerate() {
            if (0..3).all(|k| p[k].abs_diff(c[k]) <= tol) {
                let (x, y) = (i % self.w, i / self.w);
                b = Some(match b {
                    None => (x, y, x, y),
                    Some((a, bb, cc, d)) => (a.min(x), bb.min(y), cc.max(x), d.max(y)),
                });
            }
        }
        b
    }
}

fn hex(s: &str) -> [u8; 3] {
    let v = u32::from_str_radix(s.trim_start_matches('#'), 16).expect("hex colour");
    [(v >> 16) as u8, (v >> 8) as u8, v as u8]
}

/// The 3D view in headless Chromium: it draws (the trajectories' own colours
/// where the tracks are), the fragment moves the camera, and hiding an
/// algorithm removes its colour. With `EVALCTL_PAGE_SHOTS=<dir>` the run-page and
/// sequence-page screenshots are kept there (docs/img/ holds the ones docs/results.md shows).
#[test]
fn the_3d_view_draws_follows_the_fragment_and_toggles_in_headless_chromium() {
    let Some(bin) = chromium::find_or_skip() else {
        return;
    };
    let tmp = tempfile::tempdir().expect("tempdir");
    let results = write_tree(tmp.path());
    let dir = report(&results);
    let page_path = dir.join("sequences/synth--loop.html");
    let page = std::fs::read_to_string(&page_path).expect("page");
    let view = view_data(&page);
    let colour = |algo: &str| -> [u8; 3] {
        hex(view["tracks"]
            .as_array()
            .expect("tracks")
            .iter()
            .find(|t| t["algorithm"] == algo)
            .expect("track")["color"]
            .as_str()
            .expect("colour"))
    };
    let gt = hex(view["gt_color"].as_str().expect("gt colour"));
    let (steady, wobbly) = (colour("steady"), colour("wobbly"));
    let url = format!("file://{}", page_path.display());

    // The script ran and drew (its element says so in the rendered DOM).
    let dom = chromium::run_with_software_webgl(
        &bin,
        &["--dump-dom", &format!("{url}#full=1")],
        tmp.path(),
    );
    let dom = String::from_utf8_lossy(&dom.stdout);
    assert!(
        dom.contains("data-state=\"drawn\""),
        "3D view not drawn: {}",
        {
            let i = dom.find("id=\"view3d\"").unwrap_or(0);
            &dom[i..(i + 400).min(dom.len())]
        }
    );

    let size = (800, 600);
    let base = "#full=1&legend=0";
    let a = Shot::take(
        &bin,
        &format!("{url}{base}&az=30&el=20"),
        size,
        tmp.path(),
        None,
    );
    let b = Shot::take(
        &bin,
        &format!("{url}{base}&az=120&el=60&zoom=1.5"),
        size,
        tmp.path(),
        None,
    );
    let hidden = Shot::take(
        &bin,
        &format!("{url}{base}&az=30&el=20&hide=wobbly"),
        size,
        tmp.path(),
        None,
    );
    let (ns, nw, ng) = (a.count(steady, 8), a.count(wobbly, 8), a.count(gt, 8));
    eprintln!("steady {ns}, wobbly {nw}, ground truth {ng} px");
    for (what, n) in [("steady", ns), ("wobbly", nw), ("ground truth", ng)] {
        assert!(n > 150, "{what}: only {n} pixels of its colour");
    }
    // The tracks lie on the ground truth: their pixels share its bounding box.
    let (gb, sb) = (
        a.bbox(gt, 8).expect("gt"),
        a.bbox(steady, 8).expect("steady"),
    );
    let inside = |b: (usize, usize, usize, usize)| {
        b.0 + 40 >= gb.0 && b.1 + 40 >= gb.1 && b.2 <= gb.2 + 40 && b.3 <= gb.3 + 40
    };
    assert!(inside(sb), "steady {sb:?} vs ground truth {gb:?}");
    // The whole drawing spans a good part of the window at zoom 1.
    assert!(gb.2 - gb.0 > 200, "ground truth spans {gb:?}");
    // Another fragment, another picture.
    let differ = a.rgb.iter().zip(&b.rgb).filter(|(x, y)| x != y).count();
    assert!(
        differ > 2000,
        "only {differ} pixels differ between two views"
    );
    assert!(b.ink() > a.ink(), "zoom 1.5 fills more of the window");
    // Hiding an algorithm removes its colour, the others stay.
    assert_eq!(hidden.count(wobbly, 8), 0, "wobbly still drawn");
    assert!(hidden.count(steady, 8) > 150);
    assert!(hidden.count(gt, 8) > 150);
    // Colour by ATE: the algorithms' own colours give way to the colour map.
    let by_ate = Shot::take(
        &bin,
        &format!("{url}{base}&az=30&el=20&color=ate"),
        size,
        tmp.path(),
        None,
    );
    assert!(by_ate.count(steady, 8) < ns / 10 && by_ate.count(wobbly, 8) < nw / 10);
    assert!(by_ate.count(gt, 8) > 150);

    // The pages as people see them (docs/results.md's screenshots when asked for).
    let keep = std::env::var_os("EVALCTL_PAGE_SHOTS").map(PathBuf::from);
    let seq_shot = keep.as_ref().map(|d| d.join("sequence-page.png"));
    let run_shot = keep.as_ref().map(|d| d.join("run-page.png"));
    let s = Shot::take(
        &bin,
        &format!("{url}#az=-50&el=35"),
        (1100, 1760),
        tmp.path(),
        seq_shot.as_deref(),
    );
    assert!(s.ink() > 50_000, "sequence page ink {}", s.ink());
    let run_key = view["tracks"][0]["run_key"].as_str().expect("key");
    let run_url = format!(
        "file://{}",
        dir.join(format!("runs/{run_key}.html")).display()
    );
    let r = Shot::take(
        &bin,
        &run_url,
        (1100, 1500),
        tmp.path(),
        run_shot.as_deref(),
    );
    assert!(r.ink() > 50_000, "run page ink {}", r.ink());
}
