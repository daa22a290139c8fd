//! What every adapter file imports: the adapters' input, output and errors,
//! the canonical files, the shared file helpers, and the manifest types they
//! read.

pub(crate) use std::path::{Path, PathBuf};

pub(crate) use super::canonical::*;
pub(crate) use super::files::*;
pub(crate) use super::input::*;
pub(crate) use crate::manifest::datasets::Camera;
