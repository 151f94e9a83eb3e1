#!/usr/bin/env bash
# Ceres (localization::EpochSolver) vs SciPy least_squares(method='trf') on the same 2-D problems:
# 5, 8 and 9 anchors, nwls and wls-paper, the same initial guesses. Prints the table for bench/README.md.
#   bench/localization/run.sh [BUILD_DIR] [PER_SIZE]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-$root/build}"
per_size="${2:-200}"
py=/usr/bin/python3  # Debian's python3 with python3-scipy (the paper's solver)
if ! "$py" -c "import scipy" 2>/dev/null; then
  echo "run.sh: installing python3-scipy" >&2
  apt-get install -y python3-scipy >&2
fi
cmake --build "$build" --target localization_bench -j2 >&2
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$build/bench/localization/localization_bench" --problems "$out/problems.csv" --solutions "$out/ceres.csv" \
  --per-size "$per_size" --repeats 20 --seed 1
"$py" "$here/scipy_solve.py" "$out/problems.csv" "$out/scipy.csv" 3
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), scipy $("$py" -c 'import scipy; print(scipy.__version__)')"
echo "command: bench/localization/run.sh $build $per_size"
"$py" "$here/compare.py" "$out/ceres.csv" "$out/scipy.csv"
