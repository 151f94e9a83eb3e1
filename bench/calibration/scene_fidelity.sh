#!/bin/bash
# Scene data against the real logs (issue 10): generates the issue's training mix (office and lobby
# train_los + train_nlos + test, corridor layout 9 test; 120 s each, seed 31), prints the per-bin
# side-by-side and range-error figures (scene_fidelity.py), trains uwbsim's MLP on the mix and scores it
# on every eWINE row.  Usage: bench/calibration/scene_fidelity.sh UWBSIM OUT_DIR [generate flags...]
set -euo pipefail
UWBSIM=$1; OUT=$2; shift 2
HERE=$(cd "$(dirname "$0")" && pwd)
DATA=${DATA:-$HERE/../../../shared/data}
mkdir -p "$OUT"
runs=()
for spec in office:default:train_los office:default:train_nlos office:default:test \
            lobby:default:train_los lobby:default:train_nlos lobby:default:test corridor:9:test; do
  IFS=: read -r scene layout traj <<<"$spec"
  f="$OUT/${scene}_${layout}_${traj}.csv"
  layout_flag=(); [ "$layout" != default ] && layout_flag=(--anchors "$layout")
  "$UWBSIM" generate --scene "$scene" "${layout_flag[@]}" --trajectory "$traj" --duration 120 --seed 31 \
    --quiet "$@" --out "$f"
  runs+=("$f")
done
/usr/bin/python3 "$HERE/scene_fidelity.py" --data "$DATA" "${runs[@]}"
data=$(IFS=,; echo "${runs[*]}")
"$UWBSIM" train --data "$data" --features rx,fp,rssd --hidden 3x100 --epochs 10 --out "$OUT/mix.uwbmodel" 2>/dev/null
"$UWBSIM" classify --model "$OUT/mix.uwbmodel" --data "$DATA/ewine_features.csv" --out "$OUT/ewine_p.csv" 2>&1 | grep -i "accuracy\|ROC\|actual"
