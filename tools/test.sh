#!/usr/bin/env bash
# The test suite on a fresh machine: install what is missing, build, run every test; then the same tests
# under AddressSanitizer and UndefinedBehaviorSanitizer; then the scene loader's fuzzer for 30 s.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"

echo "== the same tests under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/)"
# -O1 and no NDEBUG: quicker to build than -O2, and the assertions are checked too.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DTUBESWARM_SANITIZE=ON \
  -DTUBESWARM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j "$(nproc)" >/dev/null
ctest --test-dir build-asan --output-on-failure -j "$(nproc)"

echo "== the scene loader's fuzzer, 30 s (build-fuzz/)"
tools/fuzz.sh 30
