#!/usr/bin/env bash
# Times `uwbsim experiment` cold (a fresh output folder, nothing cached) for one profile and prints the wall
# time, the CPU time and the load average around it, plus the report's Cost section.
# Usage: bench/experiment/run.sh [quick|paper] [path/to/uwbsim] [more experiment flags, e.g. --jobs 1]
# KEEP=FILE copies the run's summary.json there (to compare the bytes of two runs).
set -euo pipefail
cd "$(dirname "$0")/../.."
profile="${1:-quick}"
bin="${2:-build/apps/uwbsim}"
shift $(($# > 2 ? 2 : $#))
[[ -x "$bin" ]] || { echo "no uwbsim at $bin: build first (scripts/build.sh)" >&2; exit 2; }
out="$(mktemp -d)/experiment"
trap 'rm -rf "$(dirname "$out")"' EXIT
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
start=$(date +%s.%N)
/usr/bin/time -f "cpu: %U s user, %S s system, max RSS %M KiB" "$bin" experiment --quiet --profile "$profile" --out "$out" "$@"
end=$(date +%s.%N)
echo "profile $profile: wall $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }') s; load after: $(cut -d' ' -f1-3 /proc/loadavg)"
sed -n '/^## Cost$/,$p' "$out/report.md"
[[ -z "${KEEP:-}" ]] || cp "$out/summary.json" "$KEEP"
