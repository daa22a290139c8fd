//! evalctl where people work: the built binary copied out of the checkout
//! into an empty folder, with its own HOME and XDG folders (no checkout in
//! sight), as `cargo install` would leave it: `init`, a workspace's own
//! algorithm and dataset beside the built-in ones, the configuration files and
//! their precedence, `--version`, completions sourced in a real bash, man
//! pages, the `--json` outputs.

use crate::support::bin::{text, BIN};
use crate::support::files::{walk, write_executable};

use std::path::{Path, PathBuf};
use std::process::Command;

/// An installed evalctl: `<tmp>/bin/evalctl`, a home, XDG folders, a cache.
struct Installed {
    _tmp: tempfile::TempDir,
    root: PathBuf,
    bin: PathBuf,
    home: PathBuf,
    config: PathBuf,
    cache: PathBuf,
}

/// Variables of the test's own environment that would leak settings in.
const CLEARED: &[&str] = &[
    "EVALCTL_DATA_ROOT",
    "EVALCTL_RESULTS",
    "EVALCTL_MIRROR",
    "EVALCTL_EXECUTOR",
    "EVALCTL_JOBS",
    "EVALCTL_SLURM_PARTITION",
    "EVALCTL_SLURM_ACCOUNT",
    "EVALCTL_CACHE",
    "XDG_CACHE_HOME",
    "XDG_CONFIG_HOME",
    "COMPLETE",
];

impl Installed {
    fn new() -> Self {
        let tmp = tempfile::tempdir().expect("tempdir");
        let root = tmp.path().to_path_buf();
        let bin = root.join("bin/evalctl");
        std::fs::create_dir_all(bin.parent().unwrap()).unwrap();
        std::fs::copy(BIN, &bin).expect("copy evalctl");
        let (home, config, cache) = (root.join("home"), root.join("config"), root.join("cache"));
        for d in [&home, &config, &cache] {
            std::fs::create_dir_all(d).unwrap();
        }
        Installed {
            _tmp: tmp,
            root,
            bin,
            home,
            config,
            cache,
        }
    }

    /// `evalctl ARGS` in `dir`, found on PATH like an installed one.
    fn cmd(&self, dir: &Path, args: &[&str]) -> Command {
        let mut c = Command::new(&self.bin);
        c.args(args).current_dir(dir);
        self.env(&mut c);
        c
    }

    /// The installed environment: HOME, XDG folders, PATH with evalctl first.
    fn env(&self, c: &mut Command) {
        for v in CLEARED {
            c.env_remove(v);
        }
        let path = format!(
            "{}:{}",
            self.bin.parent().unwrap().display(),
            std::env::var("PATH").unwrap_or_default()
        );
        c.env("HOME", &self.home)
            .env("XDG_CONFIG_HOME", &self.config)
            .env("XDG_CACHE_HOME", &self.cache)
            .env("PATH", path);
    }

    fn ok(&self, dir: &Path, args: &[&str]) -> String {
        let out = self.cmd(dir, args).output().expect("start evalctl");
        assert!(out.status.success(), "evalctl {args:?}: {}", text(&out));
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    fn json(&self, dir: &Path, args: &[&str]) -> serde_json::Value {
        let s = self.ok(dir, args);
        serde_json::from_str(&s).unwrap_or_else(|e| panic!("evalctl {args:?}: {e}\n{s}"))
    }
}

/// Every path under `dir`, relative, sorted.
fn listing(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = walk(dir)
        .iter()
        .map(|p| p.strip_prefix(dir).unwrap().to_path_buf())
        .collect();
    v.sort();
    v
}

/// A runner of the workspace's own: the ground truth with x shifted by
/// +/-1 cm alternately, so that its ATE without alignment is exactly 1 cm.
const RUNNER: &str = r#"#!/bin/sh
set -eu
awk '!/^#/ && NF == 8 { d = (NR % 2) ? 0.01 : -0.01; printf "%s %.9f %s %s %s %s %s %s\n", $1, $2 + d, $3, $4, $5, $6, $7, $8 }' \
  "$1/groundtruth.txt" > "$3/poses.txt"
"#;

#[test]
fn a_workspace_made_by_init_runs_its_own_algorithm_on_its_own_dataset() {
    let ev = Installed::new();
    let ws = ev.root.join("study");
    let disk = ev.root.join("disk");
    let made = ev.json(
        &ev.root,
        &[
            "init",
            "study",
            "--data-root",
            disk.to_str().unwrap(),
            "--json",
        ],
    );
    assert_eq!(made["dir"], ws.display().to_string());
    for f in [
        "algorithms.yaml",
        "datasets.yaml",
        "evalctl.toml",
        "README.md",
        "runners/README.md",
        ".gitignore",
    ] {
        assert!(ws.join(f).is_file(), "{f}");
    }
    assert!(ws.join("results").is_dir() && !ws.join("data").exists());
    // A second init refuses and names what is there.
    let out = ev.cmd(&ev.root, &["init", "study"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(String::from_utf8_lossy(&out.stderr).contains("algorithms.yaml"));

    // The user's own algorithm (and one replacing a built-in name) and dataset.
    std::fs::create_dir_all(ws.join("runners/noisy")).unwrap();
    write_executable(&ws.join("runners/noisy/run"), RUNNER);
    let algos = std::fs::read_to_string(ws.join("algorithms.yaml")).unwrap();
    let own = "algorithms:\n  noisy:\n    description: ground truth +/- 1 cm\n    sensor: rgbd\n    \
               executors: [local]\n    local: {command: [runners/noisy/run]}\n    alignment: none\n  \
               orb_slam2_mono:\n    description: mine, replacing the built-in one\n    sensor: mono\n    \
               executors: [local]\n    local: {command: [runners/noisy/run]}\n";
    std::fs::write(
        ws.join("algorithms.yaml"),
        algos.replace("algorithms: {}\n", own),
    )
    .unwrap();
    let sets = std::fs::read_to_string(ws.join("datasets.yaml")).unwrap();
    let own =
        "datasets:\n  mine:\n    kind: synthetic\n    sequences:\n      - name: tiny\n        \
               params: {seed: 5, frames: 12, fps: 10, width: 160, height: 120}\n";
    std::fs::write(
        ws.join("datasets.yaml"),
        sets.replace("datasets: {}\n", own),
    )
    .unwrap();

    // Listed beside the built-in ones, each with where it came from.
    let list = ev.ok(&ws, &["algorithms", "list"]);
    let line = |name: &str| {
        list.lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("{name} not listed:\n{list}"))
            .to_string()
    };
    assert!(line("noisy").contains("[own]"), "{list}");
    assert!(
        line("orb_slam2_mono").contains("[own (replaces built-in)]"),
        "{list}"
    );
    assert!(line("orb_slam3_mono").contains("[built-in]"), "{list}");
    let sets = ev.json(&ws, &["datasets", "list", "--json"]);
    let row = |name: &str| {
        sets.as_array()
            .unwrap()
            .iter()
            .find(|r| r["name"] == name)
            .unwrap_or_else(|| panic!("{name}: {sets}"))
            .clone()
    };
    assert_eq!(row("mine")["origin"], "own");
    assert_eq!(row("mine")["sequences"], 1);
    assert_eq!(row("mine")["fetched"], 0);
    assert_eq!(row("tum_rgbd")["origin"], "builtin");
    assert_eq!(row("synthetic")["kind"], "synthetic");

    // Run: the data goes to the configured data root, results into the workspace.
    ev.ok(&ws, &["run", "--algo", "noisy", "--dataset", "mine"]);
    assert!(disk.join("mine/tiny/rgb.txt").is_file());
    let show = ev.json(&ws, &["datasets", "show", "mine", "--json"]);
    assert_eq!(show["kind"], "synthetic");
    assert_eq!(show["sequences"][0]["name"], "tiny");
    assert_eq!(show["sequences"][0]["fetched"], true);
    assert_eq!(
        show["sequences"][0]["path"],
        disk.join("mine/tiny").display().to_string()
    );
    let status = ev.json(&ws, &["status", "--json"]);
    let runs = status.as_array().expect("status is a list");
    assert_eq!(runs.len(), 1, "{status}");
    assert_eq!(runs[0]["state"], "analysed", "{status}");
    assert_eq!(runs[0]["execution_state"], "succeeded", "{status}");
    let metrics: Vec<PathBuf> = listing(&ws.join("results"))
        .into_iter()
        .filter(|p| p.ends_with("analysis/metrics.json"))
        .collect();
    assert_eq!(metrics.len(), 1, "{metrics:?}");
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(ws.join("results").join(&metrics[0])).unwrap())
            .unwrap();
    assert_eq!(m["algorithm"], "noisy");
    assert_eq!(m["alignment"], "none");
    assert_eq!(m["n_matched"], 12);
    let rmse = m["ate"]["rmse"].as_f64().unwrap();
    assert!((rmse - 0.01).abs() < 1e-7, "ATE {rmse}");

    let rep = ev.json(&ws, &["report", "--json"]);
    assert_eq!(rep["runs"], 1);
    assert_eq!(rep["analysed"], 1);
    let html = PathBuf::from(rep["html"].as_str().unwrap());
    assert_eq!(html, ws.join("results/reports/latest/report.html"));
    assert!(html.is_file());
    assert!(rep["files"]
        .as_array()
        .unwrap()
        .iter()
        .any(|f| f == "report.md"));

    // Nothing written outside the workspace, the data root, the home and the cache.
    let top: Vec<PathBuf> = std::fs::read_dir(&ev.root)
        .unwrap()
        .flatten()
        .map(|e| PathBuf::from(e.file_name()))
        .collect();
    let mut top = top;
    top.sort();
    let want: Vec<PathBuf> = ["bin", "cache", "config", "disk", "home", "study"]
        .iter()
        .map(PathBuf::from)
        .collect();
    assert_eq!(top, want);
    assert_eq!(
        listing(&ev.root.join("bin")),
        vec![PathBuf::from("evalctl")]
    );
    assert!(listing(&ev.config).is_empty());
}

#[test]
fn configuration_precedence_is_flag_env_workspace_user_default() {
    let ev = Installed::new();
    let ws = ev.root.join("ws");
    std::fs::create_dir_all(ev.config.join("evalctl")).unwrap();
    std::fs::write(
        ev.config.join("evalctl/config.toml"),
        "data_root = \"~/slamdata\"\nresults = \"/user/results\"\nmirror = \"file:///user/mirror\"\n\
         executor = \"docker\"\njobs = 3\n[slurm]\npartition = \"user-p\"\naccount = \"user-a\"\n",
    )
    .unwrap();
    std::fs::create_dir_all(&ws).unwrap();
    std::fs::write(
        ws.join("evalctl.toml"),
        "results = \"res\"\nexecutor = \"local\"\njobs = 5\n[slurm]\npartition = \"ws-p\"\n",
    )
    .unwrap();
    let show = |env: &[(&str, &str)], flags: &[&str]| {
        let mut args = vec!["config", "show", "--json"];
        args.extend_from_slice(flags);
        let mut c = ev.cmd(&ws, &args);
        c.envs(env.iter().copied());
        let out = c.output().unwrap();
        assert!(out.status.success(), "{}", text(&out));
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let user_file = ev.config.join("evalctl/config.toml").display().to_string();
    let ws_file = ws.join("evalctl.toml").display().to_string();
    let check = |v: &serde_json::Value, key: &str, value: Option<&str>, kind: &str| {
        let e = &v[key];
        assert_eq!(e["value"].as_str(), value, "{key}: {v}");
        assert_eq!(e["source"]["kind"], kind, "{key}: {v}");
        match kind {
            "user" => assert_eq!(e["source"]["file"], user_file.as_str()),
            "workspace" => assert_eq!(e["source"]["file"], ws_file.as_str()),
            _ => {}
        }
    };
    let home_data = ev.home.join("slamdata").display().to_string();
    let ws_res = ws.join("res").display().to_string();

    // Files only: workspace over user.
    let v = show(&[], &[]);
    check(&v, "data_root", Some(&home_data), "user");
    check(&v, "results", Some(&ws_res), "workspace");
    check(&v, "mirror", Some("file:///user/mirror"), "user");
    check(&v, "executor", Some("local"), "workspace");
    check(&v, "jobs", Some("5"), "workspace");
    check(&v, "slurm.partition", Some("ws-p"), "workspace");
    check(&v, "slurm.account", Some("user-a"), "user");
    assert_eq!(v["files"].as_array().unwrap().len(), 2);

    // The environment over both files.
    let env = [
        ("EVALCTL_JOBS", "7"),
        ("EVALCTL_SLURM_ACCOUNT", "env-a"),
        ("EVALCTL_MIRROR", "https://env.mirror/"),
    ];
    let v = show(&env, &[]);
    check(&v, "jobs", Some("7"), "env");
    assert_eq!(v["jobs"]["source"]["var"], "EVALCTL_JOBS");
    check(&v, "slurm.account", Some("env-a"), "env");
    check(&v, "mirror", Some("https://env.mirror/"), "env");
    check(&v, "results", Some(&ws_res), "workspace");

    // Flags over everything.
    let v = show(
        &env,
        &[
            "--jobs",
            "9",
            "--account",
            "flag-a",
            "--mirror",
            "/flag/mirror",
            "--data-root",
            "d",
        ],
    );
    check(&v, "jobs", Some("9"), "flag");
    check(&v, "slurm.account", Some("flag-a"), "flag");
    check(&v, "mirror", Some("/flag/mirror"), "flag");
    check(&v, "data_root", Some("d"), "flag");
    check(&v, "executor", Some("local"), "workspace");

    // Nothing set: evalctl's defaults.
    std::fs::remove_file(ws.join("evalctl.toml")).unwrap();
    std::fs::remove_file(ev.config.join("evalctl/config.toml")).unwrap();
    let v = show(&[], &[]);
    check(&v, "data_root", Some("data"), "default");
    check(&v, "results", Some("results"), "default");
    check(&v, "executor", Some("auto"), "default");
    check(&v, "mirror", None, "default");
    check(&v, "jobs", None, "default");
    assert!(v["files"].as_array().unwrap().is_empty());

    // A broken file is an error naming it and its line, for every command
    // but --help and --version.
    std::fs::write(ws.join("evalctl.toml"), "results = \"r\"\njobz = 2\n").unwrap();
    let out = ev.cmd(&ws, &["status"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("{ws_file}:2")) && err.contains("jobz"),
        "{err}"
    );
    assert!(ev
        .cmd(&ws, &["--version"])
        .output()
        .unwrap()
        .status
        .success());
}

#[test]
fn version_names_the_commit_and_the_features() {
    let ev = Installed::new();
    let v = ev.ok(&ev.root, &["--version"]);
    let mut features = Vec::new();
    if cfg!(feature = "docker") {
        features.push("docker");
    }
    if cfg!(feature = "recordings") {
        features.push("recordings");
    }
    let features = if features.is_empty() {
        "none".to_string()
    } else {
        features.join(", ")
    };
    assert!(
        v.starts_with(&format!("evalctl {} (commit ", env!("CARGO_PKG_VERSION"))),
        "{v}"
    );
    assert!(
        v.trim_end().ends_with(&format!(", features: {features})")),
        "{v}"
    );
    let git = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output();
    if let Some(g) = git.ok().filter(|g| g.status.success()) {
        let head = String::from_utf8_lossy(&g.stdout).trim().to_string();
        if std::env::var_os("EVALCTL_COMMIT").is_none() {
            assert!(
                v.contains(&format!("(commit {head},")),
                "{v} vs HEAD {head}"
            );
        }
    }
}

/// The candidates bash's completion function gives for `words` (the last
/// one being completed), in `dir`.
fn bash_complete(ev: &Installed, script: &Path, dir: &Path, words: &[&str]) -> Vec<String> {
    let body = std::fs::read_to_string(script).unwrap();
    let func = body
        .lines()
        .find_map(|l| {
            let l = l.trim();
            l.strip_prefix("complete ")
                .and_then(|r| r.split_whitespace().skip_while(|w| *w != "-F").nth(1))
                .map(str::to_string)
        })
        .unwrap_or_else(|| panic!("no `complete -F` in\n{body}"));
    let quoted: Vec<String> = words.iter().map(|w| format!("'{w}'")).collect();
    let prog = format!(
        "source '{}'\nCOMP_WORDS=({})\nCOMP_CWORD={}\nCOMP_LINE=\"${{COMP_WORDS[*]}}\"\nCOMP_POINT=${{#COMP_LINE}}\nCOMP_TYPE=9\n{func} '{}' '{}' '{}'\nfor c in \"${{COMPREPLY[@]}}\"; do printf '%s\\n' \"$c\"; done\n",
        script.display(),
        quoted.join(" "),
        words.len() - 1,
        words[0],
        words[words.len() - 1],
        words[words.len().saturating_sub(2)],
    );
    let mut c = Command::new("bash");
    c.arg("--norc").arg("-c").arg(&prog).current_dir(dir);
    ev.env(&mut c);
    let out = c.output().expect("bash");
    assert!(out.status.success(), "{}", text(&out));
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| l.trim().to_string())
        .filter(|l| !l.is_empty())
        .collect()
}

#[test]
fn completions_complete_commands_and_manifest_names_in_a_real_bash() {
    let ev = Installed::new();
    let exe = ev.bin.display().to_string();
    for shell in ["bash", "zsh", "fish"] {
        let s = ev.ok(&ev.root, &["completions", shell]);
        assert!(s.contains(&exe), "{shell}: calls the binary back\n{s}");
        assert!(s.contains("COMPLETE"), "{shell}\n{s}");
    }
    let script = ev.root.join("evalctl.bash");
    std::fs::write(&script, ev.ok(&ev.root, &["completions", "bash"])).unwrap();

    let empty = ev.root.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let c = bash_complete(&ev, &script, &empty, &["evalctl", "sta"]);
    assert_eq!(c, vec!["status".to_string()]);
    let c = bash_complete(&ev, &script, &empty, &["evalctl", "r"]);
    for want in ["run", "report", "register", "rpe"] {
        assert!(c.iter().any(|x| x == want), "{want}: {c:?}");
    }
    // Names from the built-in manifests (no workspace here).
    let sorted = |mut v: Vec<String>| {
        v.sort();
        v
    };
    let c = bash_complete(
        &ev,
        &script,
        &empty,
        &["evalctl", "run", "--algo", "orb_slam3_r"],
    );
    assert_eq!(
        sorted(c),
        ["orb_slam3_rgbd", "orb_slam3_rgbd_docker"].map(String::from)
    );
    let c = bash_complete(
        &ev,
        &script,
        &empty,
        &[
            "evalctl",
            "run",
            "--dataset",
            "synthetic",
            "--sequence",
            "room_s1",
        ],
    );
    assert_eq!(c, vec!["room_s1_300f_30hz".to_string()]);
    // A workspace's own algorithm beside them.
    let ws = ev.root.join("ws");
    ev.ok(&ev.root, &["init", "ws"]);
    let algos = std::fs::read_to_string(ws.join("algorithms.yaml")).unwrap();
    std::fs::write(
        ws.join("algorithms.yaml"),
        algos.replace(
            "algorithms: {}\n",
            "algorithms:\n  orb_slam3_rx:\n    description: mine\n    sensor: mono\n    executors: [local]\n    \
             local: {command: [runners/mine/run]}\n",
        ),
    )
    .unwrap();
    let c = bash_complete(
        &ev,
        &script,
        &ws,
        &["evalctl", "run", "--algo", "orb_slam3_r"],
    );
    assert_eq!(
        sorted(c),
        ["orb_slam3_rgbd", "orb_slam3_rgbd_docker", "orb_slam3_rx"].map(String::from)
    );
}

#[test]
fn man_pages_are_written_one_per_command_and_render() {
    let ev = Installed::new();
    let dir = ev.root.join("man/man1");
    let out = ev.ok(&ev.root, &["man", dir.to_str().unwrap()]);
    assert!(out.contains("man pages"), "{out}");
    let pages: Vec<String> = listing(&dir)
        .iter()
        .map(|p| p.display().to_string())
        .collect();
    for want in [
        "evalctl.1",
        "evalctl-run.1",
        "evalctl-init.1",
        "evalctl-datasets-list.1",
        "evalctl-config-show.1",
    ] {
        assert!(pages.iter().any(|p| p == want), "{want}: {pages:?}");
    }
    for p in &pages {
        let t = std::fs::read_to_string(dir.join(p)).unwrap();
        assert!(
            t.starts_with(".ie") || t.contains(".TH "),
            "{p}: not roff\n{t}"
        );
    }
    let run = dir.join("evalctl-run.1");
    let rendered = if Command::new("man").arg("--version").output().is_ok() {
        Command::new("man")
            .arg("-l")
            .arg(&run)
            .env("MANPAGER", "cat")
            .env("MANWIDTH", "100")
            .env("LC_ALL", "C")
            .output()
            .ok()
    } else if Command::new("groff").arg("--version").output().is_ok() {
        Command::new("groff")
            .args(["-man", "-Tascii"])
            .arg(&run)
            .output()
            .ok()
    } else {
        None
    };
    match rendered {
        Some(o) => {
            assert!(o.status.success(), "{}", text(&o));
            let s = String::from_utf8_lossy(&o.stdout);
            assert!(s.contains("--dataset") && s.contains("--algo"), "{s}");
        }
        None => {
            eprintln!("neither man nor groff here: the pages' roff was checked by its header only")
        }
    }
}

#[test]
fn help_lists_the_commands_by_group_and_the_old_names_still_parse() {
    let ev = Installed::new();
    let help = ev.ok(&ev.root, &["--help"]);
    let pos = |h: &str| {
        help.find(&format!("\n{h}:\n"))
            .unwrap_or_else(|| panic!("no {h} heading:\n{help}"))
    };
    let headings = [
        "Start", "Analysis", "Data", "Runs", "Images", "Report", "Bench", "Shell",
    ];
    let at: Vec<usize> = headings.iter().map(|h| pos(h)).collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{help}");
    let analysis = &help[at[1]..at[2]];
    for c in [
        "ape", "rpe", "kitti", "metrics", "register", "plot", "convert",
    ] {
        assert!(analysis.contains(&format!("\n  {c} ")), "{c}:\n{analysis}");
    }
    assert!(help[at[2]..at[3]].contains("\n  fetch "), "{help}");
    for c in ["fetch", "datasets", "exec-run", "bench-registration", "ape"] {
        ev.ok(&ev.root, &[c, "--help"]);
    }
}
