"""coba.sim: the disaster-response simulation and the runs of the paper's
sweeps from Python (docs/python.md, docs/sim.md, docs/reproduction.md).

Configs are dicts of the config format of docs/sim.md (every member
optional, over Table 1's defaults; None: Table 1), and every result is a
dict, so all of it pickles for a distributed runner:

- ``run(config=None, seed=None, *, steps=None, approach=None)`` — one run:
  the object ``coba sim --json`` prints (``approach``, ``seed``, ``stats``).
- ``table1()`` — Table 1's config, every member; ``load_config(path)`` — a
  config file read as ``coba sim --config`` reads it.
- ``figures()``, ``figure(number, config=None)`` — a figure of §5.1: its
  ``parameter``, ``points`` (label, x, social entropy, config) and
  ``approaches``.
- ``sweep_runs(figure, runs, config=None)`` — every run of a figure, in
  ``coba sweep``'s order; ``sweep_run(figure, point, run, approach,
  steps=None, seed=None, config=None)`` — one of them: the members of its
  ``coba sweep`` result file (``figN/runs/p<point>-<approach>-r<run>.json``),
  its fingerprint included.

A config that cannot be read raises ``coba.ParseError``; values out of range
raise ``coba.InvalidConfig`` with the messages ``coba sim`` prints (JSON
pointers); other bad arguments ``ValueError`` or ``IndexError``.
"""

from coba._coba.sim import figure, figures, load_config, run, sweep_run, sweep_runs, table1

__all__ = ["figure", "figures", "load_config", "run", "sweep_run", "sweep_runs", "table1"]
