"""Shared by the Python tests: the repository, the executable beside the module, a short paper scene."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent

# Under AddressSanitizer (tools/test.sh runs these tests on build-asan/ too) this interpreter starts with the
# sanitizer's shared runtime preloaded, which the instrumented extension needs. The instrumented tubeswarm
# executable carries its own and refuses a second: so the preload is taken out of this process's environment
# (every executable spawned sees none), and a child Python gets it back and takes it out again, as here.
PRELOAD = os.environ.pop("LD_PRELOAD", None)
_UNPRELOAD = "import os, runpy, sys; os.environ.pop('LD_PRELOAD', None); "


def python_command(script=None, code=None):
    """The argv of a child Python running a script file or code, with the preload handled (above)."""
    if script is not None:
        return [sys.executable, "-c", _UNPRELOAD + "sys.argv = sys.argv[1:]; runpy.run_path(sys.argv[0], "
                "run_name='__main__')", str(script)]
    return [sys.executable, "-c", _UNPRELOAD + f"exec(compile({code!r}, '<test>', 'exec'))"]


def python_env(extra=None):
    env = dict(os.environ, **(extra or {}))
    if PRELOAD:
        env["LD_PRELOAD"] = PRELOAD
    return env


import tubeswarm  # noqa: E402  (build/python on PYTHONPATH: tools/python.sh, tools/test.sh)
from tubeswarm.sweeps import executable  # noqa: E402


@pytest.fixture(autouse=True)
def at_the_root(monkeypatch):
    """Every test runs from the repository's root, as the command line's examples do."""
    monkeypatch.chdir(ROOT)


@pytest.fixture
def tubeswarm_cli():
    """Runs the tubeswarm executable beside the module's library; returns the CompletedProcess."""
    def run(*args, check=True):
        return subprocess.run([executable(), *map(str, args)], capture_output=True, text=True, check=check)
    return run


def python_script(code, *args, env=None):
    """A child Python running `code`, with this interpreter and this module (for signals and fresh state)."""
    return subprocess.Popen(python_command(code=code) + [str(a) for a in args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=python_env(env), cwd=ROOT)


@pytest.fixture
def paper_scene():
    """The paper's scene (25 robots, two necks) cut to 3 s."""
    return tubeswarm.load_scene(ROOT / "scenes/paper_narrow.yaml", set={"simulation.duration": 3})
