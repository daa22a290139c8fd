# Refresh the package lists once; later scripts install what they need with
# `ci_apt_install PKG...` (quiet, non-interactive, skips what is installed).
if [ "$(id -u)" = 0 ]; then
    apt-get update -qq >/dev/null
fi
ci_apt_install() {
    local missing=()
    for p in "$@"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
    done
    if [ "${#missing[@]}" -gt 0 ]; then
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
    fi
}
