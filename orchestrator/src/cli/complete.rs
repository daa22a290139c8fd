//! Shell completion: the registration scripts and the candidates read from
//! the manifests.
//!
//! Completion is clap_complete's environment-activated completer: the script
//! `evalctl completions SHELL` prints makes the shell run
//! `COMPLETE=SHELL evalctl -- WORDS…` at each Tab, which `main` answers (before
//! any parsing) from the same `clap::Command` that parses, so subcommands and
//! flags never go stale. Algorithm, dataset and sequence names come from the
//! working directory's manifests (a workspace's own entries and the built-in
//! ones it extends), else from evalctl's built-in manifests.

use std::io::Write;
use std::path::PathBuf;

use clap::Command;
use clap_complete::engine::{ArgValueCandidates, CompletionCandidate};
use clap_complete::env::EnvCompleter;

use crate::manifest::algorithms::AlgorithmsManifest;
use crate::manifest::datasets::DatasetsManifest;

/// The environment variable that turns an evalctl process into a completer.
pub const VAR: &str = "COMPLETE";

/// The shells `evalctl completions` writes a script for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Shell {
    Bash,
    Zsh,
    Fish,
}

/// The registration script of `shell`, calling back into `completer` (the
/// path of this evalctl).
pub fn write_registration(
    shell: Shell,
    completer: &str,
    out: &mut dyn Write,
) -> std::io::Result<()> {
    let (name, bin) = ("evalctl", "evalctl");
    match shell {
        Shell::Bash => clap_complete::env::Bash.write_registration(VAR, name, bin, completer, out),
        Shell::Zsh => clap_complete::env::Zsh.write_registration(VAR, name, bin, completer, out),
        Shell::Fish => clap_complete::env::Fish.write_registration(VAR, name, bin, completer, out),
    }
}

/// `cmd` with the manifest-backed candidates attached to `--algo`,
/// `--dataset`, `--sequence` (and the names of `datasets show`,
/// `algorithms install`) of every subcommand.
pub fn attach(cmd: Command) -> Command {
    cmd.mut_subcommands(attach_in)
}

fn attach_in(sc: Command) -> Command {
    let name = sc.get_name().to_string();
    let sc = sc.mut_args(|a| {
        let id = a.get_id().as_str().to_string();
        match (id.as_str(), name.as_str()) {
            ("algo", _) | ("names", "install") => a.add(ArgValueCandidates::new(algorithms)),
            ("dataset", _) | ("name", "show") => a.add(ArgValueCandidates::new(datasets)),
            ("sequences", _) | ("sequence", "demo") => a.add(ArgValueCandidates::new(sequences)),
            _ => a,
        }
    });
    sc.mut_subcommands(attach_in)
}

/// The working directory's manifest `name`, else the built-in one (quietly:
/// a completer writes nothing but candidates).
fn manifest_path(name: &str) -> Option<PathBuf> {
    let own = std::env::current_dir().ok()?.join(name);
    if own.is_file() {
        return Some(own);
    }
    crate::builtin::extract_here().ok().map(|d| d.join(name))
}

fn candidate(name: &str, help: Option<&str>) -> CompletionCandidate {
    CompletionCandidate::new(name).help(help.map(|h| h.to_string().into()))
}

/// Algorithm and group names.
pub fn algorithms() -> Vec<CompletionCandidate> {
    let Some(m) = manifest_path("algorithms.yaml").and_then(|p| AlgorithmsManifest::load(&p).ok())
    else {
        return Vec::new();
    };
    let mut v: Vec<CompletionCandidate> = m
        .algorithms
        .iter()
        .map(|(n, a)| candidate(n, Some(a.description.as_str()).filter(|d| !d.is_empty())))
        .collect();
    v.extend(m.groups.keys().map(|g| candidate(g, Some("group"))));
    v
}

fn datasets_manifest() -> Option<DatasetsManifest> {
    manifest_path("datasets.yaml").and_then(|p| DatasetsManifest::load(&p).ok())
}

/// Dataset names (and aliases).
pub fn datasets() -> Vec<CompletionCandidate> {
    let Some(m) = datasets_manifest() else {
        return Vec::new();
    };
    let mut v = Vec::new();
    for (n, d) in &m.datasets {
        v.push(candidate(n, d.description.as_deref()));
        v.extend(
            d.aliases
                .iter()
                .map(|a| candidate(a, Some(&format!("alias of {n}")))),
        );
    }
    v
}

/// The sequence names of the `--dataset` on the line being completed, else of
/// every dataset.
pub fn sequences() -> Vec<CompletionCandidate> {
    let Some(m) = datasets_manifest() else {
        return Vec::new();
    };
    let words: Vec<String> = std::env::args().collect();
    let dataset = dataset_on_line(&words).map(|d| m.canonical_name(&d));
    m.datasets
        .iter()
        .filter(|(n, _)| dataset.as_ref().is_none_or(|d| d == *n))
        .flat_map(|(_, d)| d.sequences.iter())
        .map(|s| candidate(&s.name, s.description.as_deref()))
        .collect()
}

/// The value of `--dataset X` / `--dataset=X` among the completed words.
fn dataset_on_line(words: &[String]) -> Option<String> {
    words.iter().enumerate().find_map(|(i, w)| {
        if let Some(v) = w.strip_prefix("--dataset=") {
            Some(v.to_string())
        } else if w == "--dataset" {
            words.get(i + 1).filter(|v| !v.starts_with('-')).cloned()
        } else {
            None
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dataset_is_read_from_the_line() {
        let w = |s: &str| s.split(' ').map(str::to_string).collect::<Vec<_>>();
        assert_eq!(
            dataset_on_line(&w("evalctl -- evalctl run --dataset tum --sequence")),
            Some("tum".into())
        );
        assert_eq!(
            dataset_on_line(&w("evalctl -- evalctl run --dataset=kitti --sequence")),
            Some("kitti".into())
        );
        assert_eq!(
            dataset_on_line(&w("evalctl -- evalctl run --dataset --x")),
            None
        );
        assert_eq!(
            dataset_on_line(&w("evalctl -- evalctl run --sequence")),
            None
        );
    }
}
