"""Shared fixtures of the Python suite: the CLI (SUBDIV_BIN_DIR), the shared models
(SUBDIV_SHARED_DIR) and a runner. CTest sets both variables and PYTHONPATH=<build>/python."""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHARED = pathlib.Path(os.environ.get("SUBDIV_SHARED_DIR", ROOT.parent / "shared"))
BIN = pathlib.Path(os.environ.get("SUBDIV_BIN_DIR", ROOT / "build" / "bin"))


def shared_model(rel):
    p = SHARED / "models" / rel
    if not p.exists():
        pytest.skip(f"shared model {p} absent (../shared not mounted)")
    return str(p)


@pytest.fixture
def cli():
    exe = BIN / "subdiv"
    if not exe.exists():
        pytest.skip(f"CLI {exe} not built")

    def run(*args, check=True):
        r = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"subdiv {' '.join(map(str, args))} failed: {r.stderr}")
        return r

    run.json = lambda *args: json.loads(run(*args).stdout)
    return run
