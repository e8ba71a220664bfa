"""coba from Python: instances, allocations, the checker, the exact solver,
the heuristics and the gap study, temporal networks (coba.temporal) and the
simulation (coba.sim), the C++ doing the work (docs/python.md)."""

import os as _os

from coba import _coba
from coba._errors import InvalidConfig, InvalidInstance, NoAllocation, ParseError
from coba._files import write_text_atomically as _write_text_atomically
from coba._coba import (
    Allocation,
    CertificateReport,
    GapRow,
    GapStudy,
    GapSummary,
    Instance,
    Misbehaviour,
    Problem,
    Refutation,
    Report,
    Result,
    TreeCheck,
    Violation,
    allocate,
    gap_study,
    generate,
    generate_options,
    verify,
)
from coba import sim, temporal


def solve(instance, backend="bb", time_limit=None, proof=None, node_limit=None):
    """The exact solver (``coba solve``): a Result with status optimal |
    feasible | infeasible | limit. ``backend`` is "bb" (branch-and-bound) or
    "cbc" (the MILP by COIN-OR CBC). ``proof``: a path to write the
    certificate to (bb only; written atomically, and only when something was
    proven), or True to keep it in ``result.certificate`` alone."""
    result = _coba.solve(instance, backend, time_limit, node_limit, proof is not None and proof is not False)
    if proof not in (None, True, False) and result.certificate is not None:
        _write_text_atomically(proof, result.certificate)
    return result


def check(instance, choice_limit=100000, proof=None):
    """The task tree's temporal check (``coba check``): a TreeCheck with status
    consistent | inconsistent | unknown, the OR choice that works, or the
    refuted choices with their minimal cores. ``proof``: a path for the
    ``qcn-proof`` refutations when inconsistent (``coba proof check`` reads
    it), or True to keep them in ``check.proof``."""
    report = _coba.check(instance, choice_limit, proof is not None and proof is not False)
    if proof not in (None, True, False) and report.proof is not None:
        _write_text_atomically(proof, report.proof)
    return report


def proof_check(instance, certificate, epsilon=1e-6):
    """Checks a clearing certificate (from ``solve(..., proof=...)`` or
    ``coba solve --proof``) with the independent checker of proofs/, which
    shares no code with the solver. ``certificate`` is a path (str or
    PathLike) or the certificate's text (a str holding a line break)."""
    if isinstance(certificate, str) and "\n" in certificate:
        return _coba.check_certificate(instance, certificate, "<certificate>", epsilon)
    path = _os.fspath(certificate)
    with open(path, encoding="utf-8") as f:
        text = f.read()
    return _coba.check_certificate(instance, text, path, epsilon)


__all__ = [
    "Allocation",
    "CertificateReport",
    "GapRow",
    "GapStudy",
    "GapSummary",
    "Instance",
    "InvalidConfig",
    "InvalidInstance",
    "Misbehaviour",
    "NoAllocation",
    "ParseError",
    "Problem",
    "Refutation",
    "Report",
    "Result",
    "TreeCheck",
    "Violation",
    "allocate",
    "check",
    "gap_study",
    "generate",
    "generate_options",
    "proof_check",
    "sim",
    "solve",
    "temporal",
    "verify",
]
