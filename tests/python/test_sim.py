"""coba.sim (docs/python.md) against `coba sim --json` and the result files of
`coba sweep`, with short runs. Run by CTest (python_core)."""

import json
import pickle

import pytest

import coba
from command import ROOT, cli
from coba import sim

TABLE1 = ROOT / "data" / "paper" / "table1.json"
STEPS = 3000


def small_config():
    """Table 1 with more sites, so that a short run has some to finish."""
    config = sim.table1()
    config["arrivals"]["lambda"] = 40
    config["arrivals"]["period"] = 1000
    return config


def test_table1_is_the_default_and_the_bundled_file():
    config = sim.table1()
    assert config == sim.load_config(str(TABLE1))
    assert config["run"]["steps"] == 100000 and config["run"]["approach"] == "coba"
    assert json.loads(json.dumps(config)) == config


@pytest.mark.parametrize("approach", ["coba", "traderbots", "cobos"])
def test_run_equals_coba_sim_json(tmp_path, approach):
    config = small_config()
    path = tmp_path / "config.json"
    path.write_text(json.dumps(config))
    theirs = json.loads(cli("sim", "--json", "--config", path, "--seed", 7, "--steps", STEPS,
                            "--approach", approach).stdout)
    mine = sim.run(config, 7, steps=STEPS, approach=approach)
    assert mine == theirs
    assert mine["type"] == "run" and mine["seed"] == 7 and mine["approach"] == approach and mine["steps"] == STEPS
    assert mine["sites_issued"] > 0 and mine["nct"] + mine["nft"] + mine["open"] == mine["sites_issued"]
    assert mine["success_pct"] == pytest.approx(100 * mine["nct"] / mine["sites_issued"])
    assert mine["busy_bids"] > 0 and mine["stats"]["sites_open"] == mine["open"]  # busy robots bid (readings A4–A6)
    assert all(isinstance(mine[k], int) for k in ("seed", "nct", "nft", "open", "sites_issued", "candidate_absent"))
    assert all(isinstance(v, int) for k, v in mine["stats"].items() if k in ("nct", "nft", "sites_issued"))


def test_run_takes_the_configs_run_members():
    config = small_config()
    config["run"].update({"steps": 500, "seed": 3, "approach": "cobos"})
    mine = sim.run(config)
    assert mine == sim.run(small_config(), 3, steps=500, approach="cobos")
    assert mine["approach"] == "cobos" and mine["seed"] == 3
    assert sim.run(None, 2, steps=200) == sim.run(sim.table1(), 2, steps=200)


def test_an_invalid_config_raises_the_commands_messages(tmp_path):
    config = sim.table1()
    config["robot_types"]["TYPE2"]["speed"] = -1
    config["acquaintance"]["tau"] = 2
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(config))
    run = cli("sim", "--json", "--config", path, check=False)
    assert run.returncode == 2
    with pytest.raises(coba.InvalidConfig) as caught:
        sim.run(config)
    error = caught.value
    assert isinstance(error, ValueError) and error.source == "<dict>"
    assert {p.pointer for p in error.problems} >= {"/robot_types/TYPE2/speed", "/acquaintance/tau"}
    expected = run.stderr.strip().removeprefix("coba sim: ").replace(str(path), "<dict>")
    assert str(error) == expected and len(str(error).splitlines()) == len(error.problems) >= 2


def test_a_config_that_cannot_be_read_raises_parse_error(tmp_path):
    config = sim.table1()
    config["arrivals"]["lambda_"] = 1
    path = tmp_path / "unknown.json"
    path.write_text(json.dumps(config))
    run = cli("sim", "--config", path, check=False)
    with pytest.raises(coba.ParseError) as caught:
        sim.run(config)
    assert caught.value.pointer.startswith("/arrivals")
    assert run.stderr.strip() == "coba sim: " + str(caught.value).replace("<dict>", str(path))
    with pytest.raises(coba.ParseError):
        sim.load_config("/nonexistent/config.json")


def test_bad_overrides_raise_value_error():
    with pytest.raises(ValueError, match="steps must be between 0 and"):
        sim.run(None, 1, steps=-1)
    with pytest.raises(ValueError, match='expected coba, traderbots or cobos, not "greedy"'):
        sim.run(None, 1, steps=10, approach="greedy")
    with pytest.raises(coba.InvalidConfig, match="steps"):
        sim.run(None, 1, steps=10**9)  # λ × steps: too many sites
    with pytest.raises(TypeError, match="dict"):
        sim.run("table1.json")


# --- the sweep's building blocks ---

def test_figures_and_their_points():
    assert sim.figures() == [5, 6, 7, 8, 9]
    for number in sim.figures():
        f = sim.figure(number)
        assert f["number"] == number and f["points"] and f["approaches"]
        labels = [p["label"] for p in f["points"]]
        assert len(set(labels)) == len(labels)
        runs = sim.sweep_runs(number, 2)
        assert len(runs) == 2 * len(f["points"]) * len(f["approaches"])
        assert runs[0] == {"point": 0, "run": 0, "approach": f["approaches"][0]}
    assert sim.figure(9)["approaches"] == ["coba"] and sim.figure(6)["parameter"] == "lambda"
    assert pickle.loads(pickle.dumps(sim.figure(7))) == sim.figure(7)


def test_sweep_run_equals_the_result_files_of_coba_sweep(tmp_path):
    config = small_config()
    path = tmp_path / "config.json"
    path.write_text(json.dumps(config))
    out = tmp_path / "sweep"
    cli("sweep", "--figure", 9, "--runs", 2, "--steps", 800, "--seed", 5, "--config", path,
        "--out", out, "--no-plot", "--jobs", 2)
    files = sorted((out / "fig9" / "runs").glob("*.json"))
    runs = sim.sweep_runs(9, 2, config)
    assert len(files) == len(runs) > 0
    for r in runs:
        stored = json.loads((out / "fig9" / "runs" / f"p{r['point']}-{r['approach']}-r{r['run']}.json").read_text())
        assert sim.sweep_run(9, r["point"], r["run"], r["approach"], 800, 5, config) == stored


def test_sweep_run_defaults_and_errors():
    config = small_config()
    config["run"].update({"steps": 300, "seed": 4})
    mine = sim.sweep_run(5, 0, 1, "traderbots", config=config)
    assert mine == sim.sweep_run(5, 0, 1, "traderbots", steps=300, seed=4, config=config)
    assert mine["format"] == "coba-sweep-run 1" and len(mine["fingerprint"]) > 0
    assert mine["fingerprint"] != sim.sweep_run(5, 0, 1, "traderbots", steps=301, seed=4, config=config)["fingerprint"]
    with pytest.raises(ValueError, match="expected 5, 6, 7, 8, 9 or 'ablation', not 4"):
        sim.figure(4)
    with pytest.raises(ValueError, match="not 'fig5'"):
        sim.figure("fig5")
    with pytest.raises(IndexError, match="point 99 is out of range"):
        sim.sweep_run(5, 99, 0, "coba", steps=10)
    with pytest.raises(IndexError, match="run -1"):
        sim.sweep_run(5, 0, -1, "coba", steps=10)
    with pytest.raises(ValueError, match="figure 9 does not run cobos"):
        sim.sweep_run(9, 0, 0, "cobos", steps=10)
    with pytest.raises(ValueError, match="runs must be between 1 and"):
        sim.sweep_runs(5, 0)
    bad = sim.table1()
    bad["communication"]["mu2"] = 0
    with pytest.raises(coba.InvalidConfig, match="<dict>: at /communication/mu2: "):
        sim.figure(5, bad)


def test_a_point_out_of_range_names_it_as_coba_sweep_does(tmp_path):
    run = cli("sweep", "--figure", 6, "--steps", 10**9, "--runs", 1, "--out", tmp_path, "--no-plot", check=False)
    assert run.returncode == 2
    with pytest.raises(coba.InvalidConfig) as caught:
        sim.sweep_run(6, 0, 0, "coba", steps=10**9)
    assert caught.value.source == "the default config"
    assert run.stderr.strip() == "coba sweep: " + str(caught.value).splitlines()[0]


def test_sweep_equals_coba_sweep(tmp_path):
    cli("sweep", "--figure", "6,9", "--runs", "2", "--steps", "1500", "--out", tmp_path / "cli", "--no-plot")
    files = sim.sweep((6, 9), 2, steps=1500, out=tmp_path / "py")
    for number in (6, 9):
        expected = (tmp_path / "cli" / f"fig{number}.csv").read_text()
        assert files[number]["csv"] == expected
        assert (tmp_path / "py" / f"fig{number}.csv").read_text() == expected
        assert str(tmp_path / "py" / f"fig{number}.csv") in (tmp_path / "py" / f"fig{number}.gp").read_text()


def test_the_ablation_equals_coba_sweeps(tmp_path):
    f = sim.figure("ablation")
    assert f["name"] == "ablation" and f["number"] == 0 and f["parameter"] == "variant"
    assert [p["label"] for p in f["points"]][0] == "as read" and len(f["points"]) == 9
    cli("sweep", "--figures", "ablation,9", "--runs", "2", "--steps", "800", "--out", tmp_path / "cli", "--no-plot")
    files = sim.sweep(("ablation", 9), 2, steps=800, out=tmp_path / "py")
    assert list(files) == ["ablation", 9]
    assert [t["figure"] for t in sim.sweep_plan(["ablation"], 1)][:1] == ["ablation"]
    for name in ("ablation.csv", "ablation.md", "fig9.csv"):
        assert (tmp_path / "py" / name).read_text() == (tmp_path / "cli" / name).read_text()
    assert files["ablation"]["markdown"] == (tmp_path / "cli" / "ablation.md").read_text()
    assert "markdown" not in files[9]


def test_sweep_plan_and_figures_refuse_what_is_not_the_sweep():
    plan = sim.sweep_plan([9], 1, steps=300)
    assert [t["figure"] for t in plan] == [9] * len(plan)
    assert len({t["fingerprint"] for t in plan}) == len(plan)
    results = [sim.run_planned(t, steps=300) for t in plan]
    assert list(sim.sweep_figures([9], 1, results, steps=300)) == [9]
    with pytest.raises(ValueError, match="expected"):
        sim.sweep_figures([9], 1, results[:-1], steps=300)
    with pytest.raises(ValueError, match="fingerprint"):
        sim.sweep_figures([9], 1, results, steps=301)
    with pytest.raises(ValueError, match="twice"):
        sim.sweep_plan([9, 9], 1)
    with pytest.raises(ValueError, match="at least one"):
        sim.sweep_plan([], 1)
