"""Property-based regression testing of an allocator with Hypothesis
(docs/python.md "Testing your allocator").

    from hypothesis import given
    import coba, coba.testing as ct

    @given(ct.instances(robots=(2, 6), nodes=(1, 12)))
    def test_my_allocator_is_valid(instance):
        allocation = my_allocator(instance)
        if allocation is not None:
            ct.assert_valid(instance, allocation)

`instances()` draws the generator's options and its seed, so Hypothesis
shrinks a failing instance towards fewer robots, fewer nodes, shallower
trees, seed 0 — towards an instance a person can read. The assertions fail
with coba's own words: every violated rule, the optimum an allocation is
measured against.
"""

import math

from hypothesis import note
from hypothesis import strategies as st

import coba

__all__ = [
    "allocations_of",
    "assert_gap_at_most",
    "assert_valid",
    "instances",
]

# Each option that instances() draws, its default range and the generator
# option it sets. The ranges are small on purpose: small instances shrink
# fast and are read by people; widen them for a stress test.
_SIZES = {
    "robots": ((1, 8), "robots"),
    "types": ((1, 3), "types"),
    "subnetworks": ((1, 2), "subnetworks"),
    "depth": ((0, 3), "depth"),
    "nodes": ((1, 25), "max_nodes"),
}


def _strategy(name, value, integers):
    """An int, a (low, high) pair, or a Hypothesis strategy, as a strategy."""
    if isinstance(value, st.SearchStrategy):
        return value
    if isinstance(value, bool):
        raise TypeError(f"instances(): {name} must be a number, a (low, high) pair or a strategy")
    if isinstance(value, (int, float)):
        return st.just(value)
    if isinstance(value, (tuple, list)) and len(value) == 2:
        low, high = value
        if low > high:
            raise ValueError(f"instances(): {name}: low {low} is above high {high}")
        return st.integers(low, high) if integers else st.floats(low, high, allow_nan=False)
    raise TypeError(f"instances(): {name} must be a number, a (low, high) pair or a strategy, got {value!r}")


@st.composite
def _instances(draw, sizes, shares, seeds):
    options = {}
    for name, (strategy, option) in sizes.items():
        options[option] = draw(strategy)
    # What the generator requires of the sizes, met by clamping (rather than
    # filtering, which Hypothesis would have to reject draws for).
    options["subnetworks"] = max(1, min(options["subnetworks"], options["robots"]))
    for option, strategy in shares.items():
        options[option] = draw(strategy)
    seed = draw(seeds)
    # Printed with a falsifying example: the one line that makes it again.
    note("instance: coba.generate(" + ", ".join([str(seed)] + [f"{k}={v!r}" for k, v in options.items()]) + ")")
    return coba.generate(seed, **options)


def instances(robots=_SIZES["robots"][0], nodes=_SIZES["nodes"][0], subnetworks=_SIZES["subnetworks"][0],
              types=_SIZES["types"][0], depth=_SIZES["depth"][0], seed=(0, 2**32 - 1), **options):
    """A Hypothesis strategy of valid coba.Instance objects from coba's
    generator (docs/gap-study.md "Generator options").

    Each of ``robots``, ``nodes`` (the generator's max_nodes),
    ``subnetworks``, ``types``, ``depth`` and ``seed`` is an int (fixed), a
    ``(low, high)`` pair (drawn, shrinking towards low) or a strategy. Any
    other generator option (``or_share=0.5``, ``absent_share=(0.0, 0.3)``,
    ...; ``coba.generate_options()`` lists them) is fixed or drawn the same
    way. subnetworks is clamped to robots."""
    sizes = {
        "robots": (_strategy("robots", robots, True), "robots"),
        "types": (_strategy("types", types, True), "types"),
        "subnetworks": (_strategy("subnetworks", subnetworks, True), "subnetworks"),
        "depth": (_strategy("depth", depth, True), "depth"),
        "nodes": (_strategy("nodes", nodes, True), "max_nodes"),
    }
    known = set(coba.generate_options())
    shares = {}
    for name, value in options.items():
        if name not in known or name in ("robots", "types", "subnetworks", "depth", "max_nodes"):
            raise TypeError(f"instances(): unknown option {name} (generator options: {', '.join(sorted(known))})")
        integer = name in ("min_branching", "max_branching")
        shares[name] = _strategy(name, value, integer)
    return _instances(sizes, shares, _strategy("seed", seed, True))


# --- allocations_of: allocations of an instance for testing a checker ---

def _reference_allocations(instance):
    """The allocations coba itself finds for the instance: the exact optimum
    (or the best found in 10 s) and each heuristic's (those that allocate)."""
    found = []
    result = coba.solve(instance, time_limit=10.0)  # a large instance: the incumbent will do
    if result.allocation is not None:
        found.append(result.allocation.to_dict())
    for method in ("coba", "greedy", "traderbots", "cobos"):
        result = coba.allocate(instance, method)
        if result.allocation is not None:
            found.append(result.allocation.to_dict())
    return found


def _mutations(instance, doc):
    """Strategies of allocation documents derived from `doc` by one change a
    buggy allocator makes: an award dropped, duplicated, moved in time, given
    to another robot or to the reserve, or a cost claim that does not add up."""
    awards = doc["awards"]
    robots = [r["id"] for r in instance.to_dict()["robots"]]
    nodes = [n["id"] for n in instance.to_dict()["tree"]["nodes"]]

    def with_awards(new_awards):
        out = dict(doc)
        out["awards"] = new_awards
        return out

    options = [st.just(doc)]
    if awards:
        index = st.integers(0, len(awards) - 1)
        options.append(index.map(lambda k: with_awards(awards[:k] + awards[k + 1:])))
        options.append(index.map(lambda k: with_awards(awards + [dict(awards[k])])))
        shift = st.floats(-50.0, 50.0, allow_nan=False).filter(lambda d: abs(d) > 1e-3)
        options.append(st.tuples(index, shift).map(
            lambda ks: with_awards([dict(a, start=a["start"] + ks[1]) if i == ks[0] and "start" in a else a
                                    for i, a in enumerate(awards)])))
        options.append(st.tuples(index, st.sampled_from(robots)).map(
            lambda kr: with_awards([{k: v for k, v in dict(a, robot=kr[1]).items() if k != "reserve"}
                                    if i == kr[0] else a for i, a in enumerate(awards)])))
        options.append(st.tuples(index, st.sampled_from(nodes)).map(
            lambda kn: with_awards([dict(a, node=kn[1]) if i == kn[0] else a for i, a in enumerate(awards)])))
    options.append(st.floats(0.0, 1e4, allow_nan=False).map(lambda c: dict(doc, total_cost=c)))
    return st.one_of(options)


def allocations_of(instance, valid=None):
    """A Hypothesis strategy of coba.Allocation objects for ``instance``, for
    testing a checker (yours against ``coba.verify``, say): coba's own
    allocations of it (exact and heuristic) and single mutations of them —
    an award dropped, duplicated, shifted in time, moved to another robot or
    node, a wrong total cost. Mutations are often, not always, invalid.
    ``valid=True`` keeps only allocations coba.verify accepts, ``False``
    only those it rejects, ``None`` both. Nothing is drawn for an
    instance coba finds no allocation of."""
    references = _reference_allocations(instance)
    if not references:
        return st.nothing()
    docs = st.sampled_from(references).flatmap(lambda doc: _mutations(instance, doc))
    allocations = docs.map(lambda doc: coba.Allocation.from_dict(doc))
    if valid is None:
        return allocations
    return allocations.filter(lambda a: bool(coba.verify(instance, a)) == valid)


# --- assertions ---

def _as_allocation(allocation):
    if isinstance(allocation, coba.Allocation):
        return allocation
    if isinstance(allocation, dict):
        return coba.Allocation.from_dict(allocation)
    raise TypeError(f"expected a coba.Allocation or an allocation dict, got {type(allocation).__name__}")


def _instance_name(instance):
    return instance.name or "the instance"


def assert_valid(instance, allocation, epsilon=1e-6):
    """Fails (AssertionError) unless ``coba.verify`` accepts the allocation;
    the message lists every violated rule with its nodes, robots and hint.
    ``allocation``: a coba.Allocation or an allocation dict. Returns the
    report."""
    report = coba.verify(instance, _as_allocation(allocation), epsilon)
    if not report.valid:
        lines = [f"the allocation of {_instance_name(instance)} is invalid: "
                 f"{len(report.violations)} violation{'' if len(report.violations) == 1 else 's'}"]
        for v in report.violations:
            lines.append(f"  {v.describe()}")
        raise AssertionError("\n".join(lines))
    return report


def assert_gap_at_most(instance, allocation, gap, time_limit=None, epsilon=1e-6):
    """Fails unless the allocation is valid and costs at most ``(1 + gap)``
    times the proven optimum (``coba.solve``). Also fails when it costs less
    than the optimum, or allocates what the solver proved unallocatable:
    either is a bug (in the checker, the solver, or the cost the allocation
    claims). With a ``time_limit`` the solver may stop unproven; the
    assertion then holds only if the gap to its proven lower bound is within
    ``gap`` (the true gap is smaller), and fails as inconclusive otherwise.
    ``gap=math.inf`` checks only that it is valid and never below the
    optimum. Returns the gap (to the optimum, or at most this one to the
    bound)."""
    if not (isinstance(gap, (int, float)) and gap >= 0):  # NaN fails too
        raise ValueError("assert_gap_at_most(): gap must be a number >= 0 (math.inf: only never below the optimum)")
    report = assert_valid(instance, allocation, epsilon)
    cost = report.computed_total_cost
    exact = coba.solve(instance, time_limit=time_limit)
    tolerance = 1e-6 * max(1.0, abs(cost))
    name = _instance_name(instance)
    if exact.status == "infeasible":
        raise AssertionError(f"{name}: the allocation (cost {cost:g}) is valid, but the exact solver proved the "
                             f"instance unallocatable ({exact.reason}): a bug in coba or in the instance")
    if exact.status == "optimal":
        optimum = exact.cost
        if cost < optimum - tolerance:
            raise AssertionError(f"{name}: cost {cost:g} is below the proven optimum {optimum:g}")
        found = (cost / optimum - 1.0) if optimum > 0 else (0.0 if cost <= tolerance else math.inf)
        if found > gap + 1e-9:
            raise AssertionError(f"{name}: cost {cost:g} is {100 * found:.4g}% above the proven optimum {optimum:g} "
                                 f"(allowed: {100 * gap:.4g}%)")
        return found
    bound = exact.lower_bound
    if cost < bound - tolerance:
        raise AssertionError(f"{name}: cost {cost:g} is below the proven lower bound {bound:g}")
    at_most = (cost / bound - 1.0) if bound > 0 else math.inf
    if at_most > gap + 1e-9:
        raise AssertionError(f"{name}: inconclusive: the solver stopped at the time limit; cost {cost:g} is at most "
                             f"{100 * at_most:.4g}% above the optimum (lower bound {bound:g}), allowed {100 * gap:.4g}%")
    return at_most
