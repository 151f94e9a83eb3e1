#!/usr/bin/env bash
# Issue 6 benchmark: frames per second of uwb::renders at 1280x720 on this machine.
#  1. render_bench: a hand-built office-sized scene, render only and end to end (render, read back,
#     pipe to ffmpeg/libx264, MP4), for --view top, 3d and both.
#  2. `uwbsim render` end to end on a 20 s generated office run (includes reading the CSV, people and
#     robot poses from sim/), for --view top and 3d.
# Usage: bench/renders/run.sh [BUILD_DIR]   (default: build-ren)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build-ren}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target render_bench uwbsim -j2 >/dev/null
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
echo "machine: $(lscpu | sed -n 's/^Model name: *//p') ($(nproc) cores), $(glxinfo 2>/dev/null | grep -m1 'OpenGL renderer' || echo 'OSMesa llvmpipe')"
"$build/bench/renders/render_bench" --frames 300 --size 1280x720 --out "$tmp"
bin="$build/apps/uwbsim"
"$bin" generate --scene office --duration 20 --quiet --out "$tmp/office.csv"
"$bin" localize --data "$tmp/office.csv" --methods nwls,robust --quiet --out "$tmp/loc.csv"
for view in top 3d both; do
  "$bin" render --scene office --data "$tmp/office.csv" --results "$tmp/loc.csv" --view "$view" \
    --size 1280x720 --fps 30 --out "$tmp/office_$view.mp4"
done
