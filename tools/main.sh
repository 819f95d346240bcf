#!/usr/bin/env bash
# The main job on a fresh machine: install what is missing, build, run the paper's main scenario.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh
out=out/paper_narrow
build/tubeswarm run scenes/paper_narrow.yaml --out "$out/flow_adaptive" --controller flow_adaptive
build/tubeswarm run scenes/paper_narrow.yaml --out "$out/baseline" --controller baseline
echo "tubeswarm: outputs are in $(pwd)/$out (flow_adaptive/ and baseline/: metrics.csv, summary.json)"
