#!/usr/bin/env bash
# The Python interpreter tubeswarm's module is built for and its scripts and tests run with: Debian's
# /usr/bin/python3 when it has numpy (a fresh Debian machine, once tools/install-deps.sh ran), else the first
# python3 on PATH that has it. `tools/python.sh --which` prints its path; any other arguments run it with
# build/python (or $TUBESWARM_BUILD_DIR/python) first on PYTHONPATH, so that `import tubeswarm` finds the
# module built by tools/build.sh.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
choose() {
  local candidate
  for candidate in /usr/bin/python3 $(type -P -a python3 2>/dev/null); do
    if [ -x "$candidate" ] && "$candidate" -c "import numpy" 2>/dev/null; then
      echo "$candidate"
      return 0
    fi
  done
  echo "tubeswarm: no python3 with numpy found (tried /usr/bin/python3 and every python3 on PATH): " \
       "install Debian's python3-numpy (tools/install-deps.sh)" >&2
  return 1
}
interpreter="$(choose)"
if [ "${1:-}" = "--which" ]; then
  echo "$interpreter"
  exit 0
fi
export PYTHONPATH="${TUBESWARM_BUILD_DIR:-$root/build}/python${PYTHONPATH:+:$PYTHONPATH}"
exec "$interpreter" "$@"
