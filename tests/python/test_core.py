"""The core API of the Python package (docs/python.md) against the bundled
examples and the `coba` command. Run by CTest (python_core), which sets
PYTHONPATH to the build tree's python/ and COBA_EXE to the built `coba`."""

import doctest
import json
import os
import pathlib
import subprocess

import pytest
from hypothesis import given, seed, settings
from hypothesis import strategies as st

import coba

ROOT = pathlib.Path(os.environ.get("COBA_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXAMPLES = ROOT / "data" / "examples"
INSTANCES = sorted(EXAMPLES.glob("*/instance.json"))
ALLOCATIONS = sorted(p for p in EXAMPLES.glob("*/*.json") if p.name != "instance.json")


def ids(paths):
    return [f"{p.parent.name}/{p.name}" for p in paths]


def coba_exe():
    exe = os.environ.get("COBA_EXE")
    if not exe:
        pytest.skip("COBA_EXE is not set (run through ctest -R python)")
    return exe


# --- load / dump round trips ---

def test_every_example_is_found():
    assert len(INSTANCES) >= 4 and len(ALLOCATIONS) >= 8


@pytest.mark.parametrize("path", INSTANCES, ids=ids(INSTANCES))
def test_instance_round_trip(path):
    instance = coba.Instance.load(str(path))
    assert instance.validate() == []
    d = instance.to_dict()
    again = coba.Instance.from_dict(d)
    assert again.to_dict() == d
    assert coba.Instance.from_json(instance.to_json()).to_dict() == d
    assert coba.Instance.from_json(path.read_text()).to_dict() == d


@pytest.mark.parametrize("path", ALLOCATIONS, ids=ids(ALLOCATIONS))
def test_allocation_round_trip(path):
    allocation = coba.Allocation.load(str(path))
    d = allocation.to_dict()
    assert coba.Allocation.from_dict(d).to_dict() == d
    assert coba.Allocation.from_json(allocation.to_json()).to_dict() == d
    assert coba.Allocation.from_json(path.read_text()).to_dict() == d


# --- verify agrees with `coba verify --json` ---

@pytest.mark.parametrize("path", ALLOCATIONS, ids=ids(ALLOCATIONS))
def test_verify_agrees_with_the_command(path):
    instance_path = path.parent / "instance.json"
    run = subprocess.run([coba_exe(), "verify", str(instance_path), str(path), "--json"],
                         capture_output=True, text=True, check=False)
    assert run.returncode in (0, 1), run.stderr
    (result,) = json.loads(run.stdout)["results"]
    report = coba.verify(coba.Instance.load(str(instance_path)), coba.Allocation.load(str(path)))
    assert report.valid == result["valid"] == (result["status"] == "valid")
    assert bool(report) == report.valid
    assert {v.rule for v in report.violations} == {v["rule"] for v in result["violations"]}
    assert report.computed_total_cost == result["computed_total_cost"]
    mine = report.to_dict()
    assert mine == {k: result[k] for k in mine}
    for v in report.violations:
        assert v.message and v.describe().startswith(f"{v.rule}: {v.message}")


def test_both_kinds_of_example_are_checked():
    reports = [coba.verify(coba.Instance.load(str(p.parent / "instance.json")), coba.Allocation.load(str(p)))
               for p in ALLOCATIONS]
    assert any(r.valid for r in reports) and any(not r.valid for r in reports)


def test_epsilon_is_checked():
    instance = coba.Instance.load(str(EXAMPLES / "disaster" / "instance.json"))
    allocation = coba.Allocation.load(str(EXAMPLES / "disaster" / "valid.json"))
    assert coba.verify(instance, allocation, epsilon=0.5).epsilon == 0.5
    with pytest.raises(ValueError, match="epsilon"):
        coba.verify(instance, allocation, epsilon=float("nan"))


# --- every exception path ---

def test_a_malformed_file_names_its_line(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{\n  "format": "coba-instance 1",\n  "name": \n}\n')
    with pytest.raises(coba.ParseError) as caught:
        coba.Instance.load(str(bad))
    error = caught.value
    assert isinstance(error, ValueError)
    assert error.line == 4 and error.source == str(bad) and error.pointer == ""
    assert str(error).startswith(f"{bad}:4:") and error.reason in str(error)


def test_a_repeated_key_names_its_pointer():
    d = json.loads((EXAMPLES / "disaster" / "instance.json").read_text())
    text = json.dumps(d).replace('"name":', '"name": "twice", "name":', 1)
    with pytest.raises(coba.ParseError) as caught:
        coba.Instance.from_json(text, source="twice.json")
    assert caught.value.source == "twice.json"
    assert caught.value.pointer.startswith("/")
    assert "name" in str(caught.value)


def test_a_wrong_shape_names_its_pointer():
    d = json.loads((EXAMPLES / "fig3" / "valid.json").read_text())
    d["awards"][0]["start"] = "soon"
    with pytest.raises(coba.ParseError) as caught:
        coba.Allocation.from_dict(d)
    assert caught.value.pointer == "/awards/0/start"
    assert caught.value.source == "<dict>"


def test_a_missing_file():
    with pytest.raises(coba.ParseError) as caught:
        coba.Allocation.load("/nonexistent/allocation.json")
    assert caught.value.source == "/nonexistent/allocation.json" and caught.value.line == 0


def meaningless():
    d = json.loads((EXAMPLES / "disaster" / "instance.json").read_text())
    d["auction"]["auctioneer"] = "nobody"
    d["types"][0]["speed"] = -1
    return coba.Instance.from_dict(d)


def test_a_meaningless_instance_lists_every_problem():
    instance = meaningless()
    problems = instance.validate()
    assert len(problems) >= 2
    assert all(p.pointer.startswith("/") and p.message for p in problems)
    assert {p.pointer for p in problems} >= {"/auction/auctioneer", "/types/0/speed"}
    allocation = coba.Allocation.load(str(EXAMPLES / "disaster" / "valid.json"))
    for call in (lambda: coba.verify(instance, allocation), lambda: coba.solve(instance),
                 lambda: coba.allocate(instance, "greedy")):
        with pytest.raises(coba.InvalidInstance) as caught:
            call()
        assert [p.describe() for p in caught.value.problems] == [p.describe() for p in problems]
        assert isinstance(caught.value, ValueError)
        assert str(caught.value).startswith(f"instance is not meaningful: {len(problems)} problems")


def test_bad_arguments_raise_value_error():
    instance = coba.Instance.load(str(EXAMPLES / "fig3" / "instance.json"))
    with pytest.raises(ValueError, match="unknown method"):
        coba.allocate(instance, "exact")
    with pytest.raises(ValueError, match="time_limit"):
        coba.solve(instance, time_limit=-1)


def test_generate_refuses_bad_options():
    with pytest.raises(ValueError, match="unknown option robts"):
        coba.generate(1, robts=3)
    with pytest.raises(ValueError, match="robots"):
        coba.generate(1, robots=0)
    with pytest.raises(ValueError, match="or_share"):
        coba.generate(1, or_share="many")
    assert "robots" in coba.generate_options() and "horizon" in coba.generate_options()


# --- solve, allocate, generate ---

@pytest.mark.parametrize("path", INSTANCES, ids=ids(INSTANCES))
def test_solve_and_allocate_pass_verify(path):
    instance = coba.Instance.load(str(path))
    exact = coba.solve(instance, time_limit=20)
    assert exact.status in ("optimal", "infeasible")
    assert exact.proven
    if exact.status == "optimal":
        report = coba.verify(instance, exact.allocation)
        assert report.valid, [v.describe() for v in report.violations]
        assert report.computed_total_cost == pytest.approx(exact.cost)
        assert exact.lower_bound <= exact.cost + 1e-6
    else:
        assert exact.allocation is None and exact.cost is None
    for method in ("coba", "greedy", "traderbots", "cobos"):
        result = coba.allocate(instance, method)
        assert result.method == method and not result.proven
        if result.status == "allocated":
            report = coba.verify(instance, result.allocation)
            assert report.valid, (method, [v.describe() for v in report.violations])
            assert exact.status == "optimal" and result.cost >= exact.cost - 1e-6
        else:
            assert result.status == "no-allocation" and result.reason


def test_generate_is_deterministic_and_valid():
    a = coba.generate(7, robots=3, max_nodes=10)
    assert a.validate() == []
    assert a.to_dict() == coba.generate(7, robots=3, max_nodes=10).to_dict()
    assert a.to_dict() != coba.generate(8, robots=3, max_nodes=10).to_dict()


def test_generate_equals_coba_gen(tmp_path):
    out = tmp_path / "gen.json"
    subprocess.run([coba_exe(), "gen", "--seed", "7", "--robots", "4", "--max-nodes", "12", "--or-share", "0.5",
                    "-o", str(out)], check=True, capture_output=True)
    mine = coba.generate(7, robots=4, max_nodes=12, or_share=0.5)
    assert mine.to_dict() == coba.Instance.load(str(out)).to_dict()


@settings(derandomize=True, max_examples=30, deadline=None)
@seed(18)
@given(seed_=st.integers(min_value=1, max_value=10**9), robots=st.integers(2, 4), max_nodes=st.integers(3, 10))
def test_coba_is_valid_and_never_below_the_optimum(seed_, robots, max_nodes):
    instance = coba.generate(seed_, robots=robots, max_nodes=max_nodes)
    exact = coba.solve(instance, time_limit=10)
    result = coba.allocate(instance, "coba")
    if result.status == "allocated":
        report = coba.verify(instance, result.allocation)
        assert report.valid, [v.describe() for v in report.violations]
        if exact.proven:
            assert exact.status == "optimal"
            assert result.cost >= exact.cost - 1e-6


# --- docs/python.md runs as written ---

def test_the_documentation_examples_run(monkeypatch):
    monkeypatch.chdir(ROOT)
    failures, tried = doctest.testfile(str(ROOT / "docs" / "python.md"), module_relative=False,
                                       optionflags=doctest.ELLIPSIS)
    assert tried > 0 and failures == 0
