# Type stubs of the extension module (python/src/module.cpp); docs/python.md.
# Every attribute is read-only (a property of the C++ object).
from typing import Any, Optional, Self

class Problem:
    pointer: str
    message: str
    def describe(self) -> str: ...

class _Document:
    """What Instance and Allocation share: reading and writing the document."""
    @classmethod
    def load(cls, path: str) -> Self: ...
    @classmethod
    def from_json(cls, text: str, source: str = "<string>") -> Self: ...
    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Self: ...
    def to_json(self) -> str: ...
    def to_dict(self) -> dict[str, Any]: ...

class Instance(_Document):
    def validate(self) -> list[Problem]: ...
    name: str
    bids_from_model: bool
    reserves_from_model: bool

class Allocation(_Document):
    total_cost: Optional[float]
    method: str
    def __len__(self) -> int: ...

class Violation:
    rule: str
    nodes: list[str]
    robots: list[str]
    awards: list[int]
    points: list[float]
    message: str
    hint: str
    def describe(self) -> str: ...

class Report:
    valid: bool
    violations: list[Violation]
    computed_total_cost: Optional[float]
    epsilon: float
    def to_dict(self) -> dict[str, Any]: ...
    def __bool__(self) -> bool: ...

class Result:
    method: str
    status: str
    allocation: Optional[Allocation]
    cost: Optional[float]
    lower_bound: float
    proven: bool
    reason: str
    seconds: float

def verify(instance: Instance, allocation: Allocation, epsilon: float = 1e-6) -> Report: ...
def solve(instance: Instance, time_limit: Optional[float] = None) -> Result: ...
def allocate(instance: Instance, method: str = "coba") -> Result: ...
def generate(seed: int, **options: float) -> Instance: ...
def generate_options() -> list[str]: ...

# --- The submodules _coba.temporal and _coba.sim ---------------------------
# Their stubs are coba/temporal.pyi and coba/sim.pyi (the stubs of the
# modules that re-export them, which is where editors look them up).
