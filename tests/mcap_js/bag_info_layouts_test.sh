#!/bin/sh
# bag_info_layouts_test.sh UWBSIM NODE_DIR WORK_DIR: the CTest `mcap_js_bag_info_layouts`. `uwbsim bag-info`
# on every distinct byte layout that @mcap/core's McapWriter writes (write_layouts.mjs: 512 option sets)
# must print the 6 messages and their exact nanosecond times, both Metadata records (between chunks, with
# or without a metadata index) and the attachment; on a bag cut before its first message it must exit 2
# with one line. Exits 1 on the first surprise, naming the layout's options.
set -eu
test_name=bag_info_layouts
. "$(cd "$(dirname "$0")" && pwd)/prologue.sh"

out=$(node "$node_dir/write_layouts.mjs" . 2>&1) || fail "write_layouts.mjs failed: $out"
printf '%s\n' "$out"
count=0
for bag in layout-*.mcap; do
  options=$(cat "${bag%.mcap}.options")
  info=$("$uwbsim" bag-info "$bag" 2>&1) || fail "$bag ($options): exit $?: $info"
  for expected in \
    "messages:  6" \
    "duration:  5.000000005 s" \
    "start:     1700000000.123456789 s" \
    "end:       1700000005.123456794 s" \
    "  /chatter                       std_msgs/msg/String" \
    "6 msgs  1700000000.123456789 .. 1700000005.123456794 s  (cdr)" \
    "metadata first:" \
    "  scene                  office" \
    "metadata second:" \
    "  epoch_ns               1700000000123456789" \
    "attachment calib.yaml: application/yaml, 13 bytes, log time 1700000002.500000007 s, created 1699999999.999999999 s"; do
    printf '%s\n' "$info" | grep -qF -- "$expected" || fail "$bag ($options): no line with '$expected' in: $info"
  done
  [ "$(printf '%s\n' "$info" | grep -c '^metadata ')" -eq 2 ] || fail "$bag ($options): metadata listed twice: $info"
  [ "$(printf '%s\n' "$info" | grep -c '^attachment ')" -eq 1 ] || fail "$bag ($options): attachments: $info"
  count=$((count + 1))
done

# A bag cut after its schema and channel, before any message: an error, not "messages: 0".
status=0
err=$("$uwbsim" bag-info cut.mcap 2>&1) || status=$?
[ "$status" -eq 2 ] || fail "cut.mcap: expected exit 2, got $status: $err"
[ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || fail "cut.mcap: expected one line: $err"
printf '%s\n' "$err" | grep -q '^uwbsim: error: cut.mcap: no intact MCAP message (.*the file ends before its first message' ||
  fail "cut.mcap: unexpected message: $err"
echo "bag_info_layouts: OK: $count layouts listed exactly; the cut bag refused: $err"
