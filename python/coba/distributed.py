"""Gap studies and sweeps on Dask distributed (docs/distributed.md).

    import coba.distributed
    study = coba.distributed.gap_study(count=100_000, seed=1, chunk=1000)
    print(study.table())

With no client a LocalCluster of this machine is started (one single-threaded
worker process per core) and closed afterwards; give a
``distributed.Client("tcp://scheduler:8786")`` to run the same code on a
cluster. The instances are split into contiguous chunks, one task each; every
task runs the engine of ``coba gap`` on its chunk and returns it as a shard
(the format of ``coba gap --shard``), and the shards are merged as ``coba
merge`` merges them. So the result — rows in order, CSV, table, plot — is
the one ``coba.gap_study`` (and ``coba gap``) gives for the same seeds and
options, whatever the number of workers and the chunk size; only the seconds
differ. A task whose worker dies is run again by Dask, which changes nothing
either: a task is a pure function of its chunk.

The driver must be a module file whose work is under
``if __name__ == "__main__":`` (worker processes import it), and a Python
allocator given as a method must be importable by the workers (defined at a
module's top level, or picklable by cloudpickle).
"""

import contextlib
import math
import os

import coba
import coba.sim
from coba import _coba

__all__ = ["gap_study", "local_client", "sweep"]

DEFAULT_METHODS = ("coba", "greedy", "traderbots", "cobos")


@contextlib.contextmanager
def local_client(workers=None):
    """A Client of a LocalCluster on this machine: ``workers`` worker
    processes (default: one per core), one thread each, the HTTP port (dashboard,
    health checks) any free one, so that clusters side by side do not clash."""
    from distributed import Client, LocalCluster

    n = workers or os.cpu_count() or 1
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        with Client(cluster) as client:
            yield client


@contextlib.contextmanager
def _client_or_local(client):
    if client is not None:
        yield client
    else:
        with local_client() as made:
            yield made


def _gap_shard(index, of, count, seed, methods, options):
    """One task: shard `index` of `of` of the study, packed (the shard's
    document with its rows in a binary layout: a tenth of the JSON's cost)."""
    return _coba.gap_shard(index, of, count, seed, methods, packed=True, **options)


def gap_study(client=None, count=100, seed=1, methods=DEFAULT_METHODS, *, chunk=1000, instances=None, **options):
    """``coba.gap_study`` on a Dask cluster: the same arguments (but ``jobs``:
    a task uses one thread), and ``chunk``, the most instances per task.
    Returns the same coba.GapStudy (shrinking, if asked for, is done by the
    driver once the misbehaviours are known)."""
    if not isinstance(chunk, int) or isinstance(chunk, bool) or chunk < 1:
        raise ValueError("gap_study(): chunk must be an integer >= 1")
    if "jobs" in options or "first" in options or "last" in options:
        raise TypeError("gap_study(): jobs, first and last are the distributed runner's to choose")
    shrink = options.pop("shrink", False)
    shrink_options = {k: options.pop(k) for k in ("shrink_runs", "shrink_seconds") if k in options}
    if instances is not None:
        # Paths (the workers read them): str, as pickled to the workers.
        instances = [os.fspath(p) if isinstance(p, os.PathLike) else p for p in instances]
        options["instances"] = instances
    total = len(instances) if instances is not None else count
    if not isinstance(total, int) or total < 1:
        raise ValueError("gap_study(): count must be an integer >= 1")
    tasks = max(1, math.ceil(total / chunk))
    # Checked here, before any task is sent: a bad option fails once, not once per task.
    _coba.gap_shard(1, tasks, count, seed, methods, check_only=True, **options)
    from distributed import as_completed

    shards = [None] * tasks
    with _client_or_local(client) as dask:
        futures = {dask.submit(_gap_shard, k, tasks, count, seed, methods, options, pure=False): k
                   for k in range(1, tasks + 1)}
        # Each shard is read as it arrives, while the workers go on.
        for future in as_completed(futures):
            k = futures[future]
            shards[k - 1] = _coba.parse_gap_shard(future.result(), f"shard {k} of {tasks}")
    study = _coba.merge_gap_shards(shards, methods)
    if shrink and study.misbehaviours:
        study = _coba.shrink_gap_study(study, **shrink_options)
    return study


def sweep(client=None, figures=(5,), runs=20, *, steps=None, seed=None, config=None, out=None):
    """``coba.sim.sweep`` on a Dask cluster, one task per run (in the order of
    ``coba.sim.sweep_plan``): ``{figure: {"csv", "gnuplot"}}``, written to
    ``out`` when given — the files of ``coba sweep --out``, whatever the
    workers (every run is a pure function of its figure, point, approach,
    run index, steps and seed)."""
    figures = list(figures)
    plan = coba.sim.sweep_plan(figures, runs, steps=steps, seed=seed, config=config)  # checks every argument
    with _client_or_local(client) as dask:
        futures = [dask.submit(coba.sim.run_planned, task, steps, seed, config, pure=False) for task in plan]
        results = dask.gather(futures)
    folder = "" if out is None else os.fspath(out)
    files = coba.sim.sweep_figures(figures, runs, results, steps=steps, seed=seed, config=config, folder=folder)
    if out is not None:
        coba.sim.write_figures(files, out)
    return files
