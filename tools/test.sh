#!/usr/bin/env bash
# The test suite on a fresh machine: install what is missing, build, run every test; then the same tests
# under AddressSanitizer and UndefinedBehaviorSanitizer; then the scene loader's fuzzer for 30 s.
set -euo pipefail
cd "$(dirname "$0")/.."
# Where the wall time goes: each phase's minutes and seconds, printed as it ends and again at the end.
phases=() start=$SECONDS last=$SECONDS
took() { printf '%d min %02d s' $(( $1 / 60 )) $(( $1 % 60 )); }
phase() {
  phases+=("$(printf '%-36s' "$1") $(took $(( SECONDS - last )))")
  echo "== $1: $(took $(( SECONDS - last )))"
  last=$SECONDS
}
# The slowest tests of a build folder, from the times CTest keeps (Testing/Temporary/CTestCostData.txt).
slowest() {
  echo "== the 8 slowest tests of $1/ [s]:"
  awk 'NF == 3 { printf "  %8.1f  %s\n", $3, $1 }' "$1/Testing/Temporary/CTestCostData.txt" 2>/dev/null | sort -rn | head -8 || true  # head may close the pipe early
}
trap 'echo "== tools/test.sh by phase:"; printf "  %s\n" "${phases[@]}"; echo "  total $(took $(( SECONDS - start )))"' EXIT
tools/install-deps.sh
phase "installing what is missing"
tools/build.sh
phase "the Release build"
ctest --test-dir build --output-on-failure -j "$(nproc)"
phase "the C++ tests (Release)"
slowest build

# The Python module's tests (tests/python/, docs/python.md) with the interpreter tools/python.sh chooses
# (Debian's /usr/bin/python3 when it has numpy) and build/python first on its path; no cache files.
echo "== the Python module's tests (pytest, $(tools/python.sh --which))"
PYTHONDONTWRITEBYTECODE=1 tools/python.sh -m pytest -q -p no:cacheprovider tests/python
phase "the Python tests (Release)"

echo "== the same tests under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/, clang)"
# clang, -O1 and no NDEBUG: clang compiles instrumented code about twice as fast as g++ (the whole tree in
# 2.6 minutes here; cli/render_test.cpp alone 14 s against 24 s), a second compiler checks the code, and the
# assertions are checked too.
if [ -f build-asan/CMakeCache.txt ] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang' build-asan/CMakeCache.txt; then
  rm -rf build-asan  # configured with another compiler by an older version of this script
fi
cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DTUBESWARM_SANITIZE=ON -DTUBESWARM_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-asan -j "$(nproc)" >/dev/null
phase "the sanitizer build"
ctest --test-dir build-asan --output-on-failure -j "$(nproc)"
phase "the C++ tests (sanitizers)"
slowest build-asan
# The Python tests on the instrumented module: the interpreter is not instrumented, so the sanitizers' shared
# runtime is preloaded into it (tests/python/conftest.py keeps it from the instrumented executables, which
# have their own); leak checking is off, since CPython keeps much of its memory to the end on purpose.
echo "== the Python module's tests under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/python)"
LD_PRELOAD="$(clang++ -print-file-name=libclang_rt.asan-x86_64.so)" ASAN_OPTIONS=detect_leaks=0 \
  TUBESWARM_BUILD_DIR="$PWD/build-asan" PYTHONDONTWRITEBYTECODE=1 tools/python.sh -m pytest -q -p no:cacheprovider tests/python
phase "the Python tests (sanitizers)"

echo "== the fuzzers, 30 s each (build-fuzz/)"
tools/fuzz.sh 30
phase "the fuzzers"
