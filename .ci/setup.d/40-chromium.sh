# Headless Chromium (Debian's `chromium` package) for the report tests: they open
# the self-contained HTML report, dump its DOM and take a screenshot
# (tests/report.rs). Flags used there: --headless --no-sandbox --disable-gpu
# --disable-quic --no-first-run --disable-background-networking
# --disable-component-update --disable-sync --user-data-dir=<new empty dir>; tests/pages.rs
# adds --use-angle=swiftshader --enable-unsafe-swiftshader for the three.js view (software WebGL).
if [ "$(id -u)" = 0 ]; then
    ci_apt_install chromium
fi
if command -v chromium >/dev/null 2>&1; then
    export CHROMIUM="$(command -v chromium)"
fi
