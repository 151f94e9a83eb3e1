#!/usr/bin/env bash
# Cross-site transfer of the NLOS classifier (issue 10, item 6): train on one scene's LOS and NLOS
# recordings, classify every other scene's `test` run, for the paper's features and the range-compensated
# ones, each trained unweighted and with `--balance classes`. Prints a Markdown table: accuracy, LOS recall,
# ROC AUC and the majority-class share per test run.
# Usage: bench/transfer/run.sh [BUILD_DIR] [OUT_DIR]     (defaults: build, /tmp/uwbsim_transfer)
set -euo pipefail
cd "$(dirname "$0")/../.."
B="${1:-build}/apps/uwbsim"
O="${2:-/tmp/uwbsim_transfer}"
mkdir -p "$O"
TRAIN_S=${TRAIN_S:-300}
PAPER=rx,fp,rssd,std
COMPENSATED=fp_rel,rx_rel,rssd,std_dt

for scene in office lobby apartment; do
  for t in train_los train_nlos; do
    "$B" generate --scene "$scene" --trajectory "$t" --duration "$TRAIN_S" --seed 1 --quiet --out "$O/${scene}_$t.csv"
  done
done
tests=("office default" "lobby default" "corridor 5" "corridor 8" "corridor 9" "apartment default")
for tl in "${tests[@]}"; do
  read -r scene layout <<< "$tl"
  "$B" generate --scene "$scene" --anchors "$layout" --trajectory test --seed 2 --quiet --out "$O/test_${scene}_$layout.csv"
done

echo "| train | features | balance | test | accuracy | LOS recall | ROC AUC | majority class |"
echo "|---|---|---|---|---|---|---|---|"
for scene in office lobby apartment; do
  for set in paper compensated; do
   for balance in none classes; do
    features=$PAPER
    [[ $set == compensated ]] && features=$COMPENSATED
    model="$O/${scene}_${set}_$balance.uwbmodel"
    "$B" train --data "$O/${scene}_train_los.csv,$O/${scene}_train_nlos.csv" --features "$features" --hidden 3x100 \
      --epochs 10 --balance "$balance" --out "$model" > /dev/null 2>&1
    for tl in "${tests[@]}"; do
      read -r tscene layout <<< "$tl"
      data="$O/test_${tscene}_$layout.csv"
      out=$("$B" classify --model "$model" --data "$data" --out "$O/p.csv" 2>/dev/null)
      acc=$(awk '/accuracy/ {print $2}' <<< "$out")
      recall=$(awk '/recall/ {print $2}' <<< "$out")
      auc=$(awk '/ROC AUC/ {print $3}' <<< "$out")
      # Share of the more frequent label (column 8 of the measurement CSV is los).
      major=$(awk -F, 'NR > 1 {n++; los += $8} END {p = los / n; printf "%.3f", (p > 0.5 ? p : 1 - p)}' "$data")
      echo "| $scene | $set ($features) | $balance | $tscene $layout | $acc | $recall | $auc | $major |"
    done
   done
  done
done
