//! The labels on a run's container and what evalctl finds by them: the
//! evalctl process that owns it (`evalctl.instance`), so a starting docker
//! executor removes the containers of dead evalctls, and a test lists its
//! own.

use std::collections::HashMap;

use bollard::models::ContainerSummary;
use bollard::query_parameters::{ListContainersOptionsBuilder, RemoveContainerOptionsBuilder};
use bollard::Docker;
use chrono::Utc;

use crate::exec::contract::ExecError;
use crate::store::{Liveness, Owner};

/// Label: the run key of the container's run.
pub const LABEL_RUN_KEY: &str = "evalctl.run_key";
/// Label: the evalctl process that owns the container (see [`instance_label`]).
pub const LABEL_INSTANCE: &str = "evalctl.instance";
/// Label: the host path of the run folder.
pub const LABEL_RUN_DIR: &str = "evalctl.run_dir";

/// `evalctl.instance` of this process: `host/pid/start_ticks/boot_id`.
pub fn instance_label(o: &Owner) -> String {
    format!("{}/{}/{}/{}", o.host, o.pid, o.start_ticks, o.boot_id)
}

/// Parse an `evalctl.instance` label back into an owner.
pub fn parse_instance(label: &str) -> Option<Owner> {
    let mut it = label.splitn(4, '/');
    let host = it.next()?.to_string();
    let pid = it.next()?.parse().ok()?;
    let start_ticks = it.next()?.parse().ok()?;
    let boot_id = it.next()?.to_string();
    Some(Owner {
        host,
        pid,
        start_ticks,
        boot_id,
        since: Utc::now(),
    })
}

fn engine_err(e: impl std::fmt::Display) -> ExecError {
    ExecError::Engine(format!("Docker engine: {e}"))
}

/// Every container, running or not, that carries `label` (`key` or
/// `key=value`).
async fn containers_labelled(
    docker: &Docker,
    label: &str,
) -> Result<Vec<ContainerSummary>, ExecError> {
    let filters = HashMap::from([("label", vec![label])]);
    let opts = ListContainersOptionsBuilder::default()
        .all(true)
        .filters(&filters)
        .build();
    docker.list_containers(Some(opts)).await.map_err(engine_err)
}

/// Remove (force: kill + remove) every evalctl container whose owning
/// evalctl process is dead on this host. Returns how many were removed.
pub async fn remove_orphans(docker: &Docker) -> Result<usize, ExecError> {
    let list = containers_labelled(docker, LABEL_INSTANCE).await?;
    let mut n = 0;
    for c in list {
        let (Some(id), Some(labels)) = (c.id, c.labels) else {
            continue;
        };
        let Some(owner) = labels.get(LABEL_INSTANCE).and_then(|l| parse_instance(l)) else {
            continue;
        };
        if owner.liveness() != Liveness::Dead {
            continue;
        }
        let rm = RemoveContainerOptionsBuilder::default().force(true).build();
        match docker.remove_container(&id, Some(rm)).await {
            Ok(()) => n += 1,
            Err(bollard::errors::Error::DockerResponseServerError {
                status_code: 404, ..
            }) => {}
            Err(e) => return Err(engine_err(e)),
        }
    }
    Ok(n)
}

/// The containers of the evalctl instance `instance` still present.
pub async fn own_containers(docker: &Docker, instance: &str) -> Result<Vec<String>, ExecError> {
    let label = format!("{LABEL_INSTANCE}={instance}");
    let list = containers_labelled(docker, &label).await?;
    Ok(list.into_iter().filter_map(|c| c.id).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instance_labels_round_trip() {
        let o = Owner::current();
        let p = parse_instance(&instance_label(&o)).expect("parse");
        assert_eq!(
            (p.host, p.pid, p.start_ticks, p.boot_id),
            (o.host, o.pid, o.start_ticks, o.boot_id)
        );
        assert!(parse_instance("garbage").is_none());
        assert!(parse_instance("h/notanumber/1/b").is_none());
    }
}
