#!/usr/bin/env python3
"""Regenerate the table of bad inputs in docs/reliability.md from tests/bad_scenes/.

Runs build/tubeswarm from the repository root on every scene of tests/bad_scenes/expected.tsv and every
command line of tests/bad_scenes/commands.tsv, and writes what each prints, with its exit status, between
the markers <!-- table:begin --> and <!-- table:end --> of docs/reliability.md. tests/cli/main_test.cpp checks the result.
Usage: tools/reliability_table.py
"""
import pathlib
import subprocess

root = pathlib.Path(__file__).resolve().parent.parent
exe = root / "build" / "tubeswarm"


def rows(name):
    for line in (root / "tests" / "bad_scenes" / name).read_text().splitlines():
        if line and not line.startswith("#"):
            yield (line.split("\t") + ["", "", "", ""])[:4]


def run(args):
    p = subprocess.run(f"{exe} {args}", shell=True, cwd=root, capture_output=True, text=True)
    return p.returncode, (p.stdout + p.stderr).splitlines()[0] if (p.stdout + p.stderr) else ""


def cell(s):
    return s.replace("|", "\\|")


def offending_line(path, where):
    try:
        text = path.read_bytes()
    except OSError:
        return ""
    if b"\0" in text:
        return "(binary bytes)"
    lines = text.decode(errors="replace").splitlines() or [""]
    n = int(where.split(":")[0]) - 1 if where else 0
    return lines[n].strip() if 0 <= n < len(lines) else ""


out = ["| # | input | at its position | what the user sees | exit |", "|---|---|---|---|---|"]
k = 0
for name, where, _field, _says in rows("expected.tsv"):
    k += 1
    path = root / "tests" / "bad_scenes" / f"{name}.yaml"
    status, line = run(f"validate tests/bad_scenes/{name}.yaml")
    shown = offending_line(path, where)
    out.append(f"| {k} | [{name.replace('_', ' ')}](../tests/bad_scenes/{name}.yaml) | "
               f"{'`' + cell(shown) + '`' if shown else ''} | {cell(line)} | {status} |")
out += ["", "| # | command line (from the repository root) | what the user sees | exit |", "|---|---|---|---|"]
for name, args, _status, _says in rows("commands.tsv"):
    k += 1
    status, line = run(args)
    out.append(f"| {k} | `tubeswarm {cell(args)}` | {cell(line)} | {status} |")

doc = root / "docs" / "reliability.md"
text = doc.read_text()
begin, end = "<!-- table:begin -->", "<!-- table:end -->"
head, rest = text.split(begin)
_, tail = rest.split(end)
doc.write_text(head + begin + "\n" + "\n".join(out) + "\n" + end + tail)
print(f"{k} bad inputs written to {doc.relative_to(root)}")
