"""coba.distributed on a real Dask LocalCluster of 2 worker processes
(docs/distributed.md): the results equal a single-process run and `coba gap`,
whatever the chunk size, also when a worker is killed partway. Run by CTest
(python_distributed)."""

import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

import pytest

import coba
from command import EXAMPLES, coba_exe, without_seconds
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


def test_a_worker_killed_partway_changes_nothing():
    methods = {"coba": None, "slow": distributed_methods.slow_greedy}
    single = coba.gap_study(400, seed=11, methods=methods)
    with cd.local_client(2) as c:
        pids = list(c.run(os.getpid).values())
        assert len(pids) == 2
        done = threading.Event()
        killed = []

        def kill_one():
            time.sleep(1.0)  # the study takes about 2 s per worker (slow_greedy sleeps)
            if not done.is_set():
                os.kill(pids[0], signal.SIGKILL)
                killed.append(pids[0])

        killer = threading.Thread(target=kill_one)
        killer.start()
        study = cd.gap_study(c, 400, seed=11, methods=methods, chunk=10)
        done.set()
        killer.join()
    assert killed, "the study ended before a worker could be killed"
    assert without_seconds(study.csv()) == without_seconds(single.csv())


def test_a_sweep_on_the_workers_equals_coba_sweep(client, tmp_path):
    run = subprocess.run([coba_exe(), "sweep", "--figure", "9", "--runs", "2", "--steps", "1500", "--out",
                          str(tmp_path / "cli"), "--no-plot"], capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
    files = cd.sweep(client, figures=[9], runs=2, steps=1500, out=tmp_path / "dask")
    assert files[9]["csv"] == (tmp_path / "cli" / "fig9.csv").read_text()
    assert (tmp_path / "dask" / "fig9.csv").read_text() == files[9]["csv"]
