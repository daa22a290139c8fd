# A real single-node Slurm cluster for the slurm executor's tests:
# munge (authentication), slurmctld (controller) and slurmd (the one compute
# node), all on this machine, configured under one folder.
#
# Sourced by .ci/setup (bash, `set -euo pipefail`). Idempotent: when the
# controller already answers with our configuration, nothing is restarted.
# Exports SLURM_CONF (read by sbatch/squeue/scontrol/scancel and by the tests).
#
# Deliberate settings beyond a minimal single-node slurm.conf:
# - MinJobAge=600: a finished job stays visible in `scontrol show job` for
#   10 minutes (default 300 s), longer than any test follows a job, so the
#   follower always sees the final Slurm state; evalctl still copes with jobs
#   that have aged out (the run directory is the truth).
# - KillWait=5: SIGTERM → SIGKILL interval on time limit / scancel (default 30 s)
#   keeps the time-limit test short while leaving `evalctl exec-run` time to run
#   its signal ladder and write run.json.
# - MaxArraySize=100001: arrays of the 1 000-run benchmark and beyond
#   (default 1001 allows indices 0..1000 only).
# - SchedulerParameters=bf_interval=2 + sched_min_interval: throttled array
#   tasks (%T) start within ~1–2 s of a slot freeing up.
# - The node line comes from `slurmd -C` (the real CPU layout; a node that
#   claims more than it has would be drained), memory from /proc/meminfo.

if [ "$(id -u)" != 0 ]; then
    echo "setup: 30-slurm.sh needs root (installs packages, starts daemons); skipped" >&2
else
    ci_apt_install slurmctld slurmd slurm-client munge

    _slurm_dir=/var/lib/evalctl-slurm
    _slurm_conf="$_slurm_dir/slurm.conf"
    _slurm_host="$(hostname -s)"
    mkdir -p "$_slurm_dir/state" "$_slurm_dir/spool" "$_slurm_dir/log" "$_slurm_dir/run"

    # --- munge: key (1024 random bytes, munge:munge, 0400) and daemon --------
    mkdir -p /run/munge /etc/munge /var/lib/munge /var/log/munge
    chown munge:munge /run/munge /etc/munge /var/lib/munge /var/log/munge
    if [ ! -s /etc/munge/munge.key ]; then
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    fi
    chown munge:munge /etc/munge/munge.key
    chmod 0400 /etc/munge/munge.key
    if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
        runuser -u munge -- /usr/sbin/munged
        for _i in $(seq 1 50); do
            munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
            sleep 0.1
        done
        munge -n | unmunge >/dev/null || { echo "setup: munged did not start" >&2; false; }
    fi

    # --- slurm.conf ------------------------------------------------------------
    # `slurmd -C` prints "NodeName=... CPUs=... Boards=... SocketsPerBoard=...
    # CoresPerSocket=... ThreadsPerCore=... RealMemory=..." for this machine.
    # (sed reads all of it: `head` could SIGPIPE slurmd under pipefail.)
    _node_hw="$(slurmd -C | sed -n -e '1{s/^NodeName=[^ ]* //;s/ *RealMemory=[0-9]*//;p;}')"
    _mem_mb=$(( $(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024 * 9 / 10 ))
    _conf_new="$(cat <<EOF
# Written by .ci/setup.d/30-slurm.sh — a single-node cluster for evalctl's tests.
ClusterName=evalctl
SlurmctldHost=${_slurm_host}(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=2,sched_min_interval=200000
MinJobAge=600
KillWait=5
MaxArraySize=100001
MaxJobCount=200000
StateSaveLocation=${_slurm_dir}/state
SlurmdSpoolDir=${_slurm_dir}/spool
SlurmctldPidFile=${_slurm_dir}/run/slurmctld.pid
SlurmdPidFile=${_slurm_dir}/run/slurmd.pid
SlurmctldLogFile=${_slurm_dir}/log/slurmctld.log
SlurmdLogFile=${_slurm_dir}/log/slurmd.log
NodeName=${_slurm_host} NodeAddr=127.0.0.1 ${_node_hw} RealMemory=${_mem_mb} State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
)"
    export SLURM_CONF="$_slurm_conf"
    _slurm_restart=1
    if [ -f "$_slurm_conf" ] && [ "$(cat "$_slurm_conf")" = "$_conf_new" ] \
        && [[ "$(scontrol ping 2>/dev/null || true)" == *"is UP"* ]]; then
        _slurm_restart=0
    fi
    if [ "$_slurm_restart" = 1 ]; then
        # Stop only daemons started from our own pid files (never by name).
        for _pf in "$_slurm_dir/run/slurmd.pid" "$_slurm_dir/run/slurmctld.pid"; do
            if [ -s "$_pf" ]; then
                kill "$(cat "$_pf")" 2>/dev/null || true
            fi
        done
        sleep 0.5
        printf '%s\n' "$_conf_new" > "$_slurm_conf"
        # Clients without SLURM_CONF (a shell opened later) find the same cluster.
        if [ ! -e /etc/slurm/slurm.conf ]; then
            mkdir -p /etc/slurm
            ln -s "$_slurm_conf" /etc/slurm/slurm.conf
        fi
        # -c: start clean (no jobs from an earlier configuration).
        slurmctld -c -f "$_slurm_conf"
        slurmd -f "$_slurm_conf"
    fi

    # --- wait until the node is idle (normally < 1 s) --------------------------
    _slurm_ok=0
    for _i in $(seq 1 100); do
        _st="$(sinfo -h -N -n "$_slurm_host" -o '%T' 2>/dev/null || true)"
        case "$_st" in
            idle|mixed|allocated) _slurm_ok=1; break ;;
        esac
        sleep 0.2
    done
    if [ "$_slurm_ok" != 1 ]; then
        echo "setup: slurm node ${_slurm_host} is not idle (state '${_st}'); see $_slurm_dir/log/" >&2
        false
    fi
    echo "setup: slurm up (SLURM_CONF=$SLURM_CONF, node ${_slurm_host}: ${_node_hw} RealMemory=${_mem_mb})"
    unset _slurm_dir _slurm_conf _slurm_host _node_hw _mem_mb _conf_new _slurm_restart _pf _i _st _slurm_ok
fi
