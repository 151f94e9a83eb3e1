#!/usr/bin/env bash
# The main job: installs what is missing, builds, and simulates the corridor with 9 anchors, printing a
# summary of the labelled measurements written to out/corridor_9.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
mkdir -p out
build/apps/uwbsim generate --scene corridor --anchors 9 --trajectory test --seed 1 --out out/corridor_9.csv
