#!/usr/bin/env bash
# Whole-process times of the commands a sweep starts thousands of: `--help` (start-up alone), `validate`
# and `run` of the paper's scenario (30 s, 3000 steps, no rendering). 20 counted runs each after a warm-up,
# median, minimum and maximum. Given several executables (an older build, say), their runs alternate, so
# that the machine's drift falls on all of them alike.
# Usage: tools/startup.sh [EXECUTABLE ...]   (default build/tubeswarm)
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -gt 0 ] || set -- build/tubeswarm
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 - "$work" "$@" <<'PY'
import shutil, statistics, subprocess, sys, time
work, exes = sys.argv[1], sys.argv[2:]
commands = [
    ("--help", ["--help"]),
    ("validate scenes/paper_narrow.yaml", ["validate", "scenes/paper_narrow.yaml"]),
    ("run scenes/paper_narrow.yaml -q", ["run", "scenes/paper_narrow.yaml", "--out", work + "/run", "-q"]),
]
print("| command | executable | median [ms] | min [ms] | max [ms] |\n|---|---|---|---|---|")
for name, args in commands:
    times = {exe: [] for exe in exes}
    for k in range(21):  # the first round warms the page cache and is not counted
        for exe in exes:
            shutil.rmtree(work + "/run", ignore_errors=True)
            start = time.perf_counter()
            subprocess.run([exe] + args, check=True, stdout=subprocess.DEVNULL)
            if k > 0:
                times[exe].append(time.perf_counter() - start)
    for exe in exes:
        t = times[exe]
        print(f"| tubeswarm {name} | {exe} | {1e3 * statistics.median(t):.1f} | {1e3 * min(t):.1f} | {1e3 * max(t):.1f} |")
PY
