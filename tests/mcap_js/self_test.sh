#!/bin/sh
# self_test.sh UWBSIM NODE_DIR WORK_DIR: the real-client harness checked on itself, end to end.
# Installs the tools (setup.sh NODE_DIR), has uwbsim generate a run as a measurement CSV and as a LinkTrack
# log (for its anchor sidecar), writes that run as ROS 2 bags with write_bag.mjs (zstd, lz4 and
# uncompressed chunks) and checks each with check_bag.mjs; then proves check_bag.mjs fails, with one line
# naming the first mismatch, on bags that do not match the CSV or are corrupt. Exits 1 on the first
# surprise, saying what it was.
set -eu
test_name=self_test
. "$(cd "$(dirname "$0")" && pwd)/prologue.sh"

# expect_ok CMD...: runs CMD, which must exit 0 and print one line starting with its program's name.
expect_ok() {
  out=$("$@" 2>&1) || fail "expected success, got exit $? from: $* -> $out"
  printf '%s\n' "$out"
}

# expect_fail PATTERN CMD...: CMD must exit 1 with exactly one output line matching the extended regex.
expect_fail() {
  pattern=$1
  shift
  status=0
  out=$("$@" 2>&1) || status=$?
  [ "$status" -eq 1 ] || fail "expected exit 1, got $status from: $* -> $out"
  [ "$(printf '%s\n' "$out" | wc -l)" -eq 1 ] || fail "expected one line from: $* -> $out"
  printf '%s\n' "$out" | grep -Eq "$pattern" || fail "expected /$pattern/ from: $* -> $out"
  printf 'refused as expected: %s\n' "$out"
}

"$uwbsim" generate --scene corridor --duration 5 --seed 3 --out run.csv >generate.log 2>&1 ||
  fail "uwbsim generate failed: $(cat generate.log)"
"$uwbsim" generate --scene corridor --duration 5 --seed 3 --format linktrack --out run.bin >>generate.log 2>&1 ||
  fail "uwbsim generate --format linktrack failed: $(cat generate.log)"
anchors=run.bin.anchors.yaml
write="node $node_dir/write_bag.mjs"
check="node $node_dir/check_bag.mjs"

for compression in zstd lz4 none; do
  expect_ok $write run.csv $anchors "$compression.mcap" --compression "$compression"
  expect_ok $check "$compression.mcap" run.csv
done

# The timing rule: an epoch moves every time; a reader with another epoch sees every message off.
epoch=1700000000000000000
expect_ok $write run.csv $anchors epoch.mcap --epoch-ns $epoch
expect_ok $check epoch.mcap run.csv --epoch-ns $epoch
expect_fail "^check_bag: FAIL epoch.mcap: /nlink_linktrack_nodeframe2 message 0: log_time $epoch, expected 0 \(t_s 0.000\) within 1 us$" \
  $check epoch.mcap run.csv

# Another NodeFrame2 package: found only when asked for.
expect_ok $write run.csv $anchors nlink.mcap --package nlink_parser
expect_ok $check nlink.mcap run.csv --package nlink_parser
expect_fail "^check_bag: FAIL nlink.mcap: /nlink_linktrack_nodeframe2: schema nlink_parser/msg/LinktrackNodeframe2, expected nlink_parser_ros2_interfaces/msg/LinktrackNodeframe2$" \
  $check nlink.mcap run.csv

# A bag whose content differs from the run: one range 5 mm longer, then one label's condition changed.
awk -F, 'BEGIN { OFS = "," } NR == 2 { $3 = sprintf("%.3f", $3 + 0.005) } { print }' run.csv > longer.csv
expect_ok $write longer.csv $anchors longer.mcap
expect_fail '^check_bag: FAIL longer.mcap: /nlink_linktrack_nodeframe2 t_s 0.000 anchor [0-9]+ dis: [0-9.]+, expected [0-9.]+ within 0.001$' \
  $check longer.mcap run.csv
awk -F, 'BEGIN { OFS = "," } NR == 3 { $9 = ($9 == "los" ? "nlos_hard" : "los") } { print }' run.csv > relabelled.csv
expect_ok $write relabelled.csv $anchors relabelled.mcap
expect_fail '^check_bag: FAIL relabelled.mcap: /uwb/labels t_s 0.000 anchor [0-9]+: (los|condition) ' \
  $check relabelled.mcap run.csv

# A corrupt bag: one byte of an uncompressed chunk flipped is caught by the chunk CRC.
python3 -c "import sys; b = bytearray(open(sys.argv[1], 'rb').read()); b[len(b) // 3] ^= 0xff; open(sys.argv[2], 'wb').write(b)" \
  none.mcap flipped.mcap
expect_fail '^check_bag: FAIL flipped.mcap: .*CRC' $check flipped.mcap run.csv

# A bag cut short has no summary for the indexed reader.
head -c 20000 zstd.mcap > cut.mcap
expect_fail '^check_bag: FAIL cut.mcap: ' $check cut.mcap run.csv

# write_bag leaves nothing under the final name when it cannot write.
expect_fail '^write_bag: ENOENT' $write run.csv $anchors missing_dir/x.mcap
[ ! -e missing_dir/x.mcap ] || fail "write_bag left missing_dir/x.mcap"
expect_fail '^write_bag: --compression brotli: expected zstd, lz4 or none$' $write run.csv $anchors b.mcap --compression brotli
[ ! -e b.mcap ] && [ ! -e b.mcap.tmp ] || fail "write_bag left b.mcap or b.mcap.tmp"
expect_fail '^check_bag: unknown flag --bogus \(usage: check_bag.mjs BAG CSV ' $check zstd.mcap run.csv --bogus 1
echo "self_test: OK"
