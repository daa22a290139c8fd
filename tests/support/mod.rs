//! Helpers shared by the areas of the integration tests.

pub mod http_server;
pub mod results;
pub mod tum_fixture;
