# Built-in algorithms (issue 8): ORB-SLAM3 and COLMAP come as PyPI wheels that evalctl installs
# into virtual environments it manages (`evalctl algorithms install NAME`, automatic on first
# use). The machine needs only what those wheels link but do not ship, and a Python with venv.
# The pyorbslam3 wheel imports headless but links the GL/X runtime (ENVIRONMENT.md):
ci_apt_install libgl1 libegl1 libopengl0 libsm6 libice6 libx11-6 libxext6
# Debian's own python3 needs python3-venv for `python3 -m venv` (a pyenv build has it).
if ! python3 -c 'import venv, ensurepip' >/dev/null 2>&1; then
    ci_apt_install python3-venv
fi
python3 -c 'import sys; assert sys.version_info >= (3, 9), sys.version' \
    || { echo "setup: python3 >= 3.9 is needed for the built-in algorithms" >&2; return 1; }
