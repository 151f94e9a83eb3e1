#!/usr/bin/env bash
# Training-data read speed and memory (issue 10, "Training on millions of rows").
# Makes a ~1.58M-row, ~170 MB measurement CSV with `uwbsim generate` (corridor, 9 anchors, test, seed 1),
# then times `uwbsim train --max-rows 10000 --epochs 1` on it under /usr/bin/time -v (wall, max RSS),
# against the same command on a 2-row-per-anchor tiny CSV for the process baseline. The read speed is the
# file size over the difference of the two wall times (the 10,000-row training epoch is in both).
# Then the same for all rows kept (no --max-rows; --hidden 1 --batch 4096 --threads 1 so the one epoch is
# short), where the feature matrix is the whole 1.57M x 4 floats. Also prints md5 of the CSV and the
# models, which must not change with the reader.
# Usage: bench/train_io/run.sh [UWBSIM_BINARY] [WORK_DIR] [REPEATS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="${1:-$here/../../build/apps/uwbsim}"
work="${2:-/tmp/uwbsim_train_io}"
repeats="${3:-3}"
mkdir -p "$work"
big="$work/big.csv"
if [[ ! -s "$big" ]]; then
  "$bin" generate --scene corridor --anchors 9 --trajectory test --duration 5950 --seed 1 --quiet --out "$big"
fi
small="$work/small.csv"
"$bin" generate --scene corridor --anchors 9 --trajectory test --duration 10 --seed 1 --quiet --out "$small"
rows=$(($(wc -l <"$big") - 1))
bytes=$(stat -c %s "$big")
echo "data: $big, $rows rows, $bytes bytes; md5 $(md5sum <"$big" | cut -d' ' -f1)"

train_args=(--features rx,fp,rssd,std --hidden 3x100 --max-rows 10000 --epochs 1 --seed 1)
run() {  # run <csv> <model>: prints "wall_s max_rss_kb cpu_s"
  local log="$work/time.log"
  /usr/bin/time -v "$bin" train --data "$1" "${train_args[@]}" --out "$2" >/dev/null 2>"$log"
  local wall rss
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; print s}' "$log")
  rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$log")
  cpu=$(awk -F': ' '/User time|System time/ {s += $2} END {print s}' "$log")
  echo "$wall $rss $cpu"
}

cat /dev/null >"$work/results.txt"
for mode in max-rows all-rows; do
if [[ $mode == all-rows ]]; then
  train_args=(--features rx,fp,rssd,std --hidden 1 --epochs 1 --batch 4096 --threads 1 --seed 1)
  echo "all rows kept: ${train_args[*]}"
else
  echo "--max-rows 10000: ${train_args[*]}"
fi
for ((i = 1; i <= repeats; i++)); do
  read -r small_wall small_rss small_cpu < <(run "$small" "$work/small.uwbmodel")
  read -r big_wall big_rss big_cpu < <(run "$big" "$work/big.uwbmodel")
  awk -v b="$bytes" -v bw="$big_wall" -v sw="$small_wall" -v br="$big_rss" -v sr="$small_rss" -v rows="$rows" \
      -v bc="$big_cpu" -v sc="$small_cpu" 'BEGIN {
    read_s = bw - sw; if (read_s <= 0) read_s = 0.001
    cpu_s = bc - sc; if (cpu_s <= 0) cpu_s = 0.001
    printf "run: big %.2f s wall (%.2f s CPU), %d KB max RSS | baseline %.2f s (%.2f s CPU), %d KB | read %.2f s wall = %.0f MB/s, %.2f s CPU = %.0f MB/s | above baseline %.1f MB (feature matrix %.1f MB)\n",
      bw, bc, br, sw, sc, sr, read_s, b / read_s / 1e6, cpu_s, b / cpu_s / 1e6, (br - sr) / 1024, rows * 4 * 4 / 1048576 }' | tee -a "$work/results.txt"
done
echo "model md5 ($mode) $(md5sum <"$work/big.uwbmodel" | cut -d' ' -f1)"
done
