#!/bin/sh
# pip_install_test.sh PYTHON SOURCE BUILD: `pip install --no-build-isolation SOURCE` into a fresh venv made
# with --system-site-packages (Debian's Python is externally managed, and there is no PyPI here), reusing
# the configured CMake build BUILD: found by itself when it is SOURCE/build (setup.py's fast path, which
# must say so), else named by UWBSIM_CMAKE_BUILD_DIR; then, from outside the source tree,
# the installed package must be the one imported, carry its scenes, and generate.
set -eu
python=$1
src=$2
build=$3
work=$(mktemp -d "$build/pip_install_test.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "python_pip_install: $*" >&2; exit 1; }
"$python" -m venv --system-site-packages "$work/venv" || fail "cannot make a venv (python3-venv)"
log="$work/pip.log"
pip_install() {
  if ! "$work/venv/bin/pip" install -v --no-build-isolation --no-index --no-deps "$src" > "$log" 2>&1; then
    tail -20 "$log" >&2
    fail "pip install --no-build-isolation $src failed"
  fi
}
if [ "$(cd "$build" && pwd -P)" = "$(cd "$src" && pwd -P)/build" ]; then
  # The README's fast path: the source tree's configured build/ is found without UWBSIM_CMAKE_BUILD_DIR.
  (unset UWBSIM_CMAKE_BUILD_DIR; pip_install)
  grep -q "uwbsim setup.py: reusing the CMake build in" "$log" || \
    { grep "uwbsim setup.py" "$log" >&2; fail "setup.py did not reuse $build"; }
else
  (UWBSIM_CMAKE_BUILD_DIR="$build"; export UWBSIM_CMAKE_BUILD_DIR; pip_install)
fi
cd "$work"
env -u PYTHONPATH -u UWBSIM_DATA_DIR "$work/venv/bin/python" - "$work/venv" <<'PY' || fail "the installed package does not work"
import os, sys
import uwbsim
venv = sys.argv[1]
assert uwbsim.__file__.startswith(venv), f"imported {uwbsim.__file__}, not the venv's"
data = os.environ["UWBSIM_DATA_DIR"]
assert data.startswith(venv) and os.path.isfile(os.path.join(data, "scenes", "office.yaml")), data
assert os.path.isfile(os.path.join(data, "robots", "diff_drive.urdf")), data
table = uwbsim.Scene.load("office").generate(duration_s=2, seed=1)
assert table.rows > 100 and table.metadata["scene"] == "office", table.rows
print(f"installed {uwbsim.__file__}: {table.rows} rows")
PY
