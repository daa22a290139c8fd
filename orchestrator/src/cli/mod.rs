//! Command-line argument types and dispatch.
//!
//! Each pipeline area owns one file here with a `clap::Subcommand` enum and a
//! `run(self) -> anyhow::Result<ExitCode>` method; [`Command`] flattens them so
//! `main.rs` stays one parse and one call. To add an area: one variant in
//! [`Command`] and one arm in [`Command::run`]; to add a command: its name in
//! one of the [`GROUPS`] (`--help` lists the commands by group; a unit test
//! fails on a command in none).
//!
//! [`parse`] reads the configuration files first ([`crate::config`]) and makes
//! their values the defaults of the flags they stand for, so a flag given on
//! the command line always wins.

// The doc comments of the argument types are the `--help` texts, where `<results>`,
// `<name>` and the like are the usual placeholders, not HTML.
#![allow(rustdoc::invalid_html_tags)]

use std::collections::BTreeMap;
use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

pub mod analysis;
pub mod bench;
pub mod complete;
pub mod convert;
pub mod datasets;
pub mod demo;
pub mod images;
pub mod input;
pub mod mirror;
pub mod plot;
pub mod print;
pub mod report;
pub mod runs;
pub mod scoring;
pub mod shell;
pub mod workspace;

/// `--version`: the version, the commit it was built from and the features.
pub const VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (commit ",
    env!("EVALCTL_COMMIT"),
    ", features: ",
    env!("EVALCTL_FEATURES"),
    ")"
);

/// evalctl — evaluate visual SLAM algorithms on the international datasets.
#[derive(Debug, Parser)]
#[command(name = "evalctl", version = VERSION, about, long_about = None)]
pub struct Cli {
    /// A folder (DIR, file://DIR) or server (http(s)://…) holding assets by
    /// file name, tried before the manifests' URLs for every download:
    /// dataset archives, the ORB vocabulary, image sources (default:
    /// $EVALCTL_MIRROR). `evalctl mirror export DIR` makes one.
    #[arg(long, global = true, value_name = "DIR|URL")]
    pub mirror: Option<String>,
    /// `--mirror` as given on the command line (not from a configuration
    /// file), for `config show`.
    #[arg(skip)]
    pub mirror_flag: Option<String>,
    #[command(subcommand)]
    pub command: Command,
}

impl Cli {
    /// Apply the global options, then run the subcommand.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        if let Some(m) = &self.mirror {
            crate::fetch::mirror::set(crate::fetch::mirror::Mirror::parse(m));
        }
        match self.command {
            Command::Workspace(c) => c.run(self.mirror_flag),
            c => c.run(),
        }
    }
}

/// Every subcommand of evalctl, grouped by pipeline area.
#[derive(Debug, Subcommand)]
pub enum Command {
    #[command(flatten)]
    Analysis(analysis::Command),
    #[command(flatten)]
    Bench(bench::Command),
    #[command(flatten)]
    Datasets(datasets::Command),
    #[command(flatten)]
    Demo(demo::Command),
    #[command(flatten)]
    Images(images::Command),
    #[command(flatten)]
    Mirror(mirror::Command),
    #[command(flatten)]
    Report(report::Command),
    #[command(flatten)]
    Runs(runs::Command),
    #[command(flatten)]
    Scoring(scoring::Command),
    #[command(flatten)]
    Shell(shell::Command),
    #[command(flatten)]
    Workspace(workspace::Command),
}

impl Command {
    /// Run the chosen subcommand.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Analysis(c) => c.run(),
            Command::Bench(c) => c.run(),
            Command::Datasets(c) => c.run(),
            Command::Demo(c) => c.run(),
            Command::Images(c) => c.run(),
            Command::Mirror(c) => c.run(),
            Command::Report(c) => c.run(),
            Command::Runs(c) => c.run(),
            Command::Scoring(c) => c.run(),
            Command::Shell(c) => c.run(),
            Command::Workspace(c) => c.run(None),
        }
    }
}

/// The top-level commands as people look for them (`evalctl --help`); the
/// hidden ones (older names kept as aliases) are in none.
pub const GROUPS: &[(&str, &[&str])] = &[
    ("Start", &["demo", "init", "config", "algorithms", "vocab"]),
    (
        "Analysis",
        &[
            "ape", "rpe", "kitti", "metrics", "register", "plot", "convert",
        ],
    ),
    ("Data", &["fetch", "datasets", "synth", "mirror"]),
    ("Runs", &["run", "status", "exec-run", "nightly"]),
    ("Images", &["images"]),
    ("Report", &["report"]),
    ("Bench", &["bench"]),
    ("Shell", &["completions", "man"]),
];

/// The help template's command list: one heading per group.
fn grouped_listing(cmd: &clap::Command) -> String {
    let width = cmd
        .get_subcommands()
        .map(|s| s.get_name().len())
        .max()
        .unwrap_or(0)
        + 2;
    let mut out = String::new();
    for (heading, names) in GROUPS {
        out.push_str(&format!("{heading}:\n"));
        for n in *names {
            if let Some(sc) = cmd.find_subcommand(n) {
                let about = sc.get_about().map(|a| a.to_string()).unwrap_or_default();
                let first = about.lines().next().unwrap_or("");
                out.push_str(&format!("  {n:<width$}{first}\n"));
            }
        }
        out.push('\n');
    }
    out
}

/// The whole command line: the derive's, with the grouped `--help` and the
/// completion candidates. The same for parsing, completion and man pages.
pub fn command() -> clap::Command {
    let cmd = Cli::command();
    let listing = grouped_listing(&cmd);
    let template = format!(
        "{{about-with-newline}}\n{{usage-heading}} {{usage}}\n\n{listing}Options:\n{{options}}\n\n\
         `evalctl help COMMAND` or `evalctl COMMAND --help` for one command; docs/install.md for\n\
         completions, man pages, configuration and exit codes."
    );
    complete::attach(cmd.help_template(template))
}

/// `cmd` with the configuration's values as the defaults of their flags
/// (every value that does not come from evalctl's own default).
fn with_config_defaults(mut cmd: clap::Command, r: &crate::config::Resolved) -> clap::Command {
    for k in crate::config::KEYS {
        let Some(v) = r.get(k.name) else { continue };
        let (Some(value), false) = (&v.value, v.source == crate::config::Source::Default) else {
            continue;
        };
        // Leaked once per key and process: clap keeps 'static defaults.
        let value: &'static str = Box::leak(value.clone().into_boxed_str());
        if k.name == "mirror" {
            cmd = cmd.mut_arg("mirror", |a| a.default_value(value));
            continue;
        }
        cmd = cmd.mut_subcommands(|sc| {
            let top = sc.get_name().to_string();
            let applies = top != "config" && k.commands.is_none_or(|c| c.contains(&top.as_str()));
            if applies {
                set_default(sc, k.arg_id, value)
            } else {
                sc
            }
        });
    }
    cmd
}

fn set_default(sc: clap::Command, id: &'static str, value: &'static str) -> clap::Command {
    sc.mut_args(|a| {
        if a.get_id() == id && a.get_long().is_some() {
            a.default_value(value)
        } else {
            a
        }
    })
    .mut_subcommands(|s| set_default(s, id, value))
}

/// Parse the process's arguments with the configuration applied. A broken
/// configuration file is an error (after `--help` and `--version`, which
/// still work).
pub fn parse() -> anyhow::Result<Cli> {
    let cwd = std::env::current_dir()?;
    let resolved = crate::config::resolve(&cwd, &BTreeMap::new(), &crate::config::process_env);
    let cmd = match &resolved {
        Ok(r) => with_config_defaults(command(), r),
        Err(_) => command(),
    };
    let matches = cmd.get_matches();
    resolved?;
    let mut cli = match Cli::from_arg_matches(&matches) {
        Ok(c) => c,
        Err(e) => e.exit(),
    };
    if matches.value_source("mirror") == Some(clap::parser::ValueSource::CommandLine) {
        cli.mirror_flag = cli.mirror.clone();
    }
    Ok(cli)
}

/// A broken output pipe (`evalctl datasets show … | head -1`) ends evalctl
/// quietly with status 141 (128 + SIGPIPE, what a shell reports for tools the
/// signal stops) instead of a panic. Rust ignores SIGPIPE so that sockets and
/// child pipes report `EPIPE` as an error — evalctl relies on that for Docker,
/// HTTP and runner pipes, so the signal stays ignored and only the standard
/// streams' `print!` failure is turned into this exit.
pub fn exit_quietly_on_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let msg = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if is_broken_std_pipe(msg) {
            std::process::exit(141);
        }
        default(info)
    }));
}

/// Is `panic_message` std's failure to print to a closed stdout/stderr?
fn is_broken_std_pipe(panic_message: &str) -> bool {
    (panic_message.starts_with("failed printing to stdout")
        || panic_message.starts_with("failed printing to stderr"))
        && panic_message.contains("Broken pipe")
}

/// An error and its causes as one line, each cause once: a message that
/// already ends with its cause's text (`cannot read F: No such file…` over the
/// io error itself) does not repeat it.
pub fn error_text(err: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in err.chain() {
        let c = cause.to_string();
        if c.is_empty() || text.contains(&c) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&c);
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_text_names_each_cause_once() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file or directory");
        let err =
            anyhow::Error::new(io).context("cannot read missing.txt: No such file or directory");
        assert_eq!(
            error_text(&err),
            "cannot read missing.txt: No such file or directory"
        );
        let err = anyhow::anyhow!("connection refused")
            .context("fetching x")
            .context("preparing algorithm \"a\"");
        assert_eq!(
            error_text(&err),
            "preparing algorithm \"a\": fetching x: connection refused"
        );
    }

    #[test]
    fn every_command_is_in_exactly_one_group() {
        let cmd = Cli::command();
        let mut seen = BTreeMap::new();
        for (g, names) in GROUPS {
            for n in *names {
                assert!(
                    cmd.find_subcommand(n).is_some(),
                    "{n} of group {g} is no command"
                );
                assert!(seen.insert(*n, *g).is_none(), "{n} is in two groups");
            }
        }
        for sc in cmd.get_subcommands().filter(|s| !s.is_hide_set()) {
            assert!(
                seen.contains_key(sc.get_name()),
                "{} is in no group of cli::GROUPS",
                sc.get_name()
            );
        }
        let help = command().render_help().to_string();
        let (a, b) = (help.find("Analysis:").unwrap(), help.find("Data:").unwrap());
        assert!(a < b && help[a..b].contains("  ape "), "{help}");
    }

    #[test]
    fn configuration_values_become_the_defaults_of_their_flags() {
        let tmp = tempfile::tempdir().unwrap();
        std::fs::write(
            tmp.path().join("evalctl.toml"),
            "results = \"/r\"\njobs = 4\n[slurm]\npartition = \"p\"\n",
        )
        .unwrap();
        let r = crate::config::resolve(tmp.path(), &BTreeMap::new(), &|_| None).unwrap();
        let parse = |args: &[&str]| {
            let m = with_config_defaults(command(), &r)
                .try_get_matches_from(args)
                .unwrap();
            Cli::from_arg_matches(&m).unwrap()
        };
        let Command::Runs(runs::Command::Run(a)) =
            parse(&["evalctl", "run", "--algo", "x", "--dataset", "d"]).command
        else {
            panic!("not run")
        };
        assert_eq!(a.results, std::path::PathBuf::from("/r"));
        assert_eq!(a.jobs, 4);
        assert_eq!(a.slurm.partition.as_deref(), Some("p"));
        assert_eq!(a.data_root, std::path::PathBuf::from("data"));
        // A flag wins.
        let Command::Runs(runs::Command::Run(a)) = parse(&[
            "evalctl",
            "run",
            "--algo",
            "x",
            "--dataset",
            "d",
            "--jobs",
            "2",
        ])
        .command
        else {
            panic!("not run")
        };
        assert_eq!(a.jobs, 2);
        // `fetch --jobs` (downloads) keeps its own default.
        let Command::Datasets(datasets::Command::Fetch(f)) =
            parse(&["evalctl", "fetch", "--dataset", "d"]).command
        else {
            panic!("not fetch")
        };
        assert_eq!(f.jobs, 2);
    }

    #[test]
    fn only_broken_standard_streams_exit_quietly() {
        assert!(is_broken_std_pipe(
            "failed printing to stdout: Broken pipe (os error 32)"
        ));
        assert!(is_broken_std_pipe(
            "failed printing to stderr: Broken pipe (os error 32)"
        ));
        assert!(!is_broken_std_pipe(
            "failed printing to stdout: No space left on device (os error 28)"
        ));
        assert!(!is_broken_std_pipe("index out of bounds"));
    }
}
