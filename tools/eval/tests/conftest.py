"""Shared fixtures of the evaluation tools' tests: the tools' folder on sys.path, the dfg binary
(DFG_BIN, else build/bin/dfg; the tests that need it skip without it, the committed fixtures in
data/ cover the same parsing), and a tiny MCAP writer (mcap_writer.py)."""
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
EVAL = os.path.dirname(HERE)
REPO = os.path.dirname(os.path.dirname(EVAL))
DATA = os.path.join(HERE, "data")
TOOLS = [os.path.join(REPO, "tools", "soak"), EVAL]
sys.path[:0] = TOOLS + [HERE]


def dfg_binary():
    path = os.environ.get("DFG_BIN", os.path.join(REPO, "build", "bin", "dfg"))
    return path if os.path.isfile(path) and os.access(path, os.X_OK) else None


@pytest.fixture
def dfg():
    """Runs `dfg ARGS...` in the repository root, returns its stdout+stderr; fails on a non-zero exit."""
    path = dfg_binary()
    if path is None:
        pytest.skip("no dfg binary (set DFG_BIN or build build/bin/dfg)")

    def run(*args):
        p = subprocess.run([path, *args], cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, timeout=300)
        assert p.returncode == 0, f"dfg {' '.join(args)} failed ({p.returncode}):\n{p.stdout[-3000:]}"
        return p.stdout

    return run
