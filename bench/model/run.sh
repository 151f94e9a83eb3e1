#!/usr/bin/env bash
# Classifier benchmark (issue 4): uwbsim's C++ MLP trainer against PyTorch on this machine, in one run.
# Same architecture, rows, split, batch, epochs, optimizer and thread count on both sides.
# Usage: bench/model/run.sh [--hidden 10x300] [--epochs 2] [--batch 64] [--threads 2]
#   BUILD_DIR (default build-model) is where model_bench is built; results go to bench/model/results.txt.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${BUILD_DIR:-$root/build-model}"
hidden=10x300 epochs=2 batch=64 threads=2
while (($#)); do
  case "$1" in
    --hidden) hidden="$2"; shift 2 ;;
    --epochs) epochs="$2"; shift 2 ;;
    --batch) batch="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    *) echo "run.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
data="$root/../shared/data/ewine_features.csv"
[[ -f "$data" ]] || { echo "run.sh: $data is missing" >&2; exit 2; }

# Debian's PyTorch. The PATH python may be another interpreter (pyenv); prefer one that has torch.
python=""
for py in python3 /usr/bin/python3; do
  if "$py" -c 'import torch' 2>/dev/null; then python="$py"; break; fi
done
if [[ -z "$python" ]]; then
  sudo=""; [[ $(id -u) -ne 0 ]] && sudo="sudo"
  echo "run.sh: installing python3-torch" >&2
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq python3-torch >&2
  python=/usr/bin/python3
fi

if [[ ! -x "$build/bench/model/model_bench" && ! -x "$build/bench_model/model_bench" ]]; then
  # The figures in bench/README.md ("Classifier") are of the -march=native kernels; UWB_NATIVE=OFF for the
  # portable default build.
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DUWB_NATIVE="${UWB_NATIVE:-ON}" >/dev/null
  cmake --build "$build" --target model_bench -j2 >/dev/null
fi
bench="$build/bench/model/model_bench"
[[ -x "$bench" ]] || bench="$build/bench_model/model_bench"

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
out="$root/bench/model/results.txt"
{
  echo "machine $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores"
  echo "load_average_before $(cut -d' ' -f1 /proc/loadavg)"
  echo "config hidden=$hidden epochs=$epochs batch=$batch threads=$threads data=ewine_features.csv features=rx,fp,rssd"
  "$bench" --data "$data" --hidden "$hidden" --epochs "$epochs" --batch "$batch" --threads "$threads" --dump "$tmp/split.csv"
  # Context: the C++ trainer on one thread (one epoch).
  "$bench" --data "$data" --hidden "$hidden" --epochs 1 --batch "$batch" --threads 1 2>/dev/null |
    sed -n 's/^cpp_sec_per_epoch /cpp_1thread_sec_per_epoch /p; s/^cpp_cpu_sec_per_epoch /cpp_1thread_cpu_sec_per_epoch /p'
  "$python" "$root/bench/model/torch_bench.py" --split "$tmp/split.csv" --hidden "$hidden" --epochs "$epochs" \
    --batch "$batch" --threads "$threads"
  echo "load_average_after $(cut -d' ' -f1 /proc/loadavg)"
} | tee "$tmp/results.txt"
awk '
  { v[$1] = $2 }
  END {
    printf "ratio_torch_over_cpp_sec_per_epoch %.2f\n", v["torch_sec_per_epoch"] / v["cpp_sec_per_epoch"]
    printf "ratio_torch_over_cpp_best_sec_per_epoch %.2f\n", v["torch_best_sec_per_epoch"] / v["cpp_best_sec_per_epoch"]
    printf "ratio_torch_over_cpp_cpu_sec_per_epoch %.2f\n", v["torch_cpu_sec_per_epoch"] / v["cpp_cpu_sec_per_epoch"]
    printf "accuracy_difference_points %.2f\n", 100 * (v["cpp_val_accuracy"] - v["torch_val_accuracy"])
    printf "cpp_train_fraction_of_gemm_peak %.2f\n", v["cpp_train_gflops"] / v["gemm_peak_gflops_" threads_key "threads"]
  }' threads_key="$threads" "$tmp/results.txt" | tee -a "$tmp/results.txt"
cp "$tmp/results.txt" "$out"
echo "wrote $out" >&2
