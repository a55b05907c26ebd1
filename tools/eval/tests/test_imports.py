"""Importing a tool does nothing: no dfg run, no file or folder written, no argument parsing, no
output (the work happens in main(), under `if __name__ == "__main__"`)."""
import os
import stat
import subprocess
import sys

import pytest

from conftest import EVAL, REPO, TOOLS

MODULES = sorted(f[:-3] for d in TOOLS for f in os.listdir(d) if f.endswith(".py"))


def test_every_tool_is_listed():
    assert {"common", "names", "mcap_lite", "localization", "throughput", "soak", "variants"} <= set(MODULES)


def snapshot(*dirs):
    return {os.path.join(r, f): os.stat(os.path.join(r, f)).st_mtime_ns
            for d in dirs for r, _, fs in os.walk(d) for f in fs if "__pycache__" not in r}


@pytest.mark.parametrize("module", MODULES)
def test_import_has_no_side_effects(module, tmp_path):
    marker = tmp_path / "dfg_ran"
    fake = tmp_path / "dfg"
    fake.write_text(f"#!/bin/sh\ntouch {marker}\n")
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    work = tmp_path / "work"
    env = dict(os.environ, DFG_BIN=str(fake), DFG_EVAL_WORK=str(work), PYTHONDONTWRITEBYTECODE="1")
    watched = [os.path.join(EVAL, "results"), os.path.join(REPO, "tools", "soak", "results"),
               os.path.join(REPO, "docs")]
    before = snapshot(*watched)
    code = f"import sys; sys.path[:0] = {TOOLS!r}; sys.argv = ['x', '--no-such-option']; import {module}"
    p = subprocess.run([sys.executable, "-c", code], cwd=str(tmp_path), env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout == "" and p.stderr == ""
    assert not marker.exists() and not work.exists()
    assert snapshot(*watched) == before
    assert os.listdir(tmp_path) == ["dfg"]  # nothing written in the working directory either
