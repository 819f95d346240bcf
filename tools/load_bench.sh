#!/usr/bin/env bash
# Times `tubeswarm validate` on hostile scene files, to show that refusing them takes seconds at most and
# bounded memory: a 64 MB file of one long text, 64 MB of keys, 64 MB of list items, 200,000 keys with a
# duplicate at the end, 100,000 nested '[', an alias bomb, /dev/zero, and 1,000,000 robots placed at random
# (valid: it is loaded in full). Prints one line per case: seconds, peak memory, exit status, the message.
# Usage: tools/load_bench.sh   (after tools/build.sh; files go to a temporary folder, removed at the end)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=$PWD/build/tubeswarm
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
base='tube:
  curve:
    - line: {from: [0, 0], to: [20, 0]}
  radius: 3
robots:
  placement:
    - grid: {origin: [2, -0.6], rows: 2, columns: 2, spacing: 1.2}
'
/usr/bin/python3 - "$tmp" "$base" <<'PY'
import sys
tmp, base = sys.argv[1], sys.argv[2]
def write(name, body):
    with open(f"{tmp}/{name}.yaml", "w") as f:
        f.write(base)
        body(f)
def text(f):
    f.write("description: |\n")
    line = "  " + "x" * 98 + "\n"
    for _ in range(650000): f.write(line)
def keys(f):
    for i in range(2900000): f.write(f"k{i}: 123456789012\n")
def items(f):
    f.write("description: [" + "1," * 32000000 + "1]\n")
def duplicate(f):
    for i in range(200000): f.write(f"k{i}: 1\n")
    f.write("k17: 2\n")
def nested(f):
    f.write("description: " + "[" * 100000 + "\n")
def bomb(f):
    f.write("description:\n  a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n")
    for k in range(1, 10):
        f.write(f"  a{k}: &a{k} [" + ", ".join([f"*a{k-1}"] * 10) + "]\n")
write("text_64mb", text)
write("keys_64mb", keys)
write("items_64mb", items)
write("keys_200k_duplicate", duplicate)
write("nested_100k", nested)
write("alias_bomb", bomb)
with open(f"{tmp}/random_1m.yaml", "w") as f:
    f.write("tube:\n  curve:\n    - line: {from: [0, 0], to: [5000, 0]}\n  radius: 200\n"
            "robots:\n  placement:\n    - random: {count: 1000000}\n")
PY
printf '%-22s %8s %10s %4s  %s\n' case seconds "peak MB" exit "what it says"
for f in text_64mb keys_64mb items_64mb keys_200k_duplicate nested_100k alias_bomb /dev/zero random_1m; do
  path=$f
  [ -e "$f" ] || path=$tmp/$f.yaml
  size=$(stat -c %s "$path" 2>/dev/null || echo 0)
  set +e
  /usr/bin/time -q -f '%e %M' -o "$tmp/time" "$exe" validate "$path" >"$tmp/out" 2>&1
  status=$?
  set -e
  read -r seconds kb <"$tmp/time"
  printf '%-22s %8s %10s %4s  %s\n' "$(basename "$f")" "$seconds" "$((kb / 1024))" "$status" \
    "$(head -c 110 "$tmp/out" | head -n 1 | sed "s|$tmp/||")"
done
