# Shared by parallel_shards_test.sh and slurm_shards_test.sh (sourced, not run). Each test runs one uwbsim
# command whole and as N shards, merges the shards, and checks the merge against the whole run with the
# functions below. They print what failed and exit 1; exit 77 is ctest's skip (SKIP_RETURN_CODE).

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# CI=true turns "cannot run here" into a failure with the reason; elsewhere it is a visible skip.
cannot_run() {
  if [[ "${CI:-}" == true ]]; then
    fail "$* (CI=true: not skipped)"
  fi
  echo "SKIP: $*" >&2
  exit 77
}

# Files under a folder, as relative paths, sorted; temporaries (dot files) included on purpose, since a
# finished run must leave none.
list_files() {
  (cd "$1" && find . -type f | LC_ALL=C sort)
}

# The merged folder holds exactly the whole run's files, byte for byte.
check_same_files() {  # check_same_files WHOLE MERGED
  local whole="$1" merged="$2" n
  n=$(list_files "$whole" | wc -l)
  ((n > 0)) || fail "the unsharded run wrote no file in $whole"
  if ! diff <(list_files "$whole") <(list_files "$merged") >&2; then
    fail "$merged does not hold the same files as $whole (diff above: < whole, > merged)"
  fi
  # UWB_SHARD_TIMED="FILE:HEADING ..." names files that end in a section of wall times (a report's
  # "## Cost"): they are compared up to that heading's line, and must both have it.
  local f timed spec
  while IFS= read -r f; do
    timed=""
    for spec in ${UWB_SHARD_TIMED:-}; do
      [[ "./${spec%%:*}" == "$f" ]] && timed="${spec#*:}"
    done
    if [[ -n "$timed" ]]; then
      timed="${timed//_/ }"
      grep -qx -- "$timed" "$whole/$f" && grep -qx -- "$timed" "$merged/$f" || fail "$f lacks its '$timed' section"
      cmp <(awk -v h="$timed" '$0 == h { exit } { print }' "$whole/$f") \
          <(awk -v h="$timed" '$0 == h { exit } { print }' "$merged/$f") >&2 ||
        fail "$f differs between the unsharded run and the merge (before its '$timed' section)"
    else
      cmp "$whole/$f" "$merged/$f" >&2 || fail "$f differs between the unsharded run and the merge"
    fi
  done < <(list_files "$whole")
  echo "ok: the merge of the shards equals the unsharded run, $n files byte for byte"
}

# Every shard wrote something, and none wrote the whole result (so the shards really were split).
check_parts_are_partial() {  # check_parts_are_partial WHOLE PART...
  local whole="$1" part
  shift
  for part in "$@"; do
    [[ -d "$part" && -n "$(list_files "$part")" ]] || fail "shard folder $part is missing or empty"
    if diff -rq "$whole" "$part" >/dev/null 2>&1; then
      fail "shard folder $part already equals the unsharded run: the command ignored --shard"
    fi
  done
  echo "ok: $# shard folders, each a part of the result"
}

# merge refuses an incomplete set of shards (so a merge that accepted anything would fail here).
check_merge_refuses_missing_shard() {  # check_merge_refuses_missing_shard UWBSIM OUT PART...(one left out)
  local bin="$1" out="$2" status=0
  shift 2
  "$bin" merge "$@" --out "$out" >"$out.log" 2>&1 || status=$?
  [[ $status == 2 ]] || fail "merge of an incomplete set of shards ($*) exited $status, expected 2: $(cat "$out.log")"
  echo "ok: merge of an incomplete set of shards refused: $(head -n 1 "$out.log")"
}
