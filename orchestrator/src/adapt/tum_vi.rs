//! Not written yet (issue 17): the manifest lists the sequences, fetch stops here.
use super::*;

pub fn adapt(input: &AdaptInput) -> Result<Adapted, AdaptError> {
    Err(AdaptError::Other(format!(
        "{}/{}: the {} adapter is not written yet",
        input.dataset_name,
        input.sequence.name,
        input.dataset.kind.as_str()
    )))
}
