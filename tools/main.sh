#!/usr/bin/env bash
# The main job on a fresh machine: install what is missing, build, and render the paper's main scenario
# under both controllers: a side-by-side video, the AMD comparison plot, and each run's metrics.
set -euo pipefail
cd "$(dirname "$0")/.."
# Only what the compare needs: the executable and the modules it loads, not the tests, the benchmarks or the
# Python module, nor what they need installed (tools/test.sh builds and installs those).
tools/install-deps.sh --main
tools/build.sh --main
out=out/paper_narrow
build/tubeswarm compare scenes/paper_narrow.yaml --out "$out"
echo "tubeswarm: the paper's main scenario under both controllers is in $(pwd)/$out:"
echo "  video.mp4 (flow_adaptive above, baseline below), plots/amd_comparison.png, plots/distances.png,"
echo "  plots/density_error.png, flow_adaptive/ and baseline/ (metrics.csv, summary.json)"
