"""coba from Python: instances, allocations, the checker, the exact solver and
the heuristics, the C++ doing the work (docs/python.md)."""

from coba._errors import InvalidInstance, ParseError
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

__all__ = [
    "Allocation",
    "Instance",
    "InvalidInstance",
    "ParseError",
    "Problem",
    "Report",
    "Result",
    "Violation",
    "allocate",
    "generate",
    "generate_options",
    "solve",
    "verify",
]
