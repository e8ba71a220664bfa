"""coba.distributed on a real Dask LocalCluster of 2 worker processes
(docs/distributed.md): the results equal a single-process run and `coba gap`,
whatever the chunk size, also when a worker is killed partway. Run by CTest
(python_distributed)."""

import os
import pathlib
import subprocess
import sys

import pytest

import coba
from command import coba_exe, without_seconds
import coba.distributed as cd

HERE = pathlib.Path(__file__).resolve().parent
# The workers import this folder's helper module (distributed_methods.py).
os.environ["PYTHONPATH"] = os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")])
sys.path.insert(0, str(HERE))
import distributed_methods  # noqa: E402




def table_without_timings(study):
    # ms_median and ms_mean are the 10th and 11th columns.
    return [line.split()[:9] + line.split()[11:] for line in study.table().splitlines()]


@pytest.fixture(scope="module")
def client():
    with cd.local_client(2) as c:
        yield c


def test_a_2000_instance_study_equals_coba_gap(client, tmp_path):
    out = tmp_path / "gap.csv"
    run = subprocess.run([coba_exe(), "gap", "--count", "2000", "--seed", "7", "--csv", str(out)],
                         capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
    study = cd.gap_study(client, 2000, seed=7, chunk=150)
    assert without_seconds(study.csv()) == without_seconds(out.read_text())
    assert study.instances == 2000 and not study.unreadable


@pytest.mark.parametrize("chunk", [1, 7, 64, 5000])
def test_the_chunk_size_changes_nothing(client, chunk):
    methods = {"coba": None, "mine": distributed_methods.greedy_in_python}
    single = coba.gap_study(120, seed=3, methods=methods, options={"robots": 4})
    study = cd.gap_study(client, 120, seed=3, methods=methods, chunk=chunk, options={"robots": 4})
    assert without_seconds(study.csv()) == without_seconds(single.csv())
    assert table_without_timings(study) == table_without_timings(single)
    assert [s.gaps for s in study.summary] == [s.gaps for s in single.summary]


def test_files_are_studied_on_the_workers(client, tmp_path):
    paths = []
    for seed in range(1, 11):
        p = tmp_path / f"i{seed:02}.json"
        p.write_text(coba.generate(seed).to_json())
        paths.append(p)
    (tmp_path / "broken.json").write_text("{\n")
    paths.append(tmp_path / "broken.json")
    single = coba.gap_study(methods=["coba"], instances=paths)
    study = cd.gap_study(client, methods=["coba"], instances=paths, chunk=3)
    assert without_seconds(study.csv()) == without_seconds(single.csv())
    assert study.unreadable == single.unreadable and len(study.unreadable) == 1


def test_misbehaviours_are_found_and_shrunk_by_the_driver(client):
    methods = {"truncating": distributed_methods.truncating}
    study = cd.gap_study(client, 30, seed=1, methods=methods, chunk=4, shrink=True, shrink_runs=60)
    single = coba.gap_study(30, seed=1, methods=methods)
    assert [m.key for m in study.misbehaviours] == [m.key for m in single.misbehaviours]
    assert study.misbehaviours and all(m.shrunk is not None and m.shrunk.validate() == [] for m in study.misbehaviours)


def test_bad_arguments_fail_before_any_task(client):
    with pytest.raises(ValueError, match="unknown method"):
        cd.gap_study(client, 10, methods=["nope"])
    with pytest.raises(ValueError, match="chunk"):
        cd.gap_study(client, 10, chunk=0)
    with pytest.raises(TypeError, match="jobs"):
        cd.gap_study(client, 10, jobs=2)
    with pytest.raises(ValueError, match="paths"):
        cd.gap_study(client, methods=["coba"], instances=[coba.generate(1)])


def test_a_worker_killed_partway_changes_nothing(tmp_path):
    """A 2,000-instance study during which one worker process dies (SIGKILL,
    sent by a method to its own process on one instance, once): Dask reruns
    the lost task, and the CSV still equals `coba gap`'s and the single run's."""
    out = tmp_path / "gap.csv"
    run = subprocess.run([coba_exe(), "gap", "--count", "2000", "--seed", "7", "--csv", str(out)],
                         capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
    marker = tmp_path / "killed"
    victim = coba.generate(7 + 1234).name
    os.environ.update(COBA_TEST_KILL_MARKER=str(marker), COBA_TEST_KILL_INSTANCE=victim)
    methods = {"coba": None, "greedy": None, "traderbots": None, "cobos": None,
               "killer": distributed_methods.kills_its_worker_once}
    try:
        with cd.local_client(2) as c:  # a cluster of its own: the environment reaches its workers
            study = cd.gap_study(c, 2000, seed=7, methods=methods, chunk=100)
    finally:
        del os.environ["COBA_TEST_KILL_MARKER"], os.environ["COBA_TEST_KILL_INSTANCE"]
    assert marker.exists(), "no worker was killed"
    rows = study.csv().splitlines()
    builtin = [line for line in rows if line.split(",")[2] != "killer"]
    assert without_seconds("\n".join(builtin)) == without_seconds(out.read_text())
    single = coba.gap_study(2000, seed=7, methods=methods)  # the marker is there: nothing is killed now
    assert without_seconds(study.csv()) == without_seconds(single.csv())


def test_a_sweep_on_the_workers_equals_coba_sweep(client, tmp_path):
    run = subprocess.run([coba_exe(), "sweep", "--figure", "9", "--runs", "2", "--steps", "1500", "--out",
                          str(tmp_path / "cli"), "--no-plot"], capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
    files = cd.sweep(client, figures=[9], runs=2, steps=1500, out=tmp_path / "dask")
    assert files[9]["csv"] == (tmp_path / "cli" / "fig9.csv").read_text()
    assert (tmp_path / "dask" / "fig9.csv").read_text() == files[9]["csv"]
