//! Where the vocabulary comes from ([`VocabSource`]): `--vocab` for this
//! process ([`set_source`]), else `EVALCTL_VOCAB_SOURCE`, else `auto`.
//!
//! - **official** — the `orb_vocabulary` asset of the algorithm in
//!   `algorithms.yaml` (`super::official`);
//! - **trained** — trained in the algorithm's own environment
//!   (`super::training`);
//! - **auto** (default) — a cached vocabulary of either origin; else the
//!   official one; if that cannot be fetched, one line says why and one is
//!   trained.
//!
//! A leaf: which of them a call ends up using is decided in `super::ensure`.

/// Where the vocabulary comes from (`EVALCTL_VOCAB_SOURCE`, `--vocab`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum VocabSource {
    /// A cached one of either origin; else official; else trained.
    #[default]
    Auto,
    /// Only the official asset (fetched when the cached one is not official).
    Official,
    /// Only a trained one; the official asset is never fetched.
    Trained,
}

impl VocabSource {
    pub fn as_str(&self) -> &'static str {
        match self {
            VocabSource::Auto => "auto",
            VocabSource::Official => "official",
            VocabSource::Trained => "trained",
        }
    }

    /// Does a cached vocabulary of this origin satisfy the source?
    pub(super) fn accepts(&self, origin: &str) -> bool {
        match self {
            VocabSource::Auto => true,
            VocabSource::Official => origin == "official",
            VocabSource::Trained => origin == "trained",
        }
    }
}

/// The environment variable's spelling: clap's (`--vocab`), and empty = auto.
impl std::str::FromStr for VocabSource {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "" => Ok(VocabSource::Auto),
            v => <Self as clap::ValueEnum>::from_str(v, false).map_err(|_| {
                format!("{v:?} is not a vocabulary source (auto, official or trained)")
            }),
        }
    }
}

static SOURCE_OVERRIDE: std::sync::OnceLock<VocabSource> = std::sync::OnceLock::new();

/// Set the source for this process (the CLI's `--vocab`); wins over the
/// environment. Only the first call counts.
pub fn set_source(s: VocabSource) {
    let _ = SOURCE_OVERRIDE.set(s);
}

/// The source in effect: `--vocab`, else `$EVALCTL_VOCAB_SOURCE`, else auto.
pub fn source() -> anyhow::Result<VocabSource> {
    if let Some(s) = SOURCE_OVERRIDE.get() {
        return Ok(*s);
    }
    match std::env::var("EVALCTL_VOCAB_SOURCE") {
        Ok(v) => v
            .parse()
            .map_err(|e| anyhow::anyhow!("EVALCTL_VOCAB_SOURCE: {e}")),
        Err(_) => Ok(VocabSource::Auto),
    }
}
