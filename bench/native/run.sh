#!/usr/bin/env bash
# What -DUWB_NATIVE=ON (-march=native for the MLP kernels, model/CMakeLists.txt) gains in training.
# Generates the recommended training set once (scenes/recipes/training.yaml, with the portable binary),
# then trains the same model on it with both binaries, interleaved, REPEATS times each, and prints the
# CPU seconds (user + sys, /usr/bin/time) and wall seconds of each run, the median ratio, and the md5 of
# the models (the portable and the native binary give different bytes; each must repeat its own).
# Usage: bench/native/run.sh PORTABLE_UWBSIM NATIVE_UWBSIM [WORK_DIR] [REPEATS]
#   e.g. cmake -S . -B build-native -DCMAKE_BUILD_TYPE=Release -DUWB_NATIVE=ON -DUWB_BUILD_TESTS=OFF \
#          -DUWB_BUILD_BENCH=OFF && cmake --build build-native -j2 --target uwbsim
#        bench/native/run.sh build/apps/uwbsim build-native/apps/uwbsim
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
portable="$1"
native="$2"
work="${3:-/tmp/uwbsim_native_bench}"
repeats="${4:-3}"
mkdir -p "$work"
if [[ ! -s "$work/data/manifest.json" ]]; then
  rm -rf "$work/data"
  "$portable" dataset --quiet --recipe "$here/../../scenes/recipes/training.yaml" --out "$work/data" >/dev/null
fi
train_args=(--features rx,fp,rssd,std --hidden 10x300 --epochs 2 --batch 64 --threads 1 --max-rows 60000 --seed 1)
echo "train ${train_args[*]} on $work/data"
run() {  # run <binary> <model> <log>: prints "cpu_s wall_s"
  /usr/bin/time -f "%U %S %e" -o "$work/time.txt" "$1" train --data "$work/data" "${train_args[@]}" --out "$2" \
    >/dev/null 2>"$3"
  awk '{printf "%.2f %.2f\n", $1 + $2, $3}' "$work/time.txt"
}
: >"$work/results.txt"
for ((i = 1; i <= repeats; i++)); do
  read -r pc pw < <(run "$portable" "$work/portable-$i.uwbmodel" "$work/portable-$i.log")
  read -r nc nw < <(run "$native" "$work/native-$i.uwbmodel" "$work/native-$i.log")
  echo "$pc $pw $nc $nw" >>"$work/results.txt"
  echo "run $i: portable ${pc} s CPU (${pw} s wall), native ${nc} s CPU (${nw} s wall)"
done
median() { sort -n | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
echo "median CPU s: portable $(cut -d' ' -f1 "$work/results.txt" | median), native $(cut -d' ' -f3 "$work/results.txt" | median)"
echo "CPU-time ratio portable/native, median of the runs: $(awk '{printf "%.2f\n", $1 / $3}' "$work/results.txt" | median)"
echo "last epoch of the last run (the trainer's own timing, excluding loading):"
tail -n 1 "$work/portable-$repeats.log" | sed 's/^/  portable: /'
tail -n 1 "$work/native-$repeats.log" | sed 's/^/  native:   /'
for f in "$work"/portable-*.uwbmodel "$work"/native-*.uwbmodel; do echo "$(md5sum <"$f" | cut -d' ' -f1) $(basename "$f")"; done
