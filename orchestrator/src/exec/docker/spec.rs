//! What a run's container is: the runner as entrypoint with the runner API
//! arguments, the sequence and output folders bind-mounted, the isolation
//! (network, capabilities, privileges, init), the limits, the headless
//! environment and the labels (see the `docker` module documentation).

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use bollard::models::{ContainerCreateBody, HostConfig, Mount, MountType};

use super::labels::{LABEL_INSTANCE, LABEL_RUN_DIR, LABEL_RUN_KEY};
use crate::exec::contract::{ExecError, RunJob};
use crate::store;

/// Mount points inside the container (docs/runner-api.md).
pub const SEQUENCE_MOUNT: &str = "/data/sequence";
pub const OUTPUT_MOUNT: &str = "/data/output";

/// The canonical absolute path of `p` as UTF-8 (the engine takes mount
/// sources as strings).
pub fn abs(p: &Path) -> Result<String, ExecError> {
    let c = p
        .canonicalize()
        .map_err(|e| ExecError::Start(format!("{}: {e}", p.display())))?;
    c.to_str()
        .map(str::to_string)
        .ok_or_else(|| ExecError::Start(format!("{} is not a UTF-8 path", c.display())))
}

/// The container of one run: `runner` in `image` as `user`, the sequence
/// folder `seq` and the output folder `out` (absolute host paths) mounted,
/// `env` beside the headless defaults, labelled with the run and `instance`.
#[allow(clippy::too_many_arguments)]
pub fn container_body(
    job: &RunJob<'_>,
    image: &str,
    runner: &str,
    network: bool,
    env: &BTreeMap<String, String>,
    seq: &str,
    out: &str,
    user: (u32, u32),
    instance: &str,
) -> ContainerCreateBody {
    let mut envs: Vec<String> = vec![
        "HOME=/tmp".into(),
        "QT_QPA_PLATFORM=offscreen".into(),
        "MPLBACKEND=Agg".into(),
        "PYTHONUNBUFFERED=1".into(),
        format!("EVALCTL_RUN_KEY={}", job.run_key),
    ];
    envs.extend(env.iter().map(|(k, v)| format!("{k}={v}")));
    let labels = HashMap::from([
        (LABEL_RUN_KEY.to_string(), job.run_key.to_string()),
        (LABEL_INSTANCE.to_string(), instance.to_string()),
        (LABEL_RUN_DIR.to_string(), out.to_string()),
    ]);
    let limits = &job.spec.limits;
    let host = HostConfig {
        mounts: Some(vec![
            Mount {
                target: Some(SEQUENCE_MOUNT.into()),
                source: Some(seq.into()),
                typ: Some(MountType::BIND),
                read_only: Some(true),
                ..Default::default()
            },
            Mount {
                target: Some(OUTPUT_MOUNT.into()),
                source: Some(out.into()),
                typ: Some(MountType::BIND),
                read_only: Some(false),
                ..Default::default()
            },
        ]),
        network_mode: Some(if network {
            "bridge".into()
        } else {
            "none".into()
        }),
        cap_drop: Some(vec!["ALL".into()]),
        security_opt: Some(vec!["no-new-privileges".into()]),
        init: Some(true),
        memory: limits.memory.map(|m| m.0 as i64),
        // Swap = memory: no swap, so the limit is a real memory limit.
        memory_swap: limits.memory.map(|m| m.0 as i64),
        nano_cpus: limits.cpus.map(|c| (c * 1e9) as i64),
        pids_limit: limits.pids.map(|p| p as i64),
        ..Default::default()
    };
    ContainerCreateBody {
        image: Some(image.to_string()),
        entrypoint: Some(vec![runner.to_string()]),
        cmd: Some(vec![
            SEQUENCE_MOUNT.to_string(),
            format!("{SEQUENCE_MOUNT}/calibration.yaml"),
            OUTPUT_MOUNT.to_string(),
            format!("{OUTPUT_MOUNT}/{}", store::PARAMS_YAML),
        ]),
        user: Some(format!("{}:{}", user.0, user.1)),
        env: Some(envs),
        working_dir: Some(OUTPUT_MOUNT.into()),
        labels: Some(labels),
        attach_stdout: Some(true),
        attach_stderr: Some(true),
        tty: Some(false),
        host_config: Some(host),
        ..Default::default()
    }
}

/// A readable, unique container name: `evalctl-<key prefix>-<random>`.
pub fn container_name(run_key: &str) -> String {
    let key_part: String = run_key
        .chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .take(16)
        .collect();
    format!("evalctl-{key_part}-{:08x}", rand::random::<u32>())
}
