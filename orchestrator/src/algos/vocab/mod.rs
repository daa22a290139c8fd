//! The ORB vocabulary ORB-SLAM3 needs (DBoW2 text format), cached and checksummed.
//!
//! One idea per file:
//!
//! - [`format`](mod@format): the DBoW2 text format and its checks ([`VocabInfo`]);
//! - [`record`]: the cached file `<cache>/vocab/ORBvoc.txt` and its record
//!   `ORBvoc.json` ([`VocabRecord`]), and which file a runner reads;
//! - [`source`](mod@source): where the vocabulary may come from ([`VocabSource`]: `--vocab`,
//!   `EVALCTL_VOCAB_SOURCE`);
//! - [`official`]: fetching the official asset of `algorithms.yaml`;
//! - [`training`]: training one in the algorithm's own environment;
//! - [`ensure`](mod@ensure): deciding between them ([`VocabAction`]) and doing it.
//!
//! Which file a run used is part of its identity: [`runner_vocabulary`]
//! resolves the file the runner will read exactly as the runner does, and the
//! planner folds its sha256 into the run's build identity (so into the run key
//! and `run.json`): results made with different vocabularies never share a
//! run directory.
//!
//! This file only names the parts; they use each other in the order above
//! (each only those before it) and never this file.

pub mod ensure;
pub mod format;
pub mod official;
pub mod record;
pub mod source;
pub mod training;

pub use ensure::{decide, ensure, ensure_vocabulary, VocabAction};
pub use format::{VocabInfo, K, L};
pub use official::fetch_official;
pub use record::{cached, default_path, install, runner_vocabulary, TrainParams, VocabRecord};
pub use source::{set_source, source, VocabSource};
pub use training::{train, TrainOptions};

pub use crate::fetch::asset::FetchSettings;

// The lock file's place is the manifest's business; re-exported for existing callers.
pub use crate::manifest::algorithms::lock_path_for;
