#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the paper's experiment (quick profile) end to
# end: office training data, the five models of Tables II-V and the lobby model of Tables VI-VII, the
# lobby, office and corridor test runs, every method. Prints each table's headline and where the report is.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
build/apps/uwbsim experiment --out results/experiment
echo "report: results/experiment/report.md (tables beside the paper's, plots); machine-readable: results/experiment/summary.json"
