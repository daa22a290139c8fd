//! `evalctl datasets list` and `datasets show`: the manifest's datasets and
//! sequences beside what the data root holds, as a table or JSON.

use std::path::{Path, PathBuf};

use crate::fetch;
use crate::manifest::datasets::{DatasetsManifest, Sequence};

/// Where a sequence's data comes from, for people.
fn source_text(s: &Sequence) -> String {
    if !s.urls.is_empty() {
        s.urls.join(" | ")
    } else if !s.from.is_empty() {
        s.from
            .iter()
            .map(|r| format!("{}{:?}", r.archive, r.members))
            .collect::<Vec<_>>()
            .join(" + ")
    } else if let Some(p) = &s.path {
        p.display().to_string()
    } else {
        "synthetic".into()
    }
}

/// One dataset of `datasets list --json`.
#[derive(serde::Serialize)]
struct ListRow<'a> {
    name: &'a str,
    kind: &'a str,
    sequences: usize,
    fetched: usize,
    origin: crate::manifest::Origin,
    aliases: &'a [String],
    description: Option<&'a str>,
}

/// One sequence of `datasets show --json`.
#[derive(serde::Serialize)]
struct ShowSequence<'a> {
    name: &'a str,
    fetched: bool,
    tags: &'a [String],
    source: String,
    path: PathBuf,
}

/// Print the datasets of `m` with their sequence counts and how many of
/// them are fetched under `data_root` (`json`: one array).
pub fn list(m: &DatasetsManifest, data_root: &Path, json: bool) -> anyhow::Result<()> {
    let mut rows = Vec::new();
    for (name, d) in &m.datasets {
        let present = d
            .sequences
            .iter()
            .filter(|s| fetch::is_present(&data_root.join(name).join(&s.name), d.kind))
            .count();
        rows.push(ListRow {
            name,
            kind: d.kind.as_str(),
            sequences: d.sequences.len(),
            fetched: present,
            origin: m.origin(name),
            aliases: &d.aliases,
            description: d.description.as_deref(),
        });
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
        return Ok(());
    }
    for r in &rows {
        println!(
            "{:14} {:10} {:3} sequences ({} fetched)  [{}]  {}",
            r.name,
            r.kind,
            r.sequences,
            r.fetched,
            r.origin.label(),
            r.description.unwrap_or("")
        );
    }
    Ok(())
}

/// Print the sequences of the dataset `name` (an alias is resolved), with
/// their tags, sources and whether each is fetched (`json`: one object).
pub fn show(m: &DatasetsManifest, data_root: &Path, name: &str, json: bool) -> anyhow::Result<()> {
    let name = m.canonical_name(name);
    let d = m.dataset(&name)?;
    let seqs: Vec<ShowSequence> = d
        .sequences
        .iter()
        .map(|s| {
            let dir = data_root.join(&name).join(&s.name);
            ShowSequence {
                name: &s.name,
                fetched: fetch::is_present(&dir, d.kind),
                tags: &s.tags,
                source: source_text(s),
                path: dir,
            }
        })
        .collect();
    if json {
        let v = serde_json::json!({
            "name": name,
            "kind": d.kind.as_str(),
            "origin": m.origin(&name),
            "aliases": d.aliases,
            "description": d.description,
            "licence": d.licence,
            "homepage": d.homepage,
            "sequences": seqs,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!(
        "{name}: kind {} [{}]",
        d.kind.as_str(),
        m.origin(&name).label()
    );
    for (k, v) in [
        ("description", &d.description),
        ("licence", &d.licence),
        ("homepage", &d.homepage),
    ] {
        if let Some(v) = v {
            println!("  {k}: {v}");
        }
    }
    for s in &seqs {
        let state = if s.fetched { "fetched" } else { "-" };
        println!(
            "  {:48} {:8} [{}] {}",
            s.name,
            state,
            s.tags.join(","),
            s.source
        );
    }
    Ok(())
}
