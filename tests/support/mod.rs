//! Helpers shared by the areas of the integration tests, a file per idea.
//! They depend on each other only downwards (`shared` on `checkout`,
//! `tum_fixture` on `shared`); no helper uses an area.

pub mod archives;
pub mod bin;
pub mod burn;
pub mod canonical;
pub mod checkout;
pub mod chromium;
#[cfg(feature = "docker")]
pub mod docker;
pub mod files;
pub mod frames;
pub mod http_server;
pub mod results;
pub mod sequence;
pub mod shared;
pub mod tum_fixture;
pub mod venv;
