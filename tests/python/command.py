"""What the tests of the package share: the source tree and the `coba`
command they compare against (CTest sets COBA_EXE and COBA_SOURCE_DIR)."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(os.environ.get("COBA_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def coba_exe():
    exe = os.environ.get("COBA_EXE")
    if not exe:
        pytest.skip("COBA_EXE is not set (run through ctest -R python)")
    return exe


def cli(*args, check=True):
    """Runs `coba ARGS...`; with check, it must exit 0."""
    run = subprocess.run([coba_exe(), *map(str, args)], capture_output=True, text=True, check=False)
    if check:
        assert run.returncode == 0, run.stderr
    return run
