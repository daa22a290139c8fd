# The bag tests (tests/bags.rs) write ROS 1/ROS 2 bags and MCAP files with the PyPI
# packages rosbags, mcap and mcap-ros2-support and compare evalctl with `evo_ape
# bag|bag2` (evo 1.38.1); tests/python.rs builds the posetools wheel with maturin
# and runs its pytest suite against evo in the same venv: one venv with the pinned
# versions of tests/support/bags-requirements.txt, re-created when that file changes.
# The tests find it through EVALCTL_BAGS_VENV.
_bags_req="$_ci_dir/../tests/support/bags-requirements.txt"
_bags_venv="${EVALCTL_BAGS_VENV:-${XDG_CACHE_HOME:-$HOME/.cache}/evalctl-ci/venv-bags}"
_bags_stamp="$_bags_venv/.requirements"
if ! cmp -s "$_bags_req" "$_bags_stamp" 2>/dev/null; then
    rm -rf "$_bags_venv"
    python3 -m venv "$_bags_venv" || return 1
    "$_bags_venv/bin/pip" install -q -r "$_bags_req" || return 1
    cp "$_bags_req" "$_bags_stamp"
fi
export EVALCTL_BAGS_VENV="$_bags_venv"
