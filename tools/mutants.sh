#!/usr/bin/env bash
# Mutation check of the test suite: applies each small source mutation of tools/mutants.tsv, one at a time,
# to a scratch copy of the checkout, rebuilds it incrementally, and runs the tests: first those the list names
# as the mutant's guard (its sixth column, a ctest -R pattern), then, if they all pass, the whole suite
# (stopping at the first failure). It prints whether the mutant was killed (some test failed) or survived
# (every test of the suite passed): a survivor has always run the whole suite.
# A mutation whose text is not found once, exactly, in its file is reported as "stale" (the source moved on).
# Not part of CI: about half a minute per mutant on 2 cores, the scratch build from nothing ten minutes more.
# docs/testing.md records the last run. The mutations are applied by /usr/bin/python3 (the standard library only).
# Usage: tools/mutants.sh [NAME ...]    (default: every mutation in the list)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
scratch=${TUBESWARM_MUTANTS_DIR:-/tmp/tubeswarm-mutants}
mkdir -p "$scratch"
echo "== scratch copy in $scratch (build in $scratch/build)"
# The committed tree (HEAD), as a fresh clone has it: what the record's commit names, whatever else the
# checkout holds. It replaces the scratch copy file by file, and only a file whose bytes differ is written
# (with a new mtime), so that a second run rebuilds what changed, and a mutant a stopped run left in a file
# is undone and rebuilt.
commit=$(git -C "$root" rev-parse HEAD)
git -C "$root" diff --quiet HEAD -- || echo "== note: the checkout has uncommitted changes; they are not in the run"
rm -rf "$scratch/incoming"
mkdir -p "$scratch/incoming" "$scratch/src"
git -C "$root" archive HEAD | tar -C "$scratch/incoming" -xf -
/usr/bin/python3 - "$scratch/incoming" "$scratch/src" <<'PY'
import filecmp, os, shutil, sys
new, old = sys.argv[1], sys.argv[2]
for top, dirs, files in os.walk(old, topdown=False):  # what HEAD no longer has
    for f in files:
        if not os.path.lexists(os.path.join(new, os.path.relpath(os.path.join(top, f), old))):
            os.remove(os.path.join(top, f))
for top, dirs, files in os.walk(new):
    for f in files:
        src = os.path.join(top, f)
        dst = os.path.join(old, os.path.relpath(src, new))
        if os.path.islink(dst) or os.path.islink(src) or not os.path.isfile(dst) or \
                not filecmp.cmp(src, dst, shallow=False):
            os.makedirs(os.path.dirname(dst), exist_ok=True)
            if os.path.lexists(dst) and not os.path.isdir(dst):
                os.remove(dst)  # a link there is replaced, never written through
            shutil.copy2(src, dst, follow_symlinks=False)
            os.utime(dst)  # newer than any object built from an earlier version
PY
rm -rf "$scratch/incoming"
echo "== commit $commit"
cmake -S "$scratch/src" -B "$scratch/build" -DCMAKE_BUILD_TYPE=Release -DTUBESWARM_BUILD_BENCHMARKS=OFF \
  -DTUBESWARM_BUILD_PYTHON=OFF >/dev/null  # the mutants are judged by the C++ suite
cmake --build "$scratch/build" -j "$(nproc)" >/dev/null
# The unmutated suite must pass; once it has for these sources and tests, a later run of them skips it.
built=$(git -C "$root" rev-parse HEAD:src HEAD:tests HEAD:CMakeLists.txt HEAD:scenes | sha256sum | cut -c1-16)
if [ "$(cat "$scratch/passed" 2>/dev/null)" != "$built" ]; then
  ctest --test-dir "$scratch/build" -j "$(nproc)" >/dev/null || { echo "the unmutated suite fails: fix that first"; exit 1; }
  echo "$built" > "$scratch/passed"
fi

wanted=" $* "
killed=0 survived=0 stale=0 errors=0
results=()
# The list on its own descriptor: cmake and ctest inside the loop must not eat it from stdin.
while IFS=$'\t' read -r name file from to why guard <&3; do
  [ -z "$name" ] || [ "${name:0:1}" = "#" ] && continue
  [ $# -gt 0 ] && [[ "$wanted" != *" $name "* ]] && continue
  target="$scratch/src/$file"
  cp "$target" "$target.orig"
  if ! /usr/bin/python3 - "$target" "$from" "$to" <<'PY'
import sys
path, old, new = sys.argv[1], sys.argv[2].encode().decode("unicode_escape"), sys.argv[3].encode().decode("unicode_escape")
new = "" if new == "-" else new  # a tab-separated field cannot be empty: read would merge the tabs
text = open(path).read()
if text.count(old) != 1:
    sys.exit(1)
open(path, "w").write(text.replace(old, new))
PY
  then
    verdict=stale
    stale=$((stale + 1))
  elif [ -n "$guard" ] && [ "$(ctest --test-dir "$scratch/build" -N -R "$guard" | grep -c 'Test *#' || true)" -eq 0 ]; then
    verdict="stale (its first tests match no test)"  # ctest lists them without a build
    stale=$((stale + 1))
  elif ! cmake --build "$scratch/build" -j "$(nproc)" >/dev/null 2>&1; then
    verdict="killed (does not compile)"
    killed=$((killed + 1))
  elif { [ -z "$guard" ] || ctest --test-dir "$scratch/build" -j "$(nproc)" -R "$guard" >"$scratch/$name.log" 2>&1; } &&
       ctest --test-dir "$scratch/build" -j "$(nproc)" --stop-on-failure >"$scratch/$name.log" 2>&1; then
    verdict=SURVIVED
    survived=$((survived + 1))
  else
    first=$(grep -m1 -E '\*\*\*Failed|\(Failed\)|\*\*\*Exception|\*\*\*Timeout' "$scratch/$name.log" | sed -E 's/^ *[0-9]+\/[0-9]+ Test +#[0-9]+: //; s/ \.+.*//' || true)
    if [ -z "$first" ] || [[ "$first" == slurm_cluster_* || "$first" == plugin_example_build ]]; then
      verdict="ERROR (no test failed; a fixture or ctest itself: see $scratch/$name.log)"  # not a kill
      errors=$((errors + 1))
    else
      verdict="killed by $first"
      killed=$((killed + 1))
    fi
  fi
  mv "$target.orig" "$target"
  touch "$target"
  printf '%-28s %-34s %s\n' "$name" "$file" "$verdict"
  results+=("$name"$'\x1f'"$file"$'\x1f'"${why//|/\\|}"$'\x1f'"$verdict")
done 3< tools/mutants.tsv
cmake --build "$scratch/build" -j "$(nproc)" >/dev/null  # leave the scratch build unmutated

echo
echo "| mutant | file | what it changes | result |"
echo "|---|---|---|---|"
for r in "${results[@]}"; do
  IFS=$'\x1f' read -r name file why verdict <<<"$r"
  echo "| $name | $file | $why | $verdict |"
done
echo
echo "$killed killed, $survived survived, $stale stale, $errors errors (commit $commit)"
[ "$survived" -eq 0 ] && [ "$stale" -eq 0 ] && [ "$errors" -eq 0 ]
