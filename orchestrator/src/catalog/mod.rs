//! What the dataset commands do with the manifest and the data root, beyond
//! fetching itself ([`crate::fetch`]): `fetch`'s run with its Ctrl-C and
//! lines ([`fetching`]), `datasets list|show` ([`listing`]), `datasets add`
//! ([`add`]) and `datasets verify` ([`verify`]). It uses `fetch`, `manifest`,
//! `adapt` and `fsutil`; [`crate::cli::datasets`] calls it, never the reverse.

pub mod add;
pub mod fetching;
pub mod listing;
pub mod verify;
