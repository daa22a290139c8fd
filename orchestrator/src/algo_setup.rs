//! What the set-up commands do beyond one library call: `algorithms install`
//! (each algorithm prepared, its vocabulary named) and `algorithms list`
//! (environments and the cached vocabulary), the managed environment and
//! vocabulary asset the `vocab` commands work with, and the vocabulary line
//! of the demo's summary. The environments and vocabularies themselves are
//! [`crate::algos`].

use std::path::{Path, PathBuf};

use indicatif::ProgressBar;

use crate::algos::vocab;
use crate::manifest::algorithms::AlgorithmsManifest;

/// Progress lines: above the spinner on a terminal, plain stderr otherwise.
pub fn say(bar: &ProgressBar) -> impl Fn(&str) + '_ {
    move |m: &str| {
        if bar.is_hidden() {
            eprintln!("{m}");
        } else {
            bar.println(m);
        }
    }
}

/// The folder of `manifest` (the repository its runners and dockerfiles are
/// found in), absolute.
pub fn manifest_dir(manifest: &std::path::Path) -> PathBuf {
    let d = manifest
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    std::path::absolute(d).unwrap_or_else(|_| d.to_path_buf())
}

/// The vocabulary the algorithms of the demo read, described from its record.
pub fn vocabulary_line(o: &crate::demo::DemoOptions) -> Option<String> {
    let m = AlgorithmsManifest::load(&o.repo.join("algorithms.yaml")).ok()?;
    let mut lines = std::collections::BTreeSet::new();
    for name in &o.algorithms {
        let Ok(algo) = m.get(name) else { continue };
        if !crate::algos::needs_vocabulary(algo, &o.repo) {
            continue;
        }
        let env = algo
            .local
            .as_ref()
            .map(|l| l.env.clone())
            .unwrap_or_default();
        let path = vocab::runner_vocabulary(&algo.parameters, &env);
        lines.insert(match vocab::cached(&path) {
            Some(r) => r.describe(),
            None => format!(
                "{} (sha256 {})",
                path.display(),
                crate::fetch::hash::sha256_file_memoized(&path)
                    .unwrap_or_else(|_| "unreadable".into())
            ),
        });
    }
    (!lines.is_empty()).then(|| lines.into_iter().collect::<Vec<_>>().join("; "))
}

/// Add the vocabulary line `v` to the demo's summary file, so its record
/// says which vocabulary the figures are for (a summary that cannot be read
/// is left alone).
pub fn record_vocabulary(summary: &Path, v: &str) -> anyhow::Result<()> {
    if let Ok(md) = std::fs::read_to_string(summary) {
        let md = format!("{}\nORB vocabulary: {v}\n", md.trim_end());
        crate::fsutil::write_atomic(summary, md.as_bytes())?;
    }
    Ok(())
}

/// The algorithm's managed environment and vocabulary asset.
pub fn orb_parts(
    manifest: &std::path::Path,
    algo: &str,
) -> anyhow::Result<(
    crate::algos::PythonEnv,
    Option<crate::manifest::algorithms::Asset>,
)> {
    let m = AlgorithmsManifest::load(manifest)?;
    let a = m.get(algo).map_err(anyhow::Error::msg)?;
    let env = crate::algos::env_for_algorithm(a, &manifest_dir(manifest)).ok_or_else(|| {
        anyhow::anyhow!(
            "{algo} has no managed environment in {}",
            manifest.display()
        )
    })?;
    Ok((env, a.vocabulary_asset().cloned()))
}

/// A spinner on stderr for work without a count.
pub fn spinner() -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    bar
}

/// Prepare each algorithm of `names` in `manifest` (its environment, its
/// vocabulary), saying so above a spinner.
pub fn install(manifest: &Path, names: &[String]) -> anyhow::Result<()> {
    let m = AlgorithmsManifest::load(manifest)?;
    let dir = manifest_dir(manifest);
    let bar = spinner();
    for n in names {
        let algo = m.get(n).map_err(anyhow::Error::msg)?;
        crate::algos::prepare(n, algo, &dir, &say(&bar))?;
        let vocab_note = if crate::algos::needs_vocabulary(algo, &dir) {
            let env = algo
                .local
                .as_ref()
                .map(|l| l.env.clone())
                .unwrap_or_default();
            vocab::cached(&vocab::runner_vocabulary(&algo.parameters, &env))
                .map(|r| format!(" (vocabulary: {})", r.describe()))
                .unwrap_or_default()
        } else {
            String::new()
        };
        bar.println(format!("{n}: ready{vocab_note}"));
    }
    bar.finish_and_clear();
    Ok(())
}

/// Print the algorithms of `manifest`, their environments and the cached
/// vocabulary.
pub fn list(manifest: &Path) -> anyhow::Result<()> {
    let m = AlgorithmsManifest::load(manifest)?;
    let dir = manifest_dir(manifest);
    for (name, algo) in &m.algorithms {
        let env = crate::algos::env_for_algorithm(algo, &dir);
        let state = match &env {
            Some(e) if e.is_installed() => format!("installed ({})", e.dir.display()),
            Some(e) => format!("not installed (venv {})", e.dir.display()),
            None => "no managed environment".into(),
        };
        println!(
            "{name:<20} {:<6} {:<10} {state}",
            format!("{:?}", algo.sensor).to_lowercase(),
            format!("[{}]", m.origin(name).label())
        );
    }
    if m.algorithms
        .values()
        .any(|a| crate::algos::needs_vocabulary(a, &dir))
    {
        let p = vocab::default_path();
        match vocab::cached(&p) {
            Some(r) => println!("ORB vocabulary {}: {}", p.display(), r.describe()),
            None => println!(
                "ORB vocabulary {}: none cached (installed on first use)",
                p.display()
            ),
        }
    }
    Ok(())
}
