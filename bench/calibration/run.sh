#!/usr/bin/env bash
# eWINE cross-check of the channel model (issue 3), reproducible:
#   bench/calibration/run.sh [BUILD_DIR]
# 1. installs python3-numpy / python3-scipy / python3-sklearn when missing (Debian, apt-get; sudo when
#    not root), 2. builds channel_dump, 3. refits (tools/fit_channel.py, printed for comparison with
#    the defaults in sim/channel_model.h), 4. dumps synthetic samples and 5. trains a scikit-learn MLP on
#    them and tests it on the real eWINE rows.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="${1:-$repo/build-calibration}"
data="$repo/../shared/data"
ewine="$data/ewine_features.csv"
py=/usr/bin/python3  # Debian's interpreter, which sees the python3-* packages

if [[ ! -f "$ewine" ]]; then
  echo "run.sh: $ewine is missing: the eWINE cross-check cannot run" >&2
  exit 1
fi
if ! "$py" -c "import numpy, scipy, sklearn" 2>/dev/null; then
  sudo=""
  [[ "$(id -u)" -ne 0 ]] && sudo="sudo"
  $sudo apt-get install -y python3-numpy python3-scipy python3-sklearn
fi

cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target channel_dump -j2

out="$build/calibration"
mkdir -p "$out"
echo "== refit (tools/fit_channel.py)"
"$py" "$repo/tools/fit_channel.py" --data "$data" | sed '/^Replica/,$d'
echo "== synthetic samples"
"$build/bench/calibration/channel_dump" --ewine "$ewine" --out "$out/synthetic_ewine_distances.csv" --reps 2 --seed 1
"$build/bench/calibration/channel_dump" --ewine "$ewine" --out "$out/synthetic_uniform_distances.csv" \
  --distance uniform --seed 2
echo "== cross-check"
"$py" "$here/crosscheck.py" --table --ewine "$ewine" \
  "$out/synthetic_ewine_distances.csv" "$out/synthetic_uniform_distances.csv"
