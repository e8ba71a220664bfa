"""What the pytest files of tests/python share: where the sources and the
built `coba` are (CTest sets COBA_SOURCE_DIR and COBA_EXE), and the CSV of a
study without its one timing column."""

import os
import pathlib

import pytest

ROOT = pathlib.Path(os.environ.get("COBA_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXAMPLES = ROOT / "data" / "examples"


def coba_exe():
    exe = os.environ.get("COBA_EXE")
    if not exe:
        pytest.skip("COBA_EXE is not set (run through ctest -R python)")
    return exe


def without_seconds(csv):
    """The CSV's lines without `seconds`, its last column: the rest is the same
    for the same instances and options."""
    return [line.rsplit(",", 1)[0] for line in csv.splitlines()]
