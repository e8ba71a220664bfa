"""coba.temporal (docs/python.md) against the `coba temporal` and `coba proof`
commands on the bundled networks, hand-made networks with known answers, a
brute force, and every error path. Run by CTest (python_core)."""

import itertools
import json
import pickle

import pytest
from hypothesis import given, seed, settings
from hypothesis import strategies as st

import coba
from command import ROOT, cli
from coba import temporal

EXAMPLE = ROOT / "data" / "temporal" / "example.gqr"
ALLEN = temporal.ALLEN


def json_lines(text):
    return [json.loads(line) for line in text.splitlines() if line.strip()]


# --- an independent semantics: Allen's relations from endpoints ---

def allen_between(x, y):
    """The basic relation between intervals x = (a, b) and y = (c, d), a < b, c < d."""
    (a, b), (c, d) = x, y
    if b < c:
        return "<"
    if d < a:
        return ">"
    if b == c:
        return "m"
    if d == a:
        return "mi"
    if a == c:
        return "=" if b == d else ("s" if b < d else "si")
    if b == d:
        return "f" if a > c else "fi"
    if c < a and b < d:
        return "d"
    if a < c and d < b:
        return "di"
    return "o" if a < c else "oi"


def brute_force_consistent(n, labels):
    """Endpoints in 0..2n-1 (enough for any scenario of n intervals), interval by interval."""
    choices = [(lo, hi) for lo in range(2 * n) for hi in range(lo + 1, 2 * n)]
    placed = []

    def extend(k):
        if k == n:
            return True
        for e in choices:
            if all(allen_between(placed[i], e) in labels.get((i, k), ALLEN) for i in range(k)):
                placed.append(e)
                if extend(k + 1):
                    return True
                placed.pop()
        return False

    return extend(0)


def check_scenario(net, result):
    """The scenario: one basic relation per pair, within the label, realised by the endpoints."""
    assert result.status == "consistent"
    scenario, endpoints = result.scenario, result.endpoints
    assert len(scenario) == len(net) == len(endpoints)
    for i, j in itertools.permutations(range(len(net)), 2):
        (basic,) = scenario.relation(i, j)
        assert basic in net.relation(i, j)
        if not net.is_point(i) and not net.is_point(j):
            assert allen_between(endpoints[i], endpoints[j]) == basic


# --- hand-made networks with known answers ---

def test_an_inconsistent_triangle():
    net = temporal.Network(3, name="cycle")
    net.constrain(0, 1, "<")
    net.constrain(1, 2, "b")  # GQR's name for <
    assert net.constrain(2, 0, {"<", "m"})
    closed = temporal.pc(net)
    assert not closed.closed and closed.consistent is False and not closed
    assert closed.empty_pair is not None
    assert temporal.solve(net).status == "inconsistent"
    assert net.relation(0, 1) == {"<"} and net.relation(1, 0) == {">"}  # pc and solve work on copies


def test_a_consistent_triangle_and_its_scenario():
    net = temporal.Network(3)
    net.constrain(0, 1, "( m o )")
    net.constrain(1, 2, "d s f")
    net.constrain(0, 2, ["<", "m", "o", "d"])
    closed = temporal.pc(net)
    assert closed.closed and closed.consistent is None and closed.empty_pair is None
    assert closed.network.relation(0, 2) <= net.relation(0, 2)
    result = temporal.solve(net)
    check_scenario(net, result)
    assert result.certificate is None and result.reason == ""
    assert result.stats["nodes"] >= 0 and result.seconds >= 0


def test_constrain_narrows_and_reports_emptiness():
    net = temporal.Network(2)
    assert net.relation(0, 1) == frozenset(ALLEN)
    assert net.constrain(0, 1, "< m o")
    assert net[0, 1] == {"<", "m", "o"} and net.relation_text(1, 0) == "> oi mi"
    assert net.constrain(1, 0, "mi")
    assert net.relation(0, 1) == {"m"}
    assert not net.constrain(0, 1, ">")
    assert net.relation(0, 1) == frozenset()
    assert net.constraints() == [(0, 1, frozenset())]


def test_points_and_intervals():
    net = temporal.Network(3, points=[2], name="mixed")
    assert net.points == [2] and net.is_point(2) and not net.is_point(0)
    assert net.relation(2, 2) == {"="}
    assert net.relation(0, 2) == {">", "si", "di", "fi", "<"}
    net.constrain(2, 0, "d")  # the point lies within interval 0
    net.constrain(0, 1, "<")
    result = temporal.solve(net)
    assert result.status == "consistent"
    lo, hi = result.endpoints[2]
    assert lo == hi and result.endpoints[0][0] < lo < result.endpoints[0][1]
    assert result.scenario.relation(2, 1) == {"<"}


def test_round_trips_copy_and_pickle():
    (net, *_) = temporal.Network.load(str(EXAMPLE))
    assert temporal.Network.from_text(net.to_gqr())[0] == net
    assert temporal.Network.from_text(net.to_json())[0] == net
    again = pickle.loads(pickle.dumps(net))
    assert again == net and again.name == net.name == "rescue-mission" and again.points == [4]
    other = net.copy()
    other.constrain(0, 1, "<")
    assert other != net and net.relation(0, 1) == {"<", "m"}
    assert "rescue-mission" in repr(net)


# --- agreement with the command on the bundled networks ---

def test_pc_agrees_with_the_command():
    nets = temporal.Network.load(str(EXAMPLE))
    mine = [temporal.pc(n) for n in nets]
    theirs = json_lines(cli("temporal", "pc", "--json", EXAMPLE).stdout)
    assert len(theirs) == len(nets) >= 5
    for net, r, t in zip(nets, mine, theirs):
        assert t["name"] == net.name
        assert (r.closed, r.consistent) == (t["closed"], t["consistent"])
        assert (r.edges_processed, r.revisions) == (t["edges_processed"], t["revisions"])
    printed = cli("temporal", "pc", "--print", EXAMPLE).stdout
    closed_text = "".join(line + "\n" for line in printed.splitlines() if not line.startswith("#") or " #" in line)
    assert [n for n in temporal.Network.from_text(closed_text)] == [r.network for r in mine if r.closed]


def test_solve_agrees_with_the_command():
    nets = temporal.Network.load(str(EXAMPLE))
    theirs = json_lines(cli("temporal", "solve", "--json", EXAMPLE).stdout)
    assert len(theirs) == len(nets)
    statuses = set()
    for net, t in zip(nets, theirs):
        r = temporal.solve(net, time_limit=20)
        assert t["name"] == net.name and r.status == t["status"], net.name
        statuses.add(r.status)
        if r.status == "consistent":
            check_scenario(net, r)
    assert statuses == {"consistent", "inconsistent"}


@pytest.mark.parametrize("index", [0, 1, 2])
def test_certificates_equal_the_commands(tmp_path, index):
    net = temporal.Network.load(str(EXAMPLE))[index]
    one = tmp_path / "one.gqr"
    one.write_text(net.to_gqr())
    proof = tmp_path / "proof.txt"
    cli("temporal", "solve", "--threads", "1", "--proof", proof, one)
    mine = temporal.solve(net, certificate=True)
    assert mine.certificate == proof.read_text()
    assert temporal.proof_check(mine.certificate).valid
    assert temporal.proof_check_file(str(proof)).valid


def test_proof_check_accepts_and_the_command_agrees(tmp_path):
    for net in temporal.Network.load(str(EXAMPLE))[:3]:
        for result in (temporal.solve(net, certificate=True), temporal.pc(net, certificate=True)):
            if result.certificate is None:
                assert isinstance(result, temporal.PcResult) and result.closed
                continue
            report = temporal.proof_check(result.certificate)
            assert report and report.valid
            (verdict,) = report.proofs
            assert verdict.valid and verdict.error == "" and verdict.name == net.name
            assert verdict.claim == ("sat" if getattr(result, "status", "") == "consistent" else "unsat")
            path = tmp_path / "c.txt"
            path.write_text(result.certificate)
            assert "proof valid" in cli("proof", "check", path).stdout


def test_a_corrupted_certificate_is_rejected(tmp_path):
    (net,) = temporal.Network.from_text(EXAMPLE.read_text())[1:2]  # rescue-impossible
    refutation = temporal.solve(net, certificate=True)
    assert refutation.status == "inconsistent"
    lines = refutation.certificate.splitlines(keepends=True)
    revision = next(k for k, line in enumerate(lines) if line.startswith("r "))
    corrupted = "".join(lines[:revision] + lines[revision + 1:])
    report = temporal.proof_check(corrupted)
    assert not report.valid and not report.proofs[0].valid and report.proofs[0].error
    path = tmp_path / "bad.txt"
    path.write_text(corrupted)
    run = cli("proof", "check", path, check=False)
    assert run.returncode == 1 and "INVALID: " + report.proofs[0].error in run.stdout

    (sat,) = temporal.Network.from_text(EXAMPLE.read_text())[:1]
    model = temporal.solve(sat, certificate=True).certificate
    x_line = next(line for line in model.splitlines() if line.startswith("x 0 "))
    wrong = model.replace(x_line + "\n", "x 0 1000 1001\n")
    assert not temporal.proof_check(wrong).valid


def test_an_unreadable_certificate_raises_parse_error(tmp_path):
    with pytest.raises(coba.ParseError) as caught:
        temporal.proof_check("qcn-proof 1\nname x\nvars two\n", source="mine.txt")
    assert caught.value.source == "mine.txt" and caught.value.line == 3
    path = tmp_path / "garbled.txt"
    path.write_text("qcn-proof 1\nname x\nvars two\n")
    run = cli("proof", "check", path, check=False)
    assert run.returncode == 2
    assert run.stderr.strip() == "coba: " + str(caught.value).replace("mine.txt", str(path))
    with pytest.raises(coba.ParseError):
        temporal.proof_check_file("/nonexistent/proof.txt")


def test_generate_equals_coba_temporal_gen():
    for model in ("nebel", "planted"):
        mine = temporal.generate(12, degree=4, label_size=5.5, seed=3, model=model)
        theirs = cli("temporal", "gen", "--model", model, "-n", 12, "-d", 4, "-l", 5.5, "-s", 3).stdout
        assert mine.to_gqr() == theirs
    assert temporal.solve(temporal.generate(20, model="planted", seed=5)).status == "consistent"


def test_a_limit_stops_the_search():
    net = temporal.Network.load(str(EXAMPLE))[-1]  # nebel-n60: needs search
    result = temporal.solve(net, node_limit=1, local_search=False, certificate=True)
    assert result.status == "limit" and result.reason == "node limit reached"
    assert result.scenario is None and result.endpoints is None and result.certificate is None


# --- every error path ---

def test_bad_relation_text_raises_the_readers_message(tmp_path):
    bad = tmp_path / "bad.gqr"
    bad.write_text("1 #bad\n0 1 ( < x )\n.\n")
    run = cli("temporal", "pc", bad, check=False)
    assert run.returncode == 2
    net = temporal.Network(2)
    with pytest.raises(coba.ParseError) as caught:
        net.constrain(0, 1, "< x")
    assert isinstance(caught.value, ValueError)
    assert run.stderr.strip() == f"coba: {bad}:2: {caught.value}"
    assert caught.value.reason == str(caught.value)
    with pytest.raises(coba.ParseError, match='unknown relation "oo" between an interval and a point'):
        temporal.Network(2, points=[1]).constrain(0, 1, {"oo"})
    with pytest.raises(coba.ParseError, match="expected '\\)'"):
        net.constrain(0, 1, "( < m")
    with pytest.raises(coba.ParseError) as file_error:
        temporal.Network.load(str(bad))
    assert file_error.value.line == 2 and file_error.value.source == str(bad)
    assert net.relation(0, 1) == frozenset(ALLEN)  # nothing changed


def test_bad_indices_and_arguments():
    net = temporal.Network(3)
    with pytest.raises(IndexError, match="the second variable 3 is out of range: the network has variables 0..2"):
        net.constrain(0, 3, "<")
    with pytest.raises(IndexError, match="-1"):
        net.relation(-1, 0)
    with pytest.raises(IndexError):
        net[0, 7]
    with pytest.raises(ValueError, match="two distinct variables, found 1 and 1"):
        net.constrain(1, 1, "=")
    with pytest.raises(TypeError, match="relation"):
        net.constrain(0, 1, 5)
    with pytest.raises(TypeError, match="strings"):
        net.constrain(0, 1, ["<", 3])
    with pytest.raises(ValueError, match="n must be between 0 and"):
        temporal.Network(-1)
    with pytest.raises(IndexError, match="point 3"):
        temporal.Network(3, points=[3])
    for kwargs, message in (({"time_limit": 0}, "time_limit"), ({"node_limit": 0}, "node_limit"),
                            ({"threads": 3}, "threads"), ({"scope": "all"}, "scope")):
        with pytest.raises(ValueError, match=message):
            temporal.solve(net, **kwargs)
    with pytest.raises(ValueError, match="model"):
        temporal.generate(5, model="other")
    with pytest.raises(coba.ParseError) as caught:
        temporal.Network.load("/nonexistent/net.gqr")
    assert caught.value.source == "/nonexistent/net.gqr"
    with pytest.raises(coba.ParseError, match="no network found"):
        temporal.Network.from_text("% nothing\n")


# --- the property: solve's scenario satisfies every constraint; brute force agrees ---

@st.composite
def small_networks(draw):
    n = draw(st.integers(2, 4))
    labels = {}
    for i, j in itertools.combinations(range(n), 2):
        if draw(st.booleans()):
            labels[(i, j)] = frozenset(draw(st.sets(st.sampled_from(ALLEN), min_size=1, max_size=12)))
    return n, labels


@settings(derandomize=True, max_examples=60, deadline=None)
@seed(18)
@given(small_networks())
def test_solve_is_right_on_small_networks(network):
    n, labels = network
    net = temporal.Network(n)
    for (i, j), label in labels.items():
        net.constrain(i, j, label)
    result = temporal.solve(net, certificate=True)
    assert result.status in ("consistent", "inconsistent")
    assert (result.status == "consistent") == brute_force_consistent(n, labels)
    if result.status == "consistent":
        check_scenario(net, result)
    assert temporal.proof_check(result.certificate).valid
