"""coba.sim: the disaster-response simulation and the runs of the paper's
sweeps from Python (docs/python.md, docs/sim.md, docs/reproduction.md).

Configs are dicts of the config format of docs/sim.md (every member
optional, over Table 1's defaults; None: Table 1), and every result is a
dict, so all of it pickles for a distributed runner:

- ``run(config=None, seed=None, *, steps=None, approach=None)`` — one run:
  the object ``coba sim --json`` prints (``type``, ``approach``, ``seed``,
  ``steps``, ``sites_issued``, ``nct``, ``nft``, ``open``, ``success_pct``,
  ``mean_subnetworks``, ``auctions``, ``candidate_absent``,
  ``indirect_awards``, ``busy_bids``, ``stats``; docs/sim.md "Output").
- ``table1()`` — Table 1's config, every member; ``load_config(path)`` — a
  config file read as ``coba sim --config`` reads it.
- ``figures()``, ``figure(number, config=None)`` — a figure of §5.1: its
  ``parameter``, ``points`` (label, x, social entropy, config) and
  ``approaches``; every figure argument also takes ``"ablation"``, the
  ablation of issue 19 (its files ``ablation.csv``, ``ablation.gp`` and the
  table ``ablation.md``, the ``markdown`` of its ``sweep_figures`` entry).
- ``sweep_runs(figure, runs, config=None)`` — every run of a figure, in
  ``coba sweep``'s order; ``sweep_run(figure, point, run, approach,
  steps=None, seed=None, config=None)`` — one of them: the members of its
  ``coba sweep`` result file (``figN/runs/p<point>-<approach>-r<run>.json``),
  its fingerprint included.
- ``sweep_plan(figures, runs, *, steps=None, seed=None, config=None)`` —
  every run of a sweep of several figures in ``coba sweep``'s order, with
  figure, point, run, approach and fingerprint; ``sweep_figures(figures,
  runs, results, ...)`` — each figure's CSV and gnuplot script from the
  results of those runs (in plan order): the files ``coba sweep --out``
  writes. ``sweep(figures, runs, ...)`` runs a whole sweep in this process;
  ``coba.distributed.sweep`` runs it on Dask, with the same result.

A config that cannot be read raises ``coba.ParseError``; values out of range
raise ``coba.InvalidConfig`` with the messages ``coba sim`` prints (JSON
pointers); other bad arguments ``ValueError`` or ``IndexError``.
"""

import os

from coba._coba.sim import (figure, figures, load_config, run, sweep_figures, sweep_plan, sweep_run, sweep_runs,
                            table1)
from coba._files import write_text_atomically

__all__ = ["figure", "figures", "load_config", "run", "run_planned", "sweep", "sweep_figures", "sweep_plan", "sweep_run",
           "sweep_runs", "table1", "write_figures"]


def run_planned(task, steps=None, seed=None, config=None):
    """One run of sweep_plan() (its dict): the members of its result file."""
    return sweep_run(task["figure"], task["point"], task["run"], task["approach"], steps=steps, seed=seed, config=config)


def write_figures(files, out):
    """Writes each figure's figN.csv and figN.gp into the folder `out`
    (created if missing), atomically, as ``coba sweep --out`` does (the
    ablation's ablation.csv, ablation.gp and its table ablation.md)."""
    os.makedirs(out, exist_ok=True)
    for number, f in files.items():
        stem = f"fig{number}" if isinstance(number, int) else number
        write_text_atomically(os.path.join(out, f"{stem}.csv"), f["csv"])
        write_text_atomically(os.path.join(out, f"{stem}.gp"), f["gnuplot"])
        if "markdown" in f:
            write_text_atomically(os.path.join(out, f"{stem}.md"), f["markdown"])


def sweep(figures=(5,), runs=20, *, steps=None, seed=None, config=None, out=None):
    """A sweep (``coba sweep --figure ... --runs ...``) in this process, one run
    after another: ``{figure: {"csv": text, "gnuplot": text}}``, also written
    to the folder ``out`` (figN.csv, figN.gp; draw a PNG with ``gnuplot
    figN.gp``) when given. The CSVs are those of ``coba sweep`` for the same
    figures, runs, steps, seed and config."""
    figures = list(figures)
    plan = sweep_plan(figures, runs, steps=steps, seed=seed, config=config)
    results = [run_planned(task, steps, seed, config) for task in plan]
    files = sweep_figures(figures, runs, results, steps=steps, seed=seed, config=config,
                           folder="" if out is None else os.fspath(out))
    if out is not None:
        write_figures(files, out)
    return files
