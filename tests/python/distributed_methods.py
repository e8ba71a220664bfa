"""Python allocators for test_distributed.py, in a module of their own so that
Dask's worker processes can import them (PYTHONPATH holds this folder)."""

import math
import time

import coba


def greedy_in_python(instance):
    """coba's greedy, called through the Python API: an allocation or None."""
    return coba.allocate(instance, "greedy").allocation


def slow_greedy(instance):
    """greedy_in_python, 10 ms slower: long enough to kill a worker partway."""
    time.sleep(0.01)
    return greedy_in_python(instance)


def truncating(instance):
    """coba's own allocation with its start times truncated: often invalid."""
    allocation = coba.allocate(instance, "coba").allocation
    if allocation is None:
        return None
    d = allocation.to_dict()
    for award in d["awards"]:
        award["start"] = float(math.trunc(award["start"]))
    return d
