#!/usr/bin/env bash
# Fidelity bench (issue 10, item 5): does synthetic training data transfer to a real site?
# Builds the recommended dataset (scenes/recipes/training.yaml: no real rows, no real distances), trains
# uwbsim's own MLP on it (3x100, 10 epochs) and scores it on every eWINE row, three ways: the paper's power
# features (rx, fp, rssd) unweighted, the same with `--balance classes`, and the range-compensated ones
# (fp_rel, rx_rel, rssd) with `--balance classes` (the recommended training). The same for variants of the
# recipe: with --randomize, and with each physics change switched off (the ablation). A reference row
# trains on the channel model alone sampled at eWINE's own distances and classes (channel_dump): the most
# a scene mix could give with this channel model.
# Then the per-bin side-by-side table and the Hanyang LOS error span (bench/calibration/scene_fidelity.py)
# and the Spearman signs of paper Fig. 3 on the generated data (`uwbsim features`).
# Usage: bench/fidelity/run.sh [BUILD_DIR] [OUT_DIR]        (defaults: build, /tmp/uwbsim_fidelity)
set -euo pipefail
cd "$(dirname "$0")/../.."
B="$PWD/${1:-build}/apps/uwbsim"
O="${2:-/tmp/uwbsim_fidelity}"
DATA="${UWB_SHARED_DATA_DIR:-$PWD/../shared/data}"
RECIPE=scenes/recipes/training.yaml
mkdir -p "$O"

# variant name | randomize | set overrides (YAML flow map, empty for none)
variants=(
  "recommended|false|"
  "recommended + randomize|true|"
  "no material loss spread|false|{material_loss_cv: 0}"
  "no LOS error model (bias, slow drift, gross errors)|false|{anchor_bias_sd_m: 0, slow_sigma_m: 0, gross_error_rate_hz: 0}"
  "no diffraction|false|{diffraction: 0}"
)

# Trains a model on $1 (data) with features $2 and balance $3 into $4, classifies eWINE: "accuracy auc".
score() {
  "$B" train --data "$1" --features "$2" --balance "$3" --hidden 3x100 --epochs 10 --out "$4" > "$4.train.log" 2>&1
  local out
  out=$("$B" classify --model "$4" --data "$DATA/ewine_features.csv" --out "$O/ewine_p.csv" 2>/dev/null)
  echo "$(awk '/accuracy/ {print $2}' <<< "$out") $(awk '/ROC AUC/ {print $3}' <<< "$out")"
}

# The three trainings of a row on data $1, models $2.*.uwbmodel: "acc (auc) | acc (auc) | acc (auc)".
three_ways() {
  local a1 u1 a2 u2 a3 u3
  read -r a1 u1 <<< "$(score "$1" rx,fp,rssd none "$2.uwbmodel")"
  read -r a2 u2 <<< "$(score "$1" rx,fp,rssd classes "$2.balanced.uwbmodel")"
  read -r a3 u3 <<< "$(score "$1" fp_rel,rx_rel,rssd classes "$2.compensated.uwbmodel")"
  echo "$a1 ($u1) | $a2 ($u2) | $a3 ($u3)"
}

echo "Accuracy (ROC AUC) on all 37,573 eWINE rows:"
echo
echo "| training data | rows | rx,fp,rssd | rx,fp,rssd, --balance classes | fp_rel,rx_rel,rssd, --balance classes |"
echo "|---|---|---|---|---|"
for v in "${variants[@]}"; do
  IFS='|' read -r name randomize sets <<< "$v"
  slug=$(echo "$name" | tr -c 'a-z0-9' '_')
  recipe="$O/$slug.yaml"
  # The recommended recipe with the variant's defaults: randomize replaced, set overrides added.
  sed -e "s/^  randomize: .*/  randomize: $randomize/" "$RECIPE" > "$recipe"
  if [[ -n "$sets" ]]; then sed -i "s/^defaults:/defaults:\n  set: $sets/" "$recipe"; fi
  # Recipe paths are relative to the recipe's folder: the built-in scenes are names, so none apply here.
  rm -rf "$O/$slug"
  if ! "$B" dataset --recipe "$recipe" --out "$O/$slug" > "$O/$slug.log" 2>&1; then
    echo "| $name | (refused: $(tail -1 "$O/$slug.log")) | | | |"
    continue
  fi
  cells=$(three_ways "$O/$slug" "$O/$slug")
  rows=$(grep -o "data: [0-9]* rows" "$O/$slug.uwbmodel.train.log" | grep -o "[0-9]*" | head -1)
  echo "| $name | $rows | $cells |"
done
DUMP="$(dirname "$B")/../bench/calibration/channel_dump"
if [[ -x "$DUMP" ]]; then
  "$DUMP" --ewine "$DATA/ewine_features.csv" --out "$O/channel_at_ewine.csv" --reps 2 --seed 1 > /dev/null 2>&1
  cells=$(three_ways "$O/channel_at_ewine.csv" "$O/channel")
  echo "| reference: the channel model alone at eWINE's distances and classes | $(($(wc -l < "$O/channel_at_ewine.csv") - 1)) | $cells |"
else
  echo "| reference: the channel model alone at eWINE's distances (build the channel_dump target) | | | | |"
fi

echo
echo "Per range bin, the recommended dataset against eWINE and Hanyang:"
/usr/bin/python3 bench/calibration/scene_fidelity.py --data "$DATA" "$O"/recommended_/*.csv

echo
echo "Spearman signs of paper Fig. 3 on one generated run (office test; the paper: rx -, fp -, rssd +, std +):"
first=$(ls "$O"/recommended_/*office*test*.csv | head -1)
"$B" features --data "$first" --features rx,fp,rssd,std
