//! Where evalctl caches things: the one cache root (`$EVALCTL_CACHE`, else
//! `$XDG_CACHE_HOME/evalctl`, else `~/.cache/evalctl`) under which the venvs,
//! vocabularies, image sources, wheels and build logs live.
//!
//! A leaf module (only `std`), so that `algos`, `images` and `exec` can all
//! name the cache without depending on one another.

use std::path::PathBuf;

/// The cache root for venvs, vocabularies, image sources, wheels and build logs.
pub fn cache_root() -> PathBuf {
    if let Some(p) = std::env::var_os("EVALCTL_CACHE") {
        return PathBuf::from(p);
    }
    if let Some(p) = std::env::var_os("XDG_CACHE_HOME") {
        return PathBuf::from(p).join("evalctl");
    }
    let home = std::env::var_os("HOME").unwrap_or_else(|| "/tmp".into());
    PathBuf::from(home).join(".cache/evalctl")
}
