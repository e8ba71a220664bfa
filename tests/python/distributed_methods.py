"""Python allocators for test_distributed.py, in a module of their own so that
Dask's worker processes can import them (PYTHONPATH holds this folder)."""

import math

import coba


def greedy_in_python(instance):
    """coba's greedy, called through the Python API: an allocation or None."""
    return coba.allocate(instance, "greedy").allocation


def truncating(instance):
    """coba's own allocation with its start times truncated: often invalid."""
    allocation = coba.allocate(instance, "coba").allocation
    if allocation is None:
        return None
    d = allocation.to_dict()
    for award in d["awards"]:
        award["start"] = float(math.trunc(award["start"]))
    return d


def kills_its_worker_once(instance):
    """greedy_in_python, except that on the instance named by
    COBA_TEST_KILL_INSTANCE it SIGKILLs its own process — once: the marker
    file COBA_TEST_KILL_MARKER says it already did."""
    import os
    import signal
    marker = os.environ.get("COBA_TEST_KILL_MARKER")
    if marker and instance.name == os.environ.get("COBA_TEST_KILL_INSTANCE") and not os.path.exists(marker):
        with open(marker, "w") as f:
            f.write(str(os.getpid()))
        os.kill(os.getpid(), signal.SIGKILL)
    return greedy_in_python(instance)
