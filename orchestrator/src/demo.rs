//! `evalctl demo`: the whole pipeline on the built-in default, in minutes.
//!
//! A new user with no datasets, no Docker and no GPU runs one command and sees
//! every stage work, through the same library calls as the individual commands:
//!
//! 1. **datasets** — [`crate::fetch::ensure_sequences`] on the `synthetic`
//!    dataset of `datasets.yaml`: its adapter renders the sequence with
//!    [`crate::adapt::synth`] (once; later demos reuse it);
//! 2. **installation** — [`crate::algos::prepare`] creates the algorithms'
//!    Python environment (the pinned `pyorbslam3` wheel) and the ORB
//!    vocabulary, once;
//! 3. **execution + analysis** — `evalctl run` itself
//!    ([`crate::batch::RunArgs`]): plan algorithms × sequence × trials with
//!    run keys, execute on the local executor bounded by timeout, watchdog and
//!    signal ladder, and hand every run to the analysis (metrics.json);
//! 4. **summary** — from the results store alone (run.json + metrics.json):
//!    per algorithm the median and min–max over trials of M1–M6 and ATE,
//!    ranked by median M3 (ties: lower ATE), printed and written as Markdown
//!    to `<results>/reports/<name>/summary.md`, beside the full HTML report
//!    of [`crate::report::generate`] (every metric, charts).
//!
//! Resumable like `evalctl run`: a second demo skips the runs that already
//! succeeded (their keys are unchanged) and only rebuilds the report.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use std::collections::BTreeMap;

use anyhow::{bail, Context};

use crate::batch::{RunArgs, SlurmArgs};
use crate::exec::ExecutorKind;
use crate::fetch::{ensure_sequences, FetchOptions, SequenceSelection};
use crate::manifest::algorithms::AlgorithmsManifest;
use crate::manifest::datasets::DatasetsManifest;
use crate::store::{self, Metrics, RunState};

/// What to run. [`DemoOptions::default_in`] is `evalctl demo` without arguments.
#[derive(Debug, Clone)]
pub struct DemoOptions {
    /// Folder holding `datasets.yaml` and `algorithms.yaml`.
    pub repo: PathBuf,
    pub data_root: PathBuf,
    pub results: PathBuf,
    pub dataset: String,
    pub sequence: String,
    pub algorithms: Vec<String>,
    pub trials: u32,
    /// Runs at a time on the local executor ([`default_jobs`]).
    pub jobs: usize,
    /// Report folder name under `<results>/reports/`.
    pub report_name: String,
    /// The dataset manifest (default `<repo>/datasets.yaml`; its
    /// `datasets.local.yaml` from `evalctl datasets add` is read too).
    pub datasets_manifest: Option<PathBuf>,
}

impl DemoOptions {
    /// The no-argument demo: both ORB-SLAM3 variants × 3 trials on the
    /// synthetic room, with the manifests and runners of `repo` (a checkout or
    /// evalctl's built-in tree, [`crate::builtin::resolve`]) and data and
    /// results in `workdir` (`<workdir>/data`, `<workdir>/results`) — never
    /// in `repo`, which may be evalctl's cache.
    pub fn default_in(repo: &Path, workdir: &Path) -> DemoOptions {
        DemoOptions {
            repo: repo.to_path_buf(),
            data_root: workdir.join("data"),
            results: workdir.join("results"),
            dataset: "synthetic".into(),
            sequence: "room_s1_300f_30hz".into(),
            algorithms: vec!["orb_slam3_mono".into(), "orb_slam3_rgbd".into()],
            trials: 3,
            jobs: default_jobs(),
            report_name: "demo".into(),
            datasets_manifest: None,
        }
    }
}

/// The demo's runs at a time: two where the machine has two cores or more.
/// A run's figures do not depend on it — the runner feeds frame k at its
/// sequence time or, when the tracker lags, as soon as the previous one is
/// done, never dropping one, and every metric is computed from the
/// sequence's timestamps — but the demo takes half as long on two cores.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().min(2))
}

/// What the demo produced.
#[derive(Debug, Clone)]
pub struct DemoOutcome {
    /// One row per algorithm, ranked.
    pub rows: Vec<Row>,
    /// `<results>/reports/<name>/summary.md`.
    pub summary: PathBuf,
    /// `<results>/reports/<name>/report.html` (the reports area's HTML report).
    pub html: Option<PathBuf>,
    pub sequence_dir: PathBuf,
    /// Exit code of the run stage (0: every run succeeded).
    pub runs_exit: ExitCode,
    pub seconds: f64,
}

/// The GL/X runtime libraries the pyorbslam3 wheel links but does not ship
/// (scripts/setup-demo installs them), with the Debian package of each.
pub const WHEEL_LIBRARIES: [(&str, &str); 7] = [
    ("libGL.so.1", "libgl1"),
    ("libEGL.so.1", "libegl1"),
    ("libOpenGL.so.0", "libopengl0"),
    ("libSM.so.6", "libsm6"),
    ("libICE.so.6", "libice6"),
    ("libX11.so.6", "libx11-6"),
    ("libXext.so.6", "libxext6"),
];

/// Where the prerequisite check looks: the `PATH` for the interpreter and the
/// library folders for the wheel's shared libraries. [`Probe::from_env`] is this
/// machine; tests pass their own (a PATH without python3, an empty library
/// folder through `EVALCTL_LIBRARY_DIRS`).
#[derive(Debug, Clone)]
pub struct Probe {
    pub path: std::ffi::OsString,
    pub lib_dirs: Vec<PathBuf>,
    /// The interpreter that creates the environments ([`crate::algos::base_python`]).
    pub python: String,
}

impl Probe {
    /// This process's `PATH`; the library folders of `EVALCTL_LIBRARY_DIRS`
    /// (colon separated) when set, else `LD_LIBRARY_PATH` and the dynamic
    /// loader's standard folders (Debian multiarch included).
    pub fn from_env() -> Probe {
        let split = |v: std::ffi::OsString| std::env::split_paths(&v).collect::<Vec<PathBuf>>();
        let lib_dirs = match std::env::var_os("EVALCTL_LIBRARY_DIRS") {
            Some(v) => split(v),
            None => {
                let mut d = std::env::var_os("LD_LIBRARY_PATH")
                    .map(split)
                    .unwrap_or_default();
                let arch = format!("{}-linux-gnu", std::env::consts::ARCH);
                for base in ["/lib", "/usr/lib", "/usr/local/lib"] {
                    d.push(Path::new(base).join(&arch));
                    d.push(PathBuf::from(base));
                }
                d.extend(["/lib64", "/usr/lib64"].map(PathBuf::from));
                d
            }
        };
        Probe {
            path: std::env::var_os("PATH").unwrap_or_default(),
            lib_dirs,
            python: crate::algos::base_python(),
        }
    }

    /// The interpreter's file: itself when it names a path, else the first
    /// executable of that name on `path`.
    fn find_python(&self) -> Option<PathBuf> {
        use std::os::unix::fs::PermissionsExt;
        let exe = |p: &Path| {
            p.metadata()
                .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        };
        if self.python.contains('/') {
            let p = PathBuf::from(&self.python);
            return exe(&p).then_some(p);
        }
        std::env::split_paths(&self.path)
            .map(|d| d.join(&self.python))
            .find(|p| exe(p))
    }
}

/// A prerequisite of the demo this machine lacks.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Missing {
    /// What is missing, for people.
    pub what: String,
    /// The Debian package that provides it.
    pub package: &'static str,
}

/// What `evalctl demo` needs before it starts (the algorithms with a managed
/// Python environment only): the interpreter, its `venv` + `ensurepip`
/// (python3-venv on Debian), and the wheel's GL/X runtime libraries.
pub fn check_prerequisites(probe: &Probe) -> Vec<Missing> {
    let mut missing = Vec::new();
    match probe.find_python() {
        None => missing.push(Missing {
            what: format!("{} (not on PATH)", probe.python),
            package: "python3",
        }),
        Some(py) => {
            let venv = std::process::Command::new(&py)
                .args(["-c", "import venv, ensurepip"])
                .env("PATH", &probe.path)
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .status()
                .is_ok_and(|s| s.success());
            if !venv {
                missing.push(Missing {
                    what: format!(
                        "the venv module of {} (import venv, ensurepip)",
                        py.display()
                    ),
                    package: "python3-venv",
                });
            }
        }
    }
    for (lib, package) in WHEEL_LIBRARIES {
        if !probe.lib_dirs.iter().any(|d| d.join(lib).exists()) {
            missing.push(Missing {
                what: format!("{lib} (the pyorbslam3 wheel links it)"),
                package,
            });
        }
    }
    missing
}

/// The error for missing prerequisites: each one with its package, and the
/// commands that install them.
pub fn prerequisites_error(missing: &[Missing]) -> String {
    let mut s = String::from("evalctl demo: this machine lacks what the demo needs:\n");
    for m in missing {
        s += &format!("  - {} — Debian package {}\n", m.what, m.package);
    }
    let mut packages: Vec<&str> = missing.iter().map(|m| m.package).collect();
    packages.dedup();
    s += &format!(
        "Install them with:\n  sudo apt-get install -y {}\n\
         or run `bash scripts/setup-demo` (installs only what the demo needs).",
        packages.join(" ")
    );
    s
}

/// Run the demo pipeline. `say` receives one line per stage.
pub fn run(o: &DemoOptions, say: &(dyn Fn(&str) + Sync)) -> anyhow::Result<DemoOutcome> {
    let start = Instant::now();
    let datasets_yaml = o
        .datasets_manifest
        .clone()
        .unwrap_or_else(|| o.repo.join("datasets.yaml"));
    let algorithms_yaml = o.repo.join("algorithms.yaml");

    let dm = DatasetsManifest::load(&datasets_yaml)?;
    let am = AlgorithmsManifest::load(&algorithms_yaml)?;
    // `--dataset tum`, `--algo orb_slam3`: the dataset's own name and the
    // group's members from here on.
    let o = &DemoOptions {
        dataset: dm.canonical_name(&o.dataset),
        algorithms: am.expand(&o.algorithms).map_err(anyhow::Error::msg)?,
        ..o.clone()
    };
    // Prerequisites first: a missing library must not surface as a failed
    // install after the sequence was rendered.
    let needs_python = o.algorithms.iter().any(|name| {
        am.get(name)
            .is_ok_and(|a| crate::algos::env_for_algorithm(a, &o.repo).is_some())
    });
    if needs_python {
        let missing = check_prerequisites(&Probe::from_env());
        if !missing.is_empty() {
            bail!("{}", prerequisites_error(&missing));
        }
    }
    // The algorithms' Python environments (venv + pip: mostly waiting on the
    // index and unpacking wheels) are made while the sequence is prepared
    // (rendering: CPU); stage 2 then finds them installed.
    let mut envs: Vec<(String, crate::algos::PythonEnv)> = Vec::new();
    for name in &o.algorithms {
        let algo = am.get(name).map_err(anyhow::Error::msg)?;
        if let Some(env) = crate::algos::env_for_algorithm(algo, &o.repo) {
            if !env.is_installed() && !envs.iter().any(|(_, e)| e.dir == env.dir) {
                envs.push((name.clone(), env));
            }
        }
    }
    say(&format!(
        "[1/4] dataset {}/{}{}",
        o.dataset,
        o.sequence,
        if envs.is_empty() {
            ""
        } else {
            " (the Python environment is installed meanwhile)"
        }
    ));
    let selection = SequenceSelection {
        globs: vec![o.sequence.clone()],
        ..Default::default()
    };
    let opts = FetchOptions {
        data_root: o.data_root.clone(),
        ..FetchOptions::default()
    };
    let (seqs, installed) = std::thread::scope(|scope| {
        let installer = scope.spawn(|| -> anyhow::Result<()> {
            for (name, env) in &envs {
                crate::algos::ensure_env(env, &|m| say(&format!("      {m}")))
                    .with_context(|| format!("installing algorithm {name}"))?;
            }
            Ok(())
        });
        let seqs = ensure_sequences(&dm, &o.dataset, &selection, &opts);
        let installed = installer
            .join()
            .unwrap_or_else(|_| Err(anyhow::anyhow!("the environment installer panicked")));
        (seqs, installed)
    });
    let seqs = seqs?;
    installed?;
    let Some(seq) = seqs.into_iter().next() else {
        bail!("dataset {} has no sequence {}", o.dataset, o.sequence);
    };
    if seq.fetched {
        say(&format!("      prepared {}", seq.path.display()));
    }

    say("[2/4] algorithms: Python environment and ORB vocabulary");
    for name in &o.algorithms {
        let algo = am.get(name).map_err(anyhow::Error::msg)?;
        crate::algos::prepare(name, algo, &o.repo, &|m| say(&format!("      {m}")))?;
    }

    say(&format!(
        "[3/4] running {} × {} trial(s) on the local executor, analysing each run",
        o.algorithms.join(", "),
        o.trials
    ));
    let args = RunArgs {
        algo: o.algorithms.clone(),
        dataset: o.dataset.clone(),
        sequences: vec![o.sequence.clone()],
        exclude: Vec::new(),
        tags: Vec::new(),
        trials: o.trials,
        jobs: o.jobs.max(1),
        executor: ExecutorKind::Local,
        results: o.results.clone(),
        data_root: o.data_root.clone(),
        manifest: algorithms_yaml.clone(),
        force: false,
        retry_failed: false,
        dry_run: false,
        slurm: SlurmArgs::default(),
    };
    // `planned`: exactly the runs this configuration plans. Runs of an earlier
    // one (another vocabulary, other parameters, more trials) stay in the tree
    // but are not mixed into the figures.
    let (runs_exit, planned) = crate::batch::run_batch(args)?;

    say("[4/4] summary");
    let rows = summarise(&planned, &o.algorithms);
    let report_dir = o.results.join("reports").join(&o.report_name);
    let md = summary_markdown(
        &o.dataset,
        &o.sequence,
        o.algorithms.len(),
        o.trials as usize,
        &rows,
    );
    let summary = report_dir.join("summary.md");
    crate::fsutil::write_atomic(&summary, md.as_bytes())?;
    // The full report (tables of every metric, charts, HTML) of the reports area.
    let html = match crate::report::generate(&crate::report::ReportOptions {
        results: o.results.clone(),
        dataset: Some(o.dataset.clone()),
        name: o.report_name.clone(),
        only: Some(planned),
        tex_columns: None,
    }) {
        Ok(out) => Some(out.dir.join("report.html")).filter(|p| p.is_file()),
        Err(e) => {
            say(&format!("      the HTML report could not be written: {e}"));
            None
        }
    };
    Ok(DemoOutcome {
        rows,
        summary,
        html,
        sequence_dir: seq.path,
        runs_exit,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// Median, min and max of one metric over the analysed trials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    pub n: usize,
    pub median: f64,
    pub min: f64,
    pub max: f64,
}

impl Spread {
    /// `None` for no finite value. The median of an even count is the mean of
    /// the two middle values (numpy's `median`).
    pub fn of(values: &[f64]) -> Option<Spread> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Some(Spread {
            n,
            median,
            min: v[0],
            max: v[n - 1],
        })
    }
}

/// One algorithm's trials on the demo's sequence.
#[derive(Debug, Clone)]
pub struct Row {
    pub algorithm: String,
    pub rank: Option<usize>,
    pub runs: usize,
    pub analysed: usize,
    /// Run states with counts (`analysed`, `timed_out`, …).
    pub states: BTreeMap<String, usize>,
    /// By column key of [`COLUMNS`].
    pub metrics: BTreeMap<&'static str, Spread>,
}

/// A column of the summary: key, header, value, and whether it is a fraction shown in percent.
pub struct Column {
    pub key: &'static str,
    pub header: &'static str,
    pub value: fn(&Metrics) -> Option<f64>,
    pub percent: bool,
}

/// The summary's columns: the thesis metrics M1–M6 and the ATE rmse.
pub const COLUMNS: [Column; 9] = [
    Column {
        key: "m1",
        header: "M1 [%]",
        value: |m| m.m1,
        percent: true,
    },
    Column {
        key: "m2_u1",
        header: "M2(u1) [%]",
        value: |m| m.m2_u1,
        percent: true,
    },
    Column {
        key: "m2_u2",
        header: "M2(u2) [%]",
        value: |m| m.m2_u2,
        percent: true,
    },
    Column {
        key: "m3",
        header: "M3",
        value: |m| m.m3,
        percent: false,
    },
    Column {
        key: "m3_star",
        header: "M3*",
        value: |m| m.m3_star,
        percent: false,
    },
    Column {
        key: "m4",
        header: "M4 [m]",
        value: |m| m.m4,
        percent: false,
    },
    Column {
        key: "m5",
        header: "M5 [s]",
        value: |m| m.m5,
        percent: false,
    },
    Column {
        key: "m6",
        header: "M6 [s]",
        value: |m| m.m6.flatten(),
        percent: false,
    },
    Column {
        key: "ate_rmse",
        header: "ATE rmse [m]",
        value: |m| m.ate.map(|a| a.rmse),
        percent: false,
    },
];

fn show(c: &Column, v: f64) -> String {
    if c.percent {
        format!("{:.1}", 100.0 * v)
    } else if c.key.starts_with("m3") {
        format!("{v:.3}")
    } else if c.key == "m5" || c.key == "m6" {
        format!("{v:.2}")
    } else {
        format!("{v:.4}")
    }
}

/// Collect the runs in `run_dirs` (run.json + metrics.json) per algorithm of
/// `algorithms` and rank them by median M3 (higher first; ties: lower median ATE).
pub fn summarise(run_dirs: &[PathBuf], algorithms: &[String]) -> Vec<Row> {
    let mut rows: Vec<Row> = algorithms
        .iter()
        .map(|a| Row {
            algorithm: a.clone(),
            rank: None,
            runs: 0,
            analysed: 0,
            states: BTreeMap::new(),
            metrics: BTreeMap::new(),
        })
        .collect();
    let mut values: Vec<BTreeMap<&'static str, Vec<f64>>> = vec![BTreeMap::new(); rows.len()];
    for (dir, record) in run_dirs.iter().zip(store::scan::load_many(run_dirs)) {
        let Some(Ok(rec)) = &record else { continue };
        let Some(i) = rows.iter().position(|r| r.algorithm == rec.spec.algorithm) else {
            continue;
        };
        rows[i].runs += 1;
        *rows[i]
            .states
            .entry(rec.state.as_str().to_string())
            .or_default() += 1;
        if rec.state != RunState::Analysed {
            continue;
        }
        let Ok(m) = Metrics::load(dir) else {
            continue;
        };
        rows[i].analysed += 1;
        for c in &COLUMNS {
            if let Some(v) = (c.value)(&m) {
                values[i].entry(c.key).or_default().push(v);
            }
        }
    }
    for (row, vals) in rows.iter_mut().zip(values) {
        for (k, v) in vals {
            if let Some(s) = Spread::of(&v) {
                row.metrics.insert(k, s);
            }
        }
    }
    let key = |r: &Row| {
        (
            r.metrics.get("m3").map(|s| s.median),
            r.metrics.get("ate_rmse").map(|s| s.median),
        )
    };
    rows.sort_by(|a, b| {
        let ((ma, ea), (mb, eb)) = (key(a), key(b));
        match (ma, mb) {
            (Some(x), Some(y)) => y.total_cmp(&x).then(
                ea.unwrap_or(f64::INFINITY)
                    .total_cmp(&eb.unwrap_or(f64::INFINITY)),
            ),
            (Some(_), None) => std::cmp::Ordering::Less,
            (None, Some(_)) => std::cmp::Ordering::Greater,
            (None, None) => a.algorithm.cmp(&b.algorithm),
        }
    });
    let mut next = 1;
    for r in &mut rows {
        if r.metrics.contains_key("m3") {
            r.rank = Some(next);
            next += 1;
        }
    }
    rows
}

fn cells(rows: &[Row]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut header = vec![
        "rank".to_string(),
        "algorithm".to_string(),
        "trials".to_string(),
    ];
    header.extend(COLUMNS.iter().map(|c| c.header.to_string()));
    out.push(header);
    for r in rows {
        let mut line = vec![
            r.rank.map_or("–".into(), |k| k.to_string()),
            r.algorithm.clone(),
            format!("{}/{}", r.analysed, r.runs),
        ];
        for c in &COLUMNS {
            line.push(match r.metrics.get(c.key) {
                Some(s) if s.n > 1 && s.min != s.max => {
                    format!(
                        "{} [{}–{}]",
                        show(c, s.median),
                        show(c, s.min),
                        show(c, s.max)
                    )
                }
                Some(s) => show(c, s.median),
                None if c.key == "m6" && r.analysed > 0 => "never".into(),
                None => "–".into(),
            });
        }
        out.push(line);
    }
    out
}

/// The summary as a Markdown table.
/// `summary.md`: the table, and what the trials let the report's tests decide.
pub fn summary_markdown(
    dataset: &str,
    sequence: &str,
    algorithms: usize,
    trials: usize,
    rows: &[Row],
) -> String {
    let mut md = format!(
        "# evalctl demo: {} / {}\n\nMedian [min–max] over trials, ranked by \
         median M3 (u1 = 1 cm, u2 = 10 cm).\n\n{}",
        crate::report::escape::markdown(dataset),
        crate::report::escape::markdown(sequence),
        markdown_table(rows)
    );
    if let Some(d) = crate::report::confidence::decidability(algorithms, trials) {
        md.push_str(&format!(
            "\n{d} The report's \"Ranking with confidence\" says which test decided.\n"
        ));
    }
    md
}

pub fn markdown_table(rows: &[Row]) -> String {
    let c = cells(rows);
    let mut out = String::new();
    use crate::report::escape::markdown as esc;
    for (n, line) in c.iter().enumerate() {
        // Column 1 is the algorithm's name; the others are evalctl's own text.
        let line: Vec<String> = line
            .iter()
            .enumerate()
            .map(|(i, s)| if i == 1 { esc(s) } else { s.clone() })
            .collect();
        out.push_str(&format!("| {} |\n", line.join(" | ")));
        if n == 0 {
            out.push_str(&format!("|{}\n", "---|".repeat(line.len())));
        }
    }
    for r in rows {
        let states: Vec<String> = r.states.iter().map(|(s, n)| format!("{s} ×{n}")).collect();
        out.push_str(&format!(
            "\n{}: {}",
            esc(&r.algorithm),
            esc(&states.join(", "))
        ));
    }
    out.push('\n');
    out
}

/// The summary as an aligned text table (what `evalctl demo` prints).
pub fn summary_table(rows: &[Row]) -> String {
    let rows = cells(rows);
    let widths: Vec<usize> = (0..rows[0].len())
        .map(|i| rows.iter().map(|r| r[i].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for (n, r) in rows.iter().enumerate() {
        let line: Vec<String> = r
            .iter()
            .zip(&widths)
            .map(|(s, w)| format!("{s:<w$}", w = *w))
            .collect();
        out.push_str(line.join("  ").trim_end());
        out.push('\n');
        if n == 0 {
            out.push_str(&"-".repeat(widths.iter().sum::<usize>() + 2 * (widths.len() - 1)));
            out.push('\n');
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The extracted built-in tree is a usable repository: its manifests load,
    /// its runners resolve inside it, and the demo's results and data stay in
    /// the working directory.
    #[test]
    fn the_builtin_tree_loads_and_keeps_results_in_the_working_directory() {
        let work = tempfile::tempdir().expect("tempdir");
        let cache = tempfile::tempdir().expect("tempdir");
        let repo = crate::builtin::resolve(work.path(), cache.path()).expect("resolve");
        let root = repo.root().to_path_buf();
        let am =
            crate::manifest::algorithms::AlgorithmsManifest::load(&root.join("algorithms.yaml"))
                .expect("algorithms.yaml");
        let algo = am.get("orb_slam3_mono").expect("orb_slam3_mono");
        let env = crate::algos::env_for_algorithm(algo, &root).expect("managed env");
        assert!(
            env.requirements.starts_with(&root),
            "{:?}",
            env.requirements
        );
        crate::manifest::datasets::DatasetsManifest::load(&root.join("datasets.yaml"))
            .expect("datasets.yaml");
        let o = DemoOptions::default_in(&root, work.path());
        assert_eq!(o.repo, root);
        assert_eq!(o.results, work.path().join("results"));
        assert_eq!(o.data_root, work.path().join("data"));
        assert_eq!(std::fs::read_dir(work.path()).unwrap().count(), 0);
    }

    #[test]
    fn prerequisites_name_the_missing_package_and_the_command() {
        let tmp = tempfile::tempdir().expect("tempdir");
        // A PATH without python3 and an empty library folder: everything missing.
        let probe = Probe {
            path: tmp.path().as_os_str().to_owned(),
            lib_dirs: vec![tmp.path().to_path_buf()],
            python: "python3".into(),
        };
        let missing = check_prerequisites(&probe);
        let packages: Vec<&str> = missing.iter().map(|m| m.package).collect();
        assert_eq!(
            packages,
            vec![
                "python3",
                "libgl1",
                "libegl1",
                "libopengl0",
                "libsm6",
                "libice6",
                "libx11-6",
                "libxext6"
            ]
        );
        let e = prerequisites_error(&missing);
        assert!(
            e.contains("python3 (not on PATH) — Debian package python3"),
            "{e}"
        );
        assert!(
            e.contains("sudo apt-get install -y python3 libgl1 libegl1"),
            "{e}"
        );
        assert!(e.contains("bash scripts/setup-demo"), "{e}");
        // One library present (a file of that name), a python3 without venv.
        std::fs::write(tmp.path().join("libGL.so.1"), b"").expect("lib");
        let py = tmp.path().join("python3");
        std::fs::write(&py, "#!/bin/sh\nexit 1\n").expect("fake python");
        std::fs::set_permissions(&py, std::os::unix::fs::PermissionsExt::from_mode(0o755))
            .expect("chmod");
        let missing = check_prerequisites(&probe);
        assert_eq!(missing[0].package, "python3-venv", "{missing:?}");
        assert!(!missing.iter().any(|m| m.package == "libgl1"));
        assert_eq!(missing.len(), 7);
    }

    #[test]
    fn summary_says_what_the_demo_trials_can_decide() {
        // The demo's default: two ORB-SLAM3 variants × 3 trials.
        let d =
            DemoOptions::default_in(std::path::Path::new("/repo"), std::path::Path::new("/work"));
        let md = summary_markdown("synthetic", "s", d.algorithms.len(), d.trials as usize, &[]);
        let want = crate::report::confidence::decidability(d.algorithms.len(), d.trials as usize)
            .expect("two algorithms");
        assert!(md.contains(&want), "{md}");
        assert!(md.contains("U test cannot"), "{md}");
        let one = summary_markdown("synthetic", "s", 1, 3, &[]);
        assert!(!one.contains("Welch"), "{one}");
    }

    #[test]
    fn spread_of_odd_even_and_non_finite() {
        let s = Spread::of(&[3.0, 1.0, 2.0]).expect("some");
        assert_eq!((s.n, s.median, s.min, s.max), (3, 2.0, 1.0, 3.0));
        let s = Spread::of(&[4.0, f64::NAN, 1.0, 2.0, 3.0]).expect("some");
        assert_eq!((s.n, s.median), (4, 2.5));
        assert!(Spread::of(&[f64::NAN]).is_none());
    }
}

#[cfg(test)]
mod hostile_names {
    use super::*;

    /// An algorithm's name is text in summary.md: no HTML, no extra cell.
    #[test]
    fn the_summary_escapes_algorithm_names() {
        let names = ["<img src=x onerror=alert(1)>", "a|b", "x\ny"];
        let rows: Vec<Row> = names
            .iter()
            .map(|n| Row {
                algorithm: n.to_string(),
                rank: Some(1),
                runs: 1,
                analysed: 1,
                states: BTreeMap::from([("analysed".to_string(), 1)]),
                metrics: BTreeMap::new(),
            })
            .collect();
        let md = markdown_table(&rows);
        assert!(!md.contains("<img") && !md.contains("a|b"), "{md}");
        assert!(md.contains("&lt;img src=x onerror=alert(1)&gt;") && md.contains("a\\|b"));
        assert!(md.contains("x y") && !md.contains("x\ny"), "{md}");
        let cells: Vec<usize> = md
            .lines()
            .filter(|l| l.starts_with('|'))
            .map(|l| l.replace("\\|", "").matches('|').count())
            .collect();
        assert!(cells.windows(2).all(|w| w[0] == w[1]), "{md}");
    }
}
