#!/bin/sh
# uwbsim_bags_test.sh UWBSIM NODE_DIR WORK_DIR: uwbsim's own bags through the official clients, both ways.
# 1. `uwbsim generate --format mcap` (zstd, lz4 and uncompressed chunks; an epoch; another NodeFrame2
#    package and topic) is read by check_bag.mjs (@mcap/core's indexed reader, @foxglove/rosmsg,
#    rosmsg2-serialization) and every message checked against the CSV of the same seed.
# 2. A bag written by write_bag.mjs (@mcap/core's writer) from that CSV is localized by `uwbsim localize`
#    to byte-identical results as the CSV itself; uwbsim's bag is classified to the same P(LOS) as the
#    LinkTrack stream of the same seed.
# 3. `frames --in BAG --out CSV` gives the CSV's rows back; a bag without anchors is refused by localize
#    naming --anchors, and takes them from --anchors.
# Exits 1 on the first surprise, saying what it was.
set -eu
test_name=uwbsim_bags_test
. "$(cd "$(dirname "$0")" && pwd)/prologue.sh"
run() {
  "$@" > run.log 2>&1 || fail "expected success, got exit $? from: $* -> $(cat run.log)"
}
check="node $node_dir/check_bag.mjs"
write="node $node_dir/write_bag.mjs"
gen="$uwbsim generate --scene corridor --anchors 9 --duration 8 --seed 5 --quiet"

run $gen --out run.csv
run $gen --format linktrack --out run.bin
for compression in zstd lz4 none; do
  run $gen --format mcap --mcap-compression $compression --out "$compression.mcap"
  run $check "$compression.mcap" run.csv
  grep -q ", [0-9]* /tf map -> base_link -> uwb_tag;" run.log || fail "$compression.mcap: no /tf robot frames: $(cat run.log)"
  cat run.log
done
epoch=1765800000123456789
run $gen --format mcap --epoch-ns $epoch --ros-msg-package nlink_parser --out epoch.mcap
run $check epoch.mcap run.csv --epoch-ns $epoch --package nlink_parser
cat run.log
# The checker can fail on our bags: the wrong epoch is caught.
if $check epoch.mcap run.csv --package nlink_parser > wrong.log 2>&1; then
  fail "check_bag accepted epoch.mcap without its epoch: $(cat wrong.log)"
fi

# The same seed, the same fixes, whatever carried the ranges.
run "$uwbsim" localize --data run.csv --tag-z 0.8 --out from_csv.csv --quiet
run $write run.csv run.bin.anchors.yaml theirs.mcap --compression zstd
run "$uwbsim" localize --data theirs.mcap --tag-z 0.8 --out from_theirs.csv --quiet
cmp from_csv.csv from_theirs.csv > /dev/null || fail "localize of write_bag.mjs's bag differs from the CSV's"
run "$uwbsim" localize --data zstd.mcap --tag-z 0.8 --out from_ours.csv --quiet
cmp from_csv.csv from_ours.csv > /dev/null || fail "localize of uwbsim's bag differs from the CSV's"
echo "uwbsim_bags_test: localize of both bags = localize of the CSV, byte for byte"

# classify: the same P(LOS) from the bag as from the LinkTrack stream of the same seed (neither carries
# range_std_m, so both compute it from the same 1 mm ranges; the CSV's own column is rounded to 0.1 mm).
run "$uwbsim" train --data run.csv --hidden 8 --epochs 3 --out m.uwbmodel
run "$uwbsim" classify --model m.uwbmodel --data run.bin --out p_csv.csv
run "$uwbsim" classify --model m.uwbmodel --data zstd.mcap --out p_bag.csv
p_los_column() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "p_los") c = i; next } { print $c }' "$1"
}
p_los_column p_csv.csv > p_csv.txt
p_los_column p_bag.csv > p_bag.txt
[ -s p_csv.txt ] || fail "classify wrote no p_los column"
cmp p_csv.txt p_bag.txt > /dev/null || fail "classify of the bag gives other P(LOS) than of the LinkTrack stream"
echo "uwbsim_bags_test: classify of the bag = classify of the LinkTrack stream ($(wc -l < p_csv.txt) rows)"

# frames turns a bag back into the CSV's rows (with the truth).
run "$uwbsim" frames --in theirs.mcap --out frames.csv
rows_csv=$(($(wc -l < run.csv) - 1))
rows_bag=$(($(wc -l < frames.csv) - 1))
[ "$rows_csv" -eq "$rows_bag" ] || fail "frames: $rows_bag rows from the bag, $rows_csv in the CSV"
grep -q "with ground truth" run.log || fail "frames: no ground truth read from the bag: $(cat run.log)"

# A robot's bag carries no anchors: localize says where they go, and takes them from --anchors.
run $write run.csv run.bin.anchors.yaml bare.mcap --topics driver
status=0
"$uwbsim" localize --data bare.mcap --tag-z 0.8 --out bare.csv > bare.log 2>&1 || status=$?
[ "$status" -eq 2 ] || fail "localize of a bag without anchors: exit $status, expected 2: $(cat bare.log)"
grep -q "give them with --anchors" bare.log || fail "localize of a bag without anchors: $(cat bare.log)"
[ ! -e bare.csv ] || fail "localize left bare.csv after refusing"
run "$uwbsim" localize --data bare.mcap --anchors run.bin.anchors.yaml --tag-z 0.8 --out bare.csv --quiet
# Without truth there is no error_m: the fixes (every column before it) are the CSV's.
cut -d, -f1-7 from_csv.csv > fixes_csv.txt
cut -d, -f1-7 bare.csv > fixes_bare.txt
cmp fixes_csv.txt fixes_bare.txt > /dev/null || fail "localize with --anchors: other fixes than the CSV's"
[ -z "$(tail -n +2 bare.csv | cut -d, -f8 | sort -u)" ] || fail "localize of a bag without truth printed an error_m"
echo "uwbsim_bags_test: OK"
