"""coba.temporal: qualitative temporal networks from Python (docs/python.md).

Networks of intervals (and time points) whose pairs carry sets of Allen's
basic relations, written as in GQR's files: ``"< m o"`` or ``"( b m o )"``
(``b``/``bi``/``eq`` are GQR's names for ``<``/``>``/``=``), or any iterable
of names. The C++ of ``coba temporal`` does the work:

- ``Network(n, points=(), name="")`` — n variables, every pair universal;
  ``Network.load(path)`` / ``Network.from_text(text)`` read every network of
  a GQR or JSON file; ``net.constrain(i, j, "b m o")``, ``net.relation(i, j)``
  (a frozenset of names), ``net.to_gqr()``.
- ``pc(net, certificate=False)`` — path consistency (``coba temporal pc``).
- ``solve(net, time_limit=None, *, certificate=False, ...)`` — decides
  consistency (``coba temporal solve``): status ``consistent``,
  ``inconsistent`` or ``limit``, the scenario, the endpoints, and on request
  the ``qcn-proof 1`` certificate ``--proof`` writes.
- ``proof_check(text)`` / ``proof_check_file(path)`` — proofs/' independent
  checker (``coba proof check``).
- ``generate(n, degree=9.5, label_size=6.5, seed=1, model="nebel")`` — a
  random network, as ``coba temporal gen`` writes it.

A relation name the reader does not know raises ``coba.ParseError`` with the
reader's message; a variable out of range raises ``IndexError``.
"""

from coba._coba.temporal import (
    Network,
    PcResult,
    ProofReport,
    ProofVerdict,
    SolveResult,
    generate,
    pc,
    proof_check,
    proof_check_file,
    solve,
)

#: Allen's 13 basic relations between two intervals, in coba's bit order.
ALLEN = ("=", "<", ">", "d", "di", "o", "oi", "m", "mi", "s", "si", "f", "fi")

__all__ = [
    "ALLEN",
    "Network",
    "PcResult",
    "ProofReport",
    "ProofVerdict",
    "SolveResult",
    "generate",
    "pc",
    "proof_check",
    "proof_check_file",
    "solve",
]

for _name in __all__[1:]:
    _item = globals()[_name]
    try:
        _item.__module__ = "coba.temporal"
    except (AttributeError, TypeError):
        pass
del _name, _item
