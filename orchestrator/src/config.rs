//! What people set once: the optional configuration files and their
//! precedence.
//!
//! Two TOML files, both optional, with the same keys:
//!
//! - the user's, `$XDG_CONFIG_HOME/evalctl/config.toml` (default
//!   `~/.config/evalctl/config.toml`); relative paths in it are relative to
//!   the home folder;
//! - the workspace's, `evalctl.toml` in the working directory (`evalctl init`
//!   writes one); relative paths in it are relative to the workspace.
//!
//! ```toml
//! data_root = "/data/slam"      # --data-root, EVALCTL_DATA_ROOT
//! results = "results"           # --results, EVALCTL_RESULTS
//! mirror = "https://m.example/" # --mirror, EVALCTL_MIRROR
//! executor = "slurm"            # --executor, EVALCTL_EXECUTOR (auto|local|docker|slurm)
//! jobs = 4                      # --jobs of run and demo, EVALCTL_JOBS
//! [slurm]
//! partition = "gpu"             # --partition, EVALCTL_SLURM_PARTITION
//! account = "lab"               # --account, EVALCTL_SLURM_ACCOUNT
//! ```
//!
//! Each value comes from the first of: the command's flag, the environment
//! variable, the workspace file, the user file, evalctl's default
//! ([`Source`]). The command line applies the resolved values as the flags'
//! defaults (`cli::config`), so a flag always wins; `evalctl config show`
//! prints every value and where it came from.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// The workspace's configuration file name (in the working directory).
pub const WORKSPACE_FILE: &str = "evalctl.toml";

/// The executors `executor` may name (`--executor`'s values).
pub const EXECUTORS: &[&str] = &["auto", "local", "docker", "slurm"];

/// One configuration file as written.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct File {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub data_root: Option<PathBuf>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub results: Option<PathBuf>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mirror: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub executor: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jobs: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slurm: Option<SlurmFile>,
}

/// `[slurm]` of a configuration file.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlurmFile {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub partition: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub account: Option<String>,
}

/// A configuration key: its name in the files, its environment variable and
/// the flag it is the default of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key {
    /// Dotted name (`slurm.partition`).
    pub name: &'static str,
    pub env: &'static str,
    /// The long flag (`--partition`).
    pub flag: &'static str,
    /// The flag's clap id (the field name).
    pub arg_id: &'static str,
    /// The subcommands the flag is set for (`None`: every one that has it).
    pub commands: Option<&'static [&'static str]>,
    /// Whether the value is a path (relative paths are resolved against the
    /// file's folder).
    pub path: bool,
    /// evalctl's default, `None` where each command has its own.
    pub default: Option<&'static str>,
}

/// Every key, in the order `config show` prints them.
pub const KEYS: &[Key] = &[
    Key {
        name: "data_root",
        env: "EVALCTL_DATA_ROOT",
        flag: "--data-root",
        arg_id: "data_root",
        commands: None,
        path: true,
        default: Some("data"),
    },
    Key {
        name: "results",
        env: "EVALCTL_RESULTS",
        flag: "--results",
        arg_id: "results",
        commands: None,
        path: true,
        default: Some("results"),
    },
    Key {
        name: "mirror",
        env: "EVALCTL_MIRROR",
        flag: "--mirror",
        arg_id: "mirror",
        commands: None,
        path: false,
        default: None,
    },
    Key {
        name: "executor",
        env: "EVALCTL_EXECUTOR",
        flag: "--executor",
        arg_id: "executor",
        commands: None,
        path: false,
        default: Some("auto"),
    },
    Key {
        name: "jobs",
        env: "EVALCTL_JOBS",
        flag: "--jobs",
        arg_id: "jobs",
        // `fetch --jobs` is parallel downloads, not runs.
        commands: Some(&["run", "demo"]),
        path: false,
        default: None,
    },
    Key {
        name: "slurm.partition",
        env: "EVALCTL_SLURM_PARTITION",
        flag: "--partition",
        arg_id: "partition",
        commands: None,
        path: false,
        default: None,
    },
    Key {
        name: "slurm.account",
        env: "EVALCTL_SLURM_ACCOUNT",
        flag: "--account",
        arg_id: "account",
        commands: None,
        path: false,
        default: None,
    },
];

/// Where a value came from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Source {
    Flag { flag: String },
    Env { var: String },
    Workspace { file: PathBuf },
    User { file: PathBuf },
    Default,
}

impl Source {
    /// For people: `flag --jobs`, `env EVALCTL_JOBS`, `workspace /w/evalctl.toml`, …
    pub fn describe(&self) -> String {
        match self {
            Source::Flag { flag } => format!("flag {flag}"),
            Source::Env { var } => format!("env {var}"),
            Source::Workspace { file } => format!("workspace {}", file.display()),
            Source::User { file } => format!("user {}", file.display()),
            Source::Default => "default".into(),
        }
    }
}

/// One resolved value.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Value {
    /// `None`: not set anywhere and no default (the command decides).
    pub value: Option<String>,
    pub source: Source,
}

/// Every key's value and source.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Resolved {
    #[serde(flatten)]
    pub values: BTreeMap<String, Value>,
    /// The files that were read (for people and `--json`).
    pub files: Vec<PathBuf>,
}

impl Resolved {
    /// The value of `key` (its dotted name), when set.
    pub fn get(&self, key: &str) -> Option<&Value> {
        self.values.get(key)
    }
}

/// The user configuration file: `$XDG_CONFIG_HOME/evalctl/config.toml`, else
/// `$HOME/.config/evalctl/config.toml`.
pub fn user_file(env: &dyn Fn(&str) -> Option<String>) -> Option<PathBuf> {
    let base = env("XDG_CONFIG_HOME")
        .filter(|v| Path::new(v).is_absolute())
        .map(PathBuf::from)
        .or_else(|| env("HOME").map(|h| Path::new(&h).join(".config")))?;
    Some(base.join("evalctl").join("config.toml"))
}

/// Read one configuration file (absent: `None`); errors name the file, the
/// line and what to fix.
pub fn read_file(path: &Path) -> anyhow::Result<Option<File>> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => anyhow::bail!("cannot read {}: {e}", path.display()),
    };
    if text.len() > 1 << 20 {
        anyhow::bail!(
            "{}: larger than 1 MiB; is it a configuration file?",
            path.display()
        );
    }
    let f: File = toml::from_str(&text).map_err(|e| {
        let line = e
            .span()
            .map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
        let at = line.map(|l| format!(":{l}")).unwrap_or_default();
        anyhow::anyhow!(
            "{}{at}: {} (keys: data_root, results, mirror, executor, jobs, [slurm] partition, account)",
            path.display(),
            e.message()
        )
    })?;
    if let Some(x) = &f.executor {
        check_executor(x).map_err(|m| anyhow::anyhow!("{}: executor: {m}", path.display()))?;
    }
    if f.jobs == Some(0) {
        anyhow::bail!("{}: jobs must be at least 1", path.display());
    }
    Ok(Some(f))
}

fn check_executor(x: &str) -> Result<(), String> {
    if EXECUTORS.contains(&x) {
        Ok(())
    } else {
        Err(format!("{x:?} is not one of {}", EXECUTORS.join(", ")))
    }
}

fn file_value(f: &File, key: &str) -> Option<String> {
    let s = |o: &Option<String>| o.clone();
    let p = |o: &Option<PathBuf>| o.as_ref().map(|p| p.display().to_string());
    match key {
        "data_root" => p(&f.data_root),
        "results" => p(&f.results),
        "mirror" => s(&f.mirror),
        "executor" => s(&f.executor),
        "jobs" => f.jobs.map(|j| j.to_string()),
        "slurm.partition" => f.slurm.as_ref().and_then(|x| s(&x.partition)),
        "slurm.account" => f.slurm.as_ref().and_then(|x| s(&x.account)),
        _ => None,
    }
}

/// Resolve every key for a command run in `cwd`: `flags` holds the values
/// given on the command line (by dotted key name), `env` reads the
/// environment.
pub fn resolve(
    cwd: &Path,
    flags: &BTreeMap<String, String>,
    env: &dyn Fn(&str) -> Option<String>,
) -> anyhow::Result<Resolved> {
    let ws_path = cwd.join(WORKSPACE_FILE);
    let workspace = read_file(&ws_path)?;
    let user_path = user_file(env);
    let user = match &user_path {
        Some(p) => read_file(p)?,
        None => None,
    };
    let home = env("HOME").map(PathBuf::from);
    let mut files = Vec::new();
    if workspace.is_some() {
        files.push(ws_path.clone());
    }
    if let (Some(_), Some(p)) = (&user, &user_path) {
        files.push(p.clone());
    }
    let mut values = BTreeMap::new();
    for k in KEYS {
        let rel_to = |v: String, dir: Option<&Path>| -> String {
            let p = Path::new(&v);
            match dir {
                Some(d) if k.path && p.is_relative() => d.join(p).display().to_string(),
                _ => v,
            }
        };
        let env_value = env(k.env).filter(|v| !v.is_empty());
        let v = if let Some(v) = flags.get(k.name) {
            Value {
                value: Some(v.clone()),
                source: Source::Flag {
                    flag: k.flag.into(),
                },
            }
        } else if let Some(v) = env_value {
            if k.name == "executor" {
                check_executor(&v).map_err(|m| anyhow::anyhow!("{}: {m}", k.env))?;
            }
            if k.name == "jobs" && !v.parse::<u32>().is_ok_and(|j| j >= 1) {
                anyhow::bail!("{}={v:?}: must be a whole number, at least 1", k.env);
            }
            Value {
                value: Some(v),
                source: Source::Env { var: k.env.into() },
            }
        } else if let Some(v) = workspace.as_ref().and_then(|f| file_value(f, k.name)) {
            Value {
                value: Some(rel_to(v, Some(cwd))),
                source: Source::Workspace {
                    file: ws_path.clone(),
                },
            }
        } else if let Some(v) = user.as_ref().and_then(|f| file_value(f, k.name)) {
            let v = match v.strip_prefix("~/") {
                Some(rest) if k.path => home
                    .as_deref()
                    .map_or(v.clone(), |h| h.join(rest).display().to_string()),
                _ => v,
            };
            Value {
                value: Some(rel_to(v, home.as_deref())),
                source: Source::User {
                    file: user_path.clone().unwrap_or_default(),
                },
            }
        } else {
            Value {
                value: k.default.map(str::to_string),
                source: Source::Default,
            }
        };
        values.insert(k.name.to_string(), v);
    }
    Ok(Resolved { values, files })
}

/// The process environment, for [`resolve`].
pub fn process_env(name: &str) -> Option<String> {
    std::env::var(name).ok()
}

/// The text of a new workspace's `evalctl.toml`: every key commented out,
/// `data_root` set when the workspace keeps its data elsewhere.
pub fn workspace_template(data_root: Option<&Path>) -> String {
    let data = match data_root {
        Some(p) => format!(
            "data_root = {}\n",
            toml::Value::String(p.display().to_string())
        ),
        None => "# data_root = \"data\"          # where datasets are fetched (relative: to this folder)\n"
            .into(),
    };
    format!(
        "# evalctl.toml: this workspace's settings (all optional). Precedence: a command's\n\
         # flag, then the environment variable, then this file, then the user's\n\
         # ~/.config/evalctl/config.toml, then evalctl's default. `evalctl config show`\n\
         # prints each value and where it came from.\n\
         {data}\
         # results = \"results\"          # results root (--results, EVALCTL_RESULTS)\n\
         # mirror = \"file:///srv/mirror\" # asset mirror tried first (--mirror, EVALCTL_MIRROR)\n\
         # executor = \"local\"           # auto | local | docker | slurm (--executor)\n\
         # jobs = 2                      # runs at once for run and demo (--jobs)\n\
         # [slurm]\n\
         # partition = \"batch\"          # --partition, EVALCTL_SLURM_PARTITION\n\
         # account = \"mylab\"            # --account, EVALCTL_SLURM_ACCOUNT\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env_of(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let m: BTreeMap<String, String> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |k: &str| m.get(k).cloned()
    }

    #[test]
    fn each_level_wins_over_the_next() {
        let tmp = tempfile::tempdir().unwrap();
        let (ws, home) = (tmp.path().join("ws"), tmp.path().join("home"));
        std::fs::create_dir_all(home.join(".config/evalctl")).unwrap();
        std::fs::create_dir_all(&ws).unwrap();
        std::fs::write(
            home.join(".config/evalctl/config.toml"),
            "data_root = \"~/d\"\nresults = \"r\"\njobs = 3\nexecutor = \"docker\"\n[slurm]\naccount = \"u\"\n",
        )
        .unwrap();
        std::fs::write(
            ws.join(WORKSPACE_FILE),
            "results = \"wr\"\njobs = 5\n[slurm]\npartition = \"wp\"\n",
        )
        .unwrap();
        let home_s = home.display().to_string();
        let env = env_of(&[("HOME", &home_s), ("EVALCTL_JOBS", "7")]);
        let mut flags = BTreeMap::new();
        flags.insert("slurm.partition".to_string(), "fp".to_string());
        let r = resolve(&ws, &flags, &env).unwrap();
        let v = |k: &str| r.get(k).unwrap().clone();
        assert_eq!(
            v("data_root").value,
            Some(home.join("d").display().to_string())
        );
        assert!(matches!(v("data_root").source, Source::User { .. }));
        assert_eq!(
            v("results").value,
            Some(ws.join("wr").display().to_string())
        );
        assert!(matches!(v("results").source, Source::Workspace { .. }));
        assert_eq!(v("jobs").value.as_deref(), Some("7"));
        assert_eq!(
            v("jobs").source,
            Source::Env {
                var: "EVALCTL_JOBS".into()
            }
        );
        assert_eq!(v("slurm.partition").value.as_deref(), Some("fp"));
        assert!(matches!(v("slurm.partition").source, Source::Flag { .. }));
        assert_eq!(v("slurm.account").value.as_deref(), Some("u"));
        assert_eq!(v("executor").value.as_deref(), Some("docker"));
        assert_eq!(v("mirror").value, None);
        assert_eq!(v("mirror").source, Source::Default);
        assert_eq!(r.files.len(), 2);
    }

    #[test]
    fn bad_files_name_the_file_and_line() {
        let tmp = tempfile::tempdir().unwrap();
        let p = tmp.path().join(WORKSPACE_FILE);
        std::fs::write(&p, "results = \"r\"\n\ncolour = 3\n").unwrap();
        let e = read_file(&p).unwrap_err().to_string();
        assert!(e.contains(&format!("{}:3", p.display())), "{e}");
        assert!(e.contains("colour"), "{e}");
        std::fs::write(&p, "executor = \"cloud\"\n").unwrap();
        let e = read_file(&p).unwrap_err().to_string();
        assert!(e.contains("cloud") && e.contains("slurm"), "{e}");
        std::fs::write(&p, "jobs = 0\n").unwrap();
        assert!(read_file(&p)
            .unwrap_err()
            .to_string()
            .contains("at least 1"));
        std::fs::remove_file(&p).unwrap();
        let env = env_of(&[("EVALCTL_JOBS", "many")]);
        let e = resolve(tmp.path(), &BTreeMap::new(), &env).unwrap_err();
        assert!(e.to_string().contains("EVALCTL_JOBS=\"many\""), "{e}");
    }

    #[test]
    fn the_template_parses_and_sets_only_the_data_root() {
        let t = workspace_template(None);
        let f: File = toml::from_str(&t).unwrap();
        assert_eq!(f, File::default());
        let t = workspace_template(Some(Path::new("/big/disk/data")));
        let f: File = toml::from_str(&t).unwrap();
        assert_eq!(f.data_root, Some(PathBuf::from("/big/disk/data")));
        assert_eq!(
            File {
                data_root: None,
                ..f
            },
            File::default()
        );
    }
}
