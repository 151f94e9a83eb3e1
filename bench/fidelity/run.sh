#!/usr/bin/env bash
# Fidelity bench (issue 10, item 5): does synthetic training data transfer to a real site?
# Builds the recommended dataset (scenes/recipes/training.yaml: no real rows, no real distances), trains
# uwbsim's own MLP on it (rx, fp, rssd; 3x100, 10 epochs) and scores it on every eWINE row. The same for
# variants of the recipe: with --randomize, and with each physics change switched off (the ablation).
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

echo "| training data | rows | accuracy on all eWINE rows | ROC AUC |"
echo "|---|---|---|---|"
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
    echo "| $name | (refused: $(tail -1 "$O/$slug.log")) | | |"
    continue
  fi
  "$B" train --data "$O/$slug" --features rx,fp,rssd --hidden 3x100 --epochs 10 --out "$O/$slug.uwbmodel" \
    > "$O/$slug.train.log" 2>&1
  rows=$(grep -o "data: [0-9]* rows" "$O/$slug.train.log" | grep -o "[0-9]*" | head -1)
  out=$("$B" classify --model "$O/$slug.uwbmodel" --data "$DATA/ewine_features.csv" --out "$O/ewine_p.csv" 2>/dev/null)
  echo "| $name | $rows | $(awk '/accuracy/ {print $2}' <<< "$out") | $(awk '/ROC AUC/ {print $3}' <<< "$out") |"
done

echo
echo "Per range bin, the recommended dataset against eWINE and Hanyang:"
/usr/bin/python3 bench/calibration/scene_fidelity.py --data "$DATA" "$O"/recommended_/*.csv

echo
echo "Spearman signs of paper Fig. 3 on one generated run (office test; the paper: rx -, fp -, rssd +, std +):"
first=$(ls "$O"/recommended_/*office*test*.csv | head -1)
"$B" features --data "$first" --features rx,fp,rssd,std
