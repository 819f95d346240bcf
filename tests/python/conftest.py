"""Shared by the Python tests: the repository, the executable beside the module, a short paper scene."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent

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
    child_env = dict(os.environ, **(env or {}))
    return subprocess.Popen([sys.executable, "-c", code, *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=child_env, cwd=ROOT)


@pytest.fixture
def paper_scene():
    """The paper's scene (25 robots, two necks) cut to 3 s."""
    return tubeswarm.load_scene(ROOT / "scenes/paper_narrow.yaml", set={"simulation.duration": 3})
