"""coba.gap_study, solve's backends and certificates, check, proof_check,
Ctrl-C, and coba.testing (docs/python.md). Run by CTest (python_core)."""

import os
import pathlib
import signal
import subprocess
import threading
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import coba
from command import EXAMPLES, coba_exe, without_seconds
import coba.testing as ct

DISASTER = EXAMPLES / "disaster" / "instance.json"
PROPERTY = settings(max_examples=40, derandomize=True, database=None, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

# An instance the branch-and-bound does not finish within seconds (12 robots,
# up to 60 nodes): for limits and interrupts.
HARD = dict(robots=12, max_nodes=60, depth=3, absent_share=0.0)
HARD_SEED = 224




# --- gap_study: the engine of `coba gap` ---

def test_gap_study_equals_the_command(tmp_path):
    out = tmp_path / "gap.csv"
    run = subprocess.run([coba_exe(), "gap", "--count", "60", "--seed", "5", "--robots", "4", "--csv", str(out)],
                         capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
    study = coba.gap_study(60, seed=5, options={"robots": 4})
    assert without_seconds(study.csv()) == without_seconds(out.read_text())
    assert study.instances == 60 and len(study.rows) == 60 * 5
    assert study.methods == ["coba", "greedy", "traderbots", "cobos", "exact"]
    # The table is the command's, timings aside.
    table = study.table().splitlines()
    printed = run.stdout.splitlines()[1:]
    assert [line.split()[:9] for line in table] == [line.split()[:9] for line in printed]


def test_gap_study_rows_and_summary():
    study = coba.gap_study(40, seed=1, methods=["coba", "greedy"], jobs=2)
    again = coba.gap_study(40, seed=1, methods=["coba", "greedy"], jobs=1)
    assert without_seconds(study.csv()) == without_seconds(again.csv())
    by_method = {s.method: s for s in study.summary}
    assert set(by_method) == {"coba", "greedy", "exact"}
    exact = by_method["exact"]
    assert exact.instances == 40 and exact.valid == study.exact_optimal
    for row in study.rows:
        d = row.to_dict()
        assert d["method"] == row.method and d["outcome"] == row.outcome
        if row.outcome == "valid":
            assert row.allocation is not None and row.cost is not None
            assert coba.verify(coba.generate(row.seed), row.allocation).valid
        if row.gap is not None:
            assert row.optimum is not None and row.gap >= -1e-9
        if row.outcome == "no-allocation":
            assert row.reason
    assert by_method["coba"].gap_quantile(0.5) is not None or by_method["coba"].with_optimum == 0
    assert "coba" in study.table() and study.svg("t").startswith("<svg")


def test_a_python_callable_is_a_method():
    calls = []

    def mine(instance):
        calls.append(instance.name)
        return coba.allocate(instance, "greedy").allocation

    def as_dict(instance):
        allocation = coba.allocate(instance, "coba").allocation
        return None if allocation is None else allocation.to_dict()

    study = coba.gap_study(30, seed=3, methods={"mine": mine, "as_dict": as_dict, "greedy": None})
    assert len(calls) >= 30
    rows = {(r.seed, r.method): r for r in study.rows}
    for seed in range(3, 33):
        # The same allocations as the built-in greedy, judged the same way.
        assert rows[(seed, "mine")].outcome == rows[(seed, "greedy")].outcome
        assert rows[(seed, "mine")].cost == rows[(seed, "greedy")].cost
    assert not study.misbehaviours


def test_a_callable_that_misbehaves_is_reported():
    def raises(instance):
        raise ValueError("oops")

    def junk(instance):
        return 42

    def refuses(instance):
        raise coba.NoAllocation("temporal")

    def cheats(instance):
        # Awards the optimum's allocation but shifts a start: invalid.
        allocation = coba.solve(instance).allocation
        if allocation is None:
            return None
        d = allocation.to_dict()
        d["awards"][0]["start"] -= 1000.0
        return d

    study = coba.gap_study(12, seed=1, methods={"raises": raises, "junk": junk, "refuses": refuses, "cheats": cheats},
                           shrink=True, shrink_runs=100)
    outcomes = {}
    for r in study.rows:
        outcomes.setdefault(r.method, set()).add(r.outcome)
    assert outcomes["raises"] == {"crash"}
    assert outcomes["junk"] == {"malformed"}
    assert outcomes["refuses"] == {"no-allocation"}
    assert "invalid" in outcomes["cheats"]
    assert {r.reason for r in study.rows if r.method == "refuses"} == {"temporal"}
    crash = next(r for r in study.rows if r.method == "raises")
    assert crash.detail == "raised ValueError: oops"
    shrunk = [m for m in study.misbehaviours if m.method == "cheats"]
    assert shrunk and all(m.shrunk is not None for m in shrunk)
    for m in shrunk:
        assert m.shrunk.validate() == []
        assert len(m.shrunk.to_dict()["tree"]["nodes"]) <= len(m.instance.to_dict()["tree"]["nodes"])


def test_an_exception_that_is_no_misbehaviour_ends_the_study():
    def exits(instance):
        raise SystemExit(3)

    with pytest.raises(SystemExit):
        coba.gap_study(5, seed=1, methods={"exits": exits})


def test_gap_study_on_files_and_objects(tmp_path):
    paths = []
    for seed in (1, 2, 3):
        p = tmp_path / f"i{seed}.json"
        p.write_text(coba.generate(seed).to_json())
        paths.append(p)
    (tmp_path / "bad.json").write_text("{")
    study = coba.gap_study(methods=["coba"], instances=paths + [tmp_path / "bad.json"])
    assert study.instances == 3 and len(study.unreadable) == 1 and "bad.json" in study.unreadable[0]
    objects = coba.gap_study(methods=["coba"], instances=[coba.generate(1)])
    assert objects.instances == 1


@pytest.mark.parametrize("kwargs, message", [
    (dict(methods=["nope"]), "unknown method nope"),
    (dict(methods="coba"), "not a string"),
    (dict(methods=[]), "no method"),
    (dict(methods=["coba", "coba"]), "given twice"),
    (dict(methods={"exact": lambda i: None}), "built-in method"),
    (dict(methods={"bad name": lambda i: None}), "method name"),
    (dict(methods={"x": 3}), "expected a callable"),
    (dict(methods=["x=cmd:"]), "command is empty"),
    (dict(options={"robots": 0}), "robots must be in"),
    (dict(options={"nope": 1}), "unknown option nope"),
    (dict(time_limit=-1), "time_limit"),
    (dict(method_memory="lots"), "method_memory"),
    (dict(jobs=0), "jobs"),
    (dict(count=0), "between 1 and"),
    (dict(instances=[], options={"robots": 2}), "generator options"),
])
def test_gap_study_refuses_bad_arguments(kwargs, message):
    with pytest.raises((ValueError, TypeError), match=message):
        coba.gap_study(**{"count": 3, **kwargs})


def test_an_external_command_is_a_method():
    command = f"cmd:{coba_exe()} allocate {{instance}} --method greedy -o {{output}} > /dev/null"
    study = coba.gap_study(8, seed=1, methods={"greedy": None, "cli": command})
    rows = {(r.seed, r.method): r for r in study.rows}
    for seed in range(1, 9):
        assert rows[(seed, "cli")].cost == rows[(seed, "greedy")].cost


# --- solve: backends, certificates; check; proof_check ---

@pytest.mark.parametrize("seed", range(1, 9))
def test_both_backends_agree_and_certificates_check(seed, tmp_path):
    instance = coba.generate(seed)
    bb = coba.solve(instance, proof=tmp_path / "c.txt")
    cbc = coba.solve(instance, backend="cbc")
    assert bb.status == cbc.status and bb.status in ("optimal", "infeasible")
    if bb.status == "optimal":
        assert abs(bb.cost - cbc.cost) <= 1e-6 * max(1.0, bb.cost)
        assert coba.verify(instance, bb.allocation) and coba.verify(instance, cbc.allocation)
    else:
        assert bb.reason and bb.explanation
    report = coba.proof_check(instance, tmp_path / "c.txt")
    assert report.valid and report.claim == ("optimal" if bb.status == "optimal" else "unallocatable")
    assert coba.proof_check(instance, bb.certificate).valid


def test_a_corrupted_certificate_is_rejected():
    instance = coba.generate(3)
    result = coba.solve(instance, proof=True)
    assert result.status == "optimal"
    lines = result.certificate.splitlines()
    claim = next(k for k, line in enumerate(lines) if line.startswith("optimal") or " optimal " in line)
    corrupted = [w if not w.replace(".", "").isdigit() else str(float(w) * 0.5) for w in lines[claim].split()]
    lines[claim] = " ".join(corrupted)
    report = coba.proof_check(instance, "\n".join(lines) + "\n")
    assert not report.valid and (report.failure or report.error)


def test_solve_refuses_bad_arguments():
    instance = coba.generate(1)
    with pytest.raises(ValueError, match="backend"):
        coba.solve(instance, backend="glpk")
    with pytest.raises(ValueError, match="needs backend"):
        coba.solve(instance, backend="cbc", proof=True)
    with pytest.raises(ValueError, match="time_limit"):
        coba.solve(instance, time_limit=0)


def test_a_limit_proves_nothing_and_writes_nothing(tmp_path):
    instance = coba.generate(HARD_SEED, **HARD)
    proof = tmp_path / "never.txt"
    result = coba.solve(instance, time_limit=0.3, proof=proof)
    assert result.status in ("limit", "feasible") and not result.proven
    assert result.certificate is None and not proof.exists()
    if result.status == "feasible":
        assert result.lower_bound <= result.cost


def test_check_agrees_with_the_command(tmp_path):
    proof = tmp_path / "tree.qcn"
    for path in sorted(EXAMPLES.glob("*/instance.json")):
        instance = coba.Instance.load(str(path))
        report = coba.check(instance, proof=proof)
        run = subprocess.run([coba_exe(), "check", str(path), "--json"], capture_output=True, text=True, check=False)
        import json
        expected = json.loads(run.stdout)
        assert report.status == expected["tree"]
        assert bool(report) == (report.status == "consistent")
        if report.status == "consistent":
            assert report.choice == dict(expected.get("or_choice", {}))
    inconsistent = coba.Instance.from_dict(_inconsistent_tree())
    report = coba.check(inconsistent, proof=proof)
    assert report.status == "inconsistent" and report.refutations and report.proof
    assert proof.read_text() == report.proof
    run = subprocess.run([coba_exe(), "proof", "check", str(proof)], capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stdout + run.stderr


def _inconsistent_tree():
    d = coba.generate(1, robots=2, depth=1, min_branching=2, max_branching=2, or_share=0.0).to_dict()
    root = next(n for n in d["tree"]["nodes"] if n["id"] == d["tree"]["root"])
    first, second = root["children"][:2]
    root["constraints"] = [{"first": first, "second": second, "relation": ["b"]},
                           {"first": second, "second": first, "relation": ["b"]}]
    root.pop("point_constraints", None)
    return d


# --- Ctrl-C: KeyboardInterrupt ends a long call ---

def interrupt_after(seconds):
    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_ctrl_c_ends_a_long_solve():
    instance = coba.generate(HARD_SEED, **HARD)
    start = time.monotonic()
    interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        coba.solve(instance)  # no limit: minutes without the interrupt
    assert time.monotonic() - start < 10


def test_ctrl_c_ends_a_gap_study():
    def slow(instance):
        time.sleep(0.01)
        return None

    start = time.monotonic()
    interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        coba.gap_study(100000, seed=1, methods={"slow": slow}, jobs=2)
    assert time.monotonic() - start < 10


def test_ctrl_c_ends_a_gap_study_waiting_on_a_command():
    start = time.monotonic()
    interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        coba.gap_study(4, seed=1, methods={"hangs": "cmd:sleep 30"}, jobs=2)
    assert time.monotonic() - start < 10


def test_ctrl_c_ends_a_temporal_solve():
    network = coba.temporal.generate(1500, degree=11, seed=3)  # not solved within 3 s
    start = time.monotonic()
    interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        coba.temporal.solve(network)
    assert time.monotonic() - start < 10


def test_ctrl_c_ends_a_simulation():
    start = time.monotonic()
    interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        coba.sim.run(steps=10**6)  # about a minute without the interrupt
    assert time.monotonic() - start < 10


# --- coba.testing ---

@PROPERTY
@given(ct.instances(robots=(1, 5), nodes=(1, 12)))
def test_every_coba_allocation_is_valid_and_never_below_the_optimum(instance):
    assert instance.validate() == []
    result = coba.allocate(instance, "coba")
    if result.allocation is not None:
        ct.assert_valid(instance, result.allocation)
        assert ct.assert_gap_at_most(instance, result.allocation, gap=float("inf")) >= -1e-9


@PROPERTY
@given(st.data())
def test_allocations_of_agree_with_verify(data):
    instance = data.draw(ct.instances(robots=(2, 5), nodes=(3, 12), absent_share=0.0))
    strategy = ct.allocations_of(instance)
    if strategy.is_empty:
        return
    allocation = data.draw(strategy)
    report = coba.verify(instance, allocation)
    if report.valid:
        ct.assert_valid(instance, allocation)
    else:
        with pytest.raises(AssertionError, match="invalid"):
            ct.assert_valid(instance, allocation)


def test_instances_shrink_towards_small_ones():
    from hypothesis import find
    found = find(ct.instances(robots=(1, 8), nodes=(1, 25)), lambda i: len(i.to_dict()["robots"]) >= 3,
                 settings=settings(database=None, derandomize=True, max_examples=200))
    assert len(found.to_dict()["robots"]) == 3


def test_instances_options_are_checked():
    with pytest.raises(TypeError, match="unknown option"):
        ct.instances(nope=1)
    with pytest.raises(ValueError, match="above high"):
        ct.instances(robots=(5, 2))
    with pytest.raises(TypeError):
        ct.instances(robots="many")


def test_assert_gap_at_most():
    instance = coba.generate(3)
    optimum = coba.solve(instance)
    assert optimum.status == "optimal"
    assert ct.assert_gap_at_most(instance, optimum.allocation, gap=0.0) == pytest.approx(0.0, abs=1e-9)
    worse = None
    for method in ("greedy", "traderbots", "cobos", "coba"):
        r = coba.allocate(instance, method)
        if r.allocation is not None and r.cost > optimum.cost * 1.001:
            worse = r
    if worse is not None:
        with pytest.raises(AssertionError, match="above the proven optimum"):
            ct.assert_gap_at_most(instance, worse.allocation, gap=0.0)
    with pytest.raises(ValueError):
        ct.assert_gap_at_most(instance, optimum.allocation, gap=float("nan"))
    with pytest.raises(TypeError):
        ct.assert_valid(instance, 3)


# --- the type stubs name what the modules have ---

def stub_names(path):
    import ast
    tree = ast.parse(pathlib.Path(path).read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return {n for n in names if not n.startswith("_")}


@pytest.mark.parametrize("module, stub", [("coba._coba", "_coba.pyi"), ("coba.sim", "sim.pyi"),
                                          ("coba.temporal", "temporal.pyi")])
def test_the_stubs_name_everything(module, stub):
    import importlib
    mod = importlib.import_module(module)
    public = set(getattr(mod, "__all__", None) or
                 [n for n in dir(mod) if not n.startswith("_") and n not in ("sim", "temporal")])
    stubbed = stub_names(pathlib.Path(coba.__file__).parent / stub)
    helpers = {"Methods", "Config", "RelationLike"}  # type aliases of the stubs alone
    assert public - stubbed == set(), f"{module}: no stub for {sorted(public - stubbed)}"
    assert stubbed - public - helpers == set(), f"{stub}: stubs of nothing: {sorted(stubbed - public - helpers)}"
