//! A container's output, streamed to `stdout.log` / `stderr.log` as it
//! arrives: attached before the start so nothing is missed, copied by a task
//! on the engine's runtime.

use std::fs::File;
use std::io::Write;

use bollard::query_parameters::AttachContainerOptionsBuilder;
use bollard::Docker;
use futures_util::StreamExt;
use tokio::runtime::Runtime;
use tokio::task::JoinHandle;

use crate::exec::contract::ExecError;

/// Attach to container `id` and copy its output into `stdout_f` /
/// `stderr_f` until it ends; the returned task finishes when the output
/// does.
pub fn stream_to_logs(
    rt: &Runtime,
    docker: &Docker,
    id: &str,
    stdout_f: &File,
    stderr_f: &File,
) -> Result<JoinHandle<()>, ExecError> {
    let attach_opts = AttachContainerOptionsBuilder::default()
        .stream(true)
        .stdout(true)
        .stderr(true)
        .logs(true)
        .build();
    let attached = rt
        .block_on(docker.attach_container(id, Some(attach_opts)))
        .map_err(|e| ExecError::Start(format!("cannot attach to the container: {e}")))?;
    let mut so = stdout_f
        .try_clone()
        .map_err(|e| ExecError::Start(e.to_string()))?;
    let mut se = stderr_f
        .try_clone()
        .map_err(|e| ExecError::Start(e.to_string()))?;
    let mut output = attached.output;
    let copier = rt.spawn(async move {
        while let Some(item) = output.next().await {
            match item {
                Ok(bollard::container::LogOutput::StdErr { message }) => {
                    let _ = se.write_all(&message);
                }
                Ok(bollard::container::LogOutput::StdOut { message })
                | Ok(bollard::container::LogOutput::Console { message }) => {
                    let _ = so.write_all(&message);
                }
                Ok(_) => {}
                Err(_) => break,
            }
        }
    });
    Ok(copier)
}
