#!/usr/bin/env bash
# A longer fuzzing campaign: every libFuzzer target of tests/fuzz for SECONDS each (default 60), printing
# the executions and the coverage (cov: edges, ft: features) each reached. Results: bench/README.md.
#   nice -n 19 bench/fuzz/run.sh 600
set -euo pipefail
seconds=${1:-60}
exec "$(dirname "$0")/../../tests/fuzz/run.sh" -max_total_time="$seconds"
