#!/usr/bin/env bash
# The test suite on a fresh machine: install what is missing, build, run every test; then the same tests
# under AddressSanitizer and UndefinedBehaviorSanitizer; then the two fuzzers for 30 s each, side by side.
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
background_jobs=()
finish() {
  for job in "${background_jobs[@]}"; do kill -- "-$job" 2>/dev/null || true; done  # a build left running
  echo "== tools/test.sh by phase:"
  printf "  %s\n" "${phases[@]}"
  echo "  total $(took $(( SECONDS - start )))"
}
trap finish EXIT
tools/install-deps.sh
phase "installing what is missing"

# The sanitizer build runs beside the Release build and its tests, and the fuzzer build beside the sanitizer
# tests, at the lowest priority (nice 19): they take only the CPU time the foreground leaves idle (the Release
# tests keep about 1.3 of the 2 cores busy), so no timed test is slowed, and each suite waits for its build
# only when its turn comes. Their output goes to a log in their folder, printed if they fail.
# The sanitizer build: clang, -O2 and no NDEBUG: clang compiles instrumented code about twice as fast as
# g++ (cli/render_test.cpp alone 14 s against 24 s), a second compiler checks the code, and the assertions are
# checked too; -O2 costs 3 % more compiler time than -O1 and runs the instrumented executable 1.45 times as
# fast on the inflow scene (docs/performance.md, "Set-up time"); CMakeLists.txt inlines Eigen's expressions
# by force in it (three times as fast again) and keeps the debug information to line tables.
if [ -f build-asan/CMakeCache.txt ] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang' build-asan/CMakeCache.txt; then
  rm -rf build-asan  # configured with another compiler by an older version of this script
fi
background() {  # background LOG COMMAND...: COMMAND at nice 19, its output in LOG; its pid in background_jobs
  local log=$1
  shift
  mkdir -p "$(dirname "$log")"
  # A session of its own, so that the exit trap can stop it and its children; the session is also a
  # scheduling group of its own (the kernel's autogroups), whose nice is set too, or nice would be moot.
  # Without autogroups (no /proc/self/autogroup) nice alone is enough. The kernel takes one such write in
  # 100 ms from a user without CAP_SYS_ADMIN, so a refused one is tried again; one refused thrice is said on
  # this script's standard error (fd 3). setsid does not fork here (no job control): $! is the session.
  setsid -w bash -c 'if [ -e /proc/self/autogroup ]; then
      niced=0
      for try in 1 2 3; do echo 19 2>/dev/null >/proc/self/autogroup && { niced=1; break; }; sleep 0.11; done
      [ "$niced" = 1 ] || echo "tools/test.sh: cannot nice a background build'"'"'s scheduling group" \
        "(/proc/self/autogroup); it takes a full share of the CPU" >&3
    fi
    exec nice -n 19 "$@" 3>&-' background "$@" 3>&2 >"$log" 2>&1 &
  background_jobs+=($!)
}
await_build() {  # await_build PID LOG WHAT: waits for a background job; its log's end if it failed
  local status=0
  wait "$1" || status=$?
  local left=()
  for job in "${background_jobs[@]}"; do [ "$job" = "$1" ] || left+=("$job"); done
  background_jobs=("${left[@]}")
  if [ "$status" -ne 0 ]; then
    echo "tools/test.sh: $3 failed (exit status $status); the end of $2:" >&2
    tail -n 40 "$2" >&2
    exit 1
  fi
}
asan_log=build-asan/build.log fuzz_log=build-fuzz/build.log
background "$asan_log" bash -c 'cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O2 -g1" -DTUBESWARM_SANITIZE=ON -DTUBESWARM_BUILD_BENCHMARKS=OFF &&
  cmake --build build-asan -j "$(nproc)"'
asan_build=${background_jobs[0]}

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
await_build "$asan_build" "$asan_log" "the sanitizer build"
phase "the rest of the sanitizer build"
# The fuzzer build only now, so that it took no idle time from the sanitizer build: it takes what the
# sanitizer tests leave.
background "$fuzz_log" tools/fuzz.sh --build
fuzz_build=${background_jobs[-1]}
# CTest starts the tests it knows to be longest first; in a fresh clone the sanitizer tree knows none, and the
# longest (the inflow scenes, the Slurm sweeps) would start last, behind a core left idle. The Release tests'
# times, just measured, rank them the same way (the same tests, each about as much slower). Their run counts
# are set to 0: CTest averages a test's new time with its old ones weighted by that count, and the sanitizer
# tree's times (the slowest list below) are to be its own.
asan_costs=build-asan/Testing/Temporary/CTestCostData.txt
if [ ! -s "$asan_costs" ] && [ -s build/Testing/Temporary/CTestCostData.txt ]; then
  mkdir -p "$(dirname "$asan_costs")"
  awk 'NF == 3 { $2 = 0 } { print }' build/Testing/Temporary/CTestCostData.txt >"$asan_costs"
fi
ctest --test-dir build-asan --output-on-failure -j "$(nproc)"
phase "the C++ tests (sanitizers)"
slowest build-asan
# The Python tests on the instrumented module: the interpreter is not instrumented, so the sanitizers' shared
# runtime is preloaded into it (tests/python/conftest.py keeps it from the instrumented executables, which
# have their own); leak checking is off, since CPython keeps much of its memory to the end on purpose. They
# keep one core busy, and the fuzzer build finishes on the other. (The fuzzers beside them instead, one after
# the other, left the fuzzer build to finish alone first, on 2026-12-25.)
echo "== the Python module's tests under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/python)"
LD_PRELOAD="$(clang++ -print-file-name=libclang_rt.asan-x86_64.so)" ASAN_OPTIONS=detect_leaks=0 \
  TUBESWARM_BUILD_DIR="$PWD/build-asan" PYTHONDONTWRITEBYTECODE=1 tools/python.sh -m pytest -q -p no:cacheprovider tests/python
phase "the Python tests (sanitizers)"

echo "== the fuzzers, 30 s each, side by side (build-fuzz/)"
await_build "$fuzz_build" "$fuzz_log" "the fuzzer build"
phase "the rest of the fuzzer build"
tools/fuzz.sh 30
phase "the fuzzers"
