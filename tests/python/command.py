"""What the tests of the package share: the source tree and the `coba`
command they compare against (CTest sets COBA_EXE and COBA_SOURCE_DIR), and
the CSV of a study without its one timing column."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(os.environ.get("COBA_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXAMPLES = ROOT / "data" / "examples"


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


def without_seconds(csv):
    """The CSV's lines without `seconds`, its last column: the rest is the same
    for the same instances and options."""
    return [line.rsplit(",", 1)[0] for line in csv.splitlines()]
