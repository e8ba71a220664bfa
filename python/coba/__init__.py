"""coba from Python: instances, allocations, the checker, the exact solver and
the heuristics, temporal networks (coba.temporal) and the simulation
(coba.sim), the C++ doing the work (docs/python.md)."""

from coba._errors import InvalidConfig, InvalidInstance, ParseError
from coba._coba import (
    Allocation,
    Instance,
    Problem,
    Report,
    Result,
    Violation,
    allocate,
    generate,
    generate_options,
    solve,
    verify,
)
from coba import sim, temporal

__all__ = [
    "Allocation",
    "Instance",
    "InvalidConfig",
    "InvalidInstance",
    "ParseError",
    "Problem",
    "Report",
    "Result",
    "Violation",
    "allocate",
    "generate",
    "generate_options",
    "sim",
    "solve",
    "temporal",
    "verify",
]
