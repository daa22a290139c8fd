# Docker engine for the docker executor's tests.
# Sourced by .ci/setup after 00-apt.sh: installs the engine, starts dockerd with
# nohup (no systemd here), waits until `docker info` answers, and creates the
# local base image `evalctl/base:bookworm` from a debootstrap root filesystem
# when it is absent (no container registry is reachable on these machines).
# The same base image is what `evalctl images bootstrap` creates.
ci_apt_install docker.io debootstrap busybox-static

export EVALCTL_BASE_IMAGE="${EVALCTL_BASE_IMAGE:-evalctl/base:bookworm}"
_dk_state="${EVALCTL_DOCKER_STATE:-/tmp/evalctl-docker}"
mkdir -p "$_dk_state"

if ! docker info >/dev/null 2>&1; then
    nohup "$(command -v dockerd || echo /usr/sbin/dockerd)" >"$_dk_state/dockerd.log" 2>&1 &
    echo $! >"$_dk_state/dockerd.pid"
    for _i in $(seq 1 60); do
        docker info >/dev/null 2>&1 && break
        sleep 0.5
    done
    if ! docker info >/dev/null 2>&1; then
        echo "setup: dockerd did not start; last lines of $_dk_state/dockerd.log:" >&2
        tail -n 20 "$_dk_state/dockerd.log" >&2
        return 1
    fi
fi

if ! docker image inspect "$EVALCTL_BASE_IMAGE" >/dev/null 2>&1; then
    # The mirror apt is configured with (deb822 sources first, then sources.list).
    # (`|| true` inside: under `set -o pipefail` a missing file must not end the setup.)
    _dk_mirror="$( { sed -n 's/^URIs:[[:space:]]*\([^[:space:]]*\/debian\)$/\1/p' /etc/apt/sources.list.d/*.sources 2>/dev/null || true; } | head -n 1)"
    if [ -z "$_dk_mirror" ]; then
        _dk_mirror="$( { sed -n 's/^deb[[:space:]]\+\(\[[^]]*\][[:space:]]\+\)\?\([^[:space:]]*\/debian\)[[:space:]].*/\2/p' /etc/apt/sources.list 2>/dev/null || true; } | head -n 1)"
    fi
    _dk_mirror="${_dk_mirror:-http://deb.debian.org/debian}"
    _dk_root="$(mktemp -d /tmp/evalctl-rootfs.XXXXXX)"
    _dk_t0=$(date +%s)
    # python3 is in the base because the runners (runners/common) are Python.
    debootstrap --variant=minbase --include=python3 bookworm "$_dk_root" "$_dk_mirror" \
        >"$_dk_state/debootstrap.log" 2>&1 || {
        echo "setup: debootstrap failed; see $_dk_state/debootstrap.log" >&2
        tail -n 20 "$_dk_state/debootstrap.log" >&2
        rm -rf "$_dk_root"
        return 1
    }
    rm -rf "$_dk_root"/var/cache/apt/archives/*.deb "$_dk_root"/var/lib/apt/lists/*
    tar -C "$_dk_root" -c . | docker import \
        -c 'ENV LANG=C.UTF-8' -c 'CMD ["/bin/bash"]' - "$EVALCTL_BASE_IMAGE" >/dev/null
    rm -rf "$_dk_root"
    echo "setup: base image $EVALCTL_BASE_IMAGE bootstrapped in $(( $(date +%s) - _dk_t0 )) s"
fi

# The build layer the C++ seed images share (dockerfiles/fragments/cv-dev.dockerfile: apt-get of
# ~2 GB of Debian build packages, mostly download). Built here, beside the lints of .ci/run,
# instead of inside the images test; the engine's layer cache then serves the images' builds
# (classic builder, as evalctl's own builds: same parent and same instruction text, the same
# layer). A no-op when the layer is cached; a failure only costs that time later.
_dk_fragment="$_ci_dir/../dockerfiles/fragments/cv-dev.dockerfile"
if [ -f "$_dk_fragment" ]; then
    _dk_warm="$(mktemp -d /tmp/evalctl-cv-dev.XXXXXX)"
    { echo "FROM $EVALCTL_BASE_IMAGE"; cat "$_dk_fragment"; } >"$_dk_warm/Dockerfile"
    _dk_t0=$(date +%s)
    if DOCKER_BUILDKIT=0 docker build -q -t evalctl-ci/cv-dev-layer "$_dk_warm" \
        >"$_dk_state/cv-dev.log" 2>&1; then
        echo "setup: the images' shared cv-dev layer ready in $(( $(date +%s) - _dk_t0 )) s"
    else
        echo "setup: warning: the cv-dev layer did not build here (see $_dk_state/cv-dev.log); the images test builds it" >&2
    fi
    rm -rf "$_dk_warm"
fi
unset _dk_state _dk_mirror _dk_root _dk_t0 _i _dk_fragment _dk_warm
