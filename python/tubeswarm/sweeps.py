"""Sweeps from Python: `tubeswarm sweep` itself (a process per run, locally or on Slurm), its tables read back."""
import json
import os
import subprocess

from . import _tubeswarm
from .runs import read_run, read_table


def executable():
    """The tubeswarm executable built beside the module's library (tools/build.sh)."""
    return os.path.join(_tubeswarm._core_folder(), "tubeswarm")


class SweepResult:
    """A sweep folder read back: manifest (sweep.json as a dict), runs and points (runs.csv, points.csv as
    tables), report (report.md's text), and run(id) for one run's RunResult."""

    def __init__(self, dir, frame=None):
        self.dir = os.fspath(dir)
        with open(os.path.join(self.dir, "sweep.json"), encoding="utf-8") as f:
            self.manifest = json.load(f)
        self.runs = read_table(os.path.join(self.dir, "runs.csv"), frame)
        self.points = read_table(os.path.join(self.dir, "points.csv"), frame)
        report = os.path.join(self.dir, "report.md")
        self.report = open(report, encoding="utf-8").read() if os.path.exists(report) else ""
        self._frame = frame

    def run(self, run_id):
        return read_run(os.path.join(self.dir, "runs", str(run_id)), self._frame)


def sweep(spec, out, jobs=None, executor="local", retry=0, quiet=True, frame=None, extra=()):
    """Runs the sweep spec `spec` (docs/sweeps.md) into `out` with `tubeswarm sweep` (the same command again
    resumes it) and returns its tables as a SweepResult. jobs: runs at once (local; default one per core);
    executor: "local" or "slurm"; extra: more command-line options, as a list of words. A sweep whose runs
    failed, or whose executor reported a problem (a worker that ended badly after its runs), raises
    subprocess.CalledProcessError after the tables are written (exit status 1); a bad spec raises it with
    status 2 and the error on stderr."""
    # Absolute paths: a name beginning with "-" is then never read as an option.
    command = [executable(), "sweep", os.path.abspath(spec), "--out", os.path.abspath(out), "--executor", executor,
               "--retry", str(int(retry))]
    if jobs is not None:
        command += ["--jobs", str(int(jobs))]
    if quiet:
        command.append("--quiet")
    command += [str(word) for word in extra]
    subprocess.run(command, check=True)  # a list of words, never a shell line
    return SweepResult(out, frame)
