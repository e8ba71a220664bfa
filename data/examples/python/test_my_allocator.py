"""Testing an allocator of your own with coba.testing (docs/python.md,
"Testing your allocator"). Copy this file next to your allocator and replace
`my_allocator` with yours.

    PYTHONPATH=build/python /usr/bin/python3 -m pytest data/examples/python/test_my_allocator.py

The allocator here is the greedy auction of data/examples/allocators/
(greedy_auction.py: cheapest cuts, greedy winners, a bounded schedule search),
called in-process. `truncating_allocator` is the same with one deliberate,
realistic bug: it writes start times as whole numbers ("for readable
schedules") by truncating them. The property tests find it: Hypothesis draws
generated instances until coba.verify rejects an allocation, then shrinks the
instance to a small one, and the assertion names the broken rule.
"""

import math
import pathlib
import sys

import pytest
from hypothesis import HealthCheck, given, settings

import coba
import coba.testing as ct

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "allocators"))
import greedy_auction  # noqa: E402  (data/examples/allocators/greedy_auction.py)

# Deterministic, so that CI sees the same examples each run; no example
# database, so a rerun does not depend on an earlier one.
PROPERTY = settings(max_examples=60, derandomize=True, database=None, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def my_allocator(instance):
    """An allocation (a coba-allocation 1 dict) of a coba.Instance, or
    coba.NoAllocation with the reason."""
    try:
        return greedy_auction.allocate(greedy_auction.Instance(instance.to_dict()))
    except greedy_auction.Refusal as refusal:
        raise coba.NoAllocation(refusal.args[0]) from None


def truncating_allocator(instance):
    """my_allocator with a bug: start times truncated to whole numbers."""
    allocation = my_allocator(instance)
    for award in allocation["awards"]:
        award["start"] = float(math.trunc(award["start"]))
    return allocation


def allocation_or_none(allocator, instance):
    try:
        return allocator(instance)
    except coba.NoAllocation:
        return None


def assert_valid_when_allocating(allocator, instance):
    allocation = allocation_or_none(allocator, instance)
    if allocation is not None:
        ct.assert_valid(instance, allocation)


@PROPERTY
@given(ct.instances(robots=(1, 6), nodes=(1, 15)))
def test_my_allocator_is_valid(instance):
    assert_valid_when_allocating(my_allocator, instance)


@PROPERTY
@given(ct.instances(robots=(1, 6), nodes=(1, 15)))
def test_my_allocator_is_never_below_the_optimum(instance):
    allocation = allocation_or_none(my_allocator, instance)
    if allocation is not None:
        # Any gap is allowed (a greedy is not optimal; give yours a bound, 0.25
        # say, once you know it). What must never happen is a valid allocation
        # cheaper than the proven optimum, or of an unallocatable instance.
        ct.assert_gap_at_most(instance, allocation, gap=math.inf)


def test_the_truncating_allocator_is_caught():
    """The same property on the broken variant fails; Hypothesis's shrunk
    counterexample names the broken rule."""

    @PROPERTY
    @given(ct.instances(robots=(1, 6), nodes=(1, 15)))
    def truncating_allocator_is_valid(instance):
        assert_valid_when_allocating(truncating_allocator, instance)

    with pytest.raises(AssertionError, match="is invalid"):
        truncating_allocator_is_valid()


def test_the_gap_study_counts_the_bug():
    """The same two allocators in the gap study (the engine of `coba gap`):
    one valid everywhere it allocates, the other invalid on some instances."""
    study = coba.gap_study(20, seed=1, methods={"mine": my_allocator, "truncating": truncating_allocator})
    summary = {s.method: s for s in study.summary}
    assert summary["mine"].invalid == 0 and summary["mine"].below == 0
    assert summary["truncating"].invalid > 0
    assert all(m.method == "truncating" for m in study.misbehaviours)
