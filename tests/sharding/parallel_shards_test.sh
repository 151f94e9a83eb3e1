#!/usr/bin/env bash
# Runs `uwbsim COMMAND ARGS...` once whole and as 3 shards through GNU parallel (`--shard {}/3`, each to
# its own --out; the shards with glibc's FMA/AVX code paths switched off, as on another host), merges the
# shards with `uwbsim merge`, and checks the merge is byte-identical to the unsharded run
# (tests/sharding/CMakeLists.txt registers one line per command).
# Usage: parallel_shards_test.sh UWBSIM COMMAND [ARGS...]   (ARGS without --out and --shard)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
source "$here/shard_checks.sh"
(($# >= 2)) || fail "usage: parallel_shards_test.sh UWBSIM COMMAND [ARGS...]"
bin="$1"
shift
[[ -x "$bin" ]] || fail "uwbsim binary $bin is not executable"
command -v parallel >/dev/null || cannot_run "GNU parallel is not installed (scripts/setup.sh installs it)"

work="$(mktemp -d "${TMPDIR:-/tmp}/uwbsim-parallel-shards.XXXXXX")"
trap 'rm -rf "$work"' EXIT
shards=3

"$bin" "$@" --out "$work/whole" || fail "the unsharded run exited $?"
# The shards run as on an older host: GLIBC_TUNABLES hides AVX, AVX2, FMA and AVX-512 from glibc, so its
# libm (exp, log, sin, ...) takes the SSE2 code paths instead of the FMA ones this machine picks for the
# whole run. The merge must still be the same bytes (the default build has no -march=native code).
# -q: hand the arguments over as they are (no shell re-splitting); --halt: a failed shard fails the run.
GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX,-AVX2,-FMA,-FMA4,-AVX512F parallel --will-cite --halt now,fail=1 -j "$shards" -q "$bin" "$@" --out "$work/part-{}" --shard "{}/$shards" \
  ::: $(seq "$shards") || fail "a shard failed under GNU parallel (exit $?)"
parts=()
for k in $(seq "$shards"); do parts+=("$work/part-$k"); done
check_parts_are_partial "$work/whole" "${parts[@]}"
"$bin" merge "${parts[@]}" --out "$work/merged" || fail "merge exited $?"
check_same_files "$work/whole" "$work/merged"
check_merge_refuses_missing_shard "$bin" "$work/incomplete" "$work/part-1" "$work/part-3"
echo "PASS: $* sharded $shards ways through GNU parallel"
