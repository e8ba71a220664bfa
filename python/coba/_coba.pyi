# Type stubs of the extension module (python/src/module.cpp); docs/python.md.
# Every attribute is read-only (a property of the C++ object).
from typing import Any, Callable, Iterable, Mapping, Optional, Self, Sequence, Union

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
    explanation: str
    certificate: Optional[str]
    seconds: float

class Refutation:
    choices: list[tuple[str, str]]
    core: list[str]
    explanation: str

class TreeCheck:
    status: str
    choice: dict[str, str]
    refutations: list[Refutation]
    reason: str
    proof: Optional[str]
    stats: dict[str, float]
    def __bool__(self) -> bool: ...

class CertificateReport:
    readable: bool
    error: str
    valid: bool
    claim: str
    cost: float
    failure: str
    failure_line: int
    nodes: int
    def __bool__(self) -> bool: ...

class GapRow:
    instance: str
    seed: int
    method: str
    outcome: str
    cost: Optional[float]
    optimum: Optional[float]
    lower_bound: Optional[float]
    gap: Optional[float]
    gap_at_most: Optional[float]
    tie: bool
    reason: Optional[str]
    uses_indirect: bool
    rescued_by_indirect: bool
    detail: str
    seconds: float
    allocation: Optional[Allocation]
    def to_dict(self) -> dict[str, Any]: ...

class GapSummary:
    method: str
    instances: int
    with_optimum: int
    allocated_with_optimum: int
    ties: int
    gaps: list[float]
    gaps_at_most: list[float]
    seconds: list[float]
    valid: int
    candidate_absent: int
    robot_conflict: int
    temporal: int
    limit: int
    other_reason: int
    invalid: int
    below: int
    malformed: int
    crashed: int
    timed_out: int
    out_of_memory: int
    rescued: int
    def gap_quantile(self, q: float) -> Optional[float]: ...

class Misbehaviour:
    key: str
    seed: int
    method: str
    outcome: str
    what: str
    instance: Instance
    shrunk: Optional[Instance]

class GapStudy:
    rows: list[GapRow]
    summary: list[GapSummary]
    methods: list[str]
    unreadable: list[str]
    instances: int
    exact_optimal: int
    exact_unallocatable: int
    exact_limit: int
    misbehaviours: list[Misbehaviour]
    def table(self) -> str: ...
    def csv(self) -> str: ...
    def svg(self, title: str = "Optimality gap") -> str: ...

# A method of a gap study: a built-in name or "NAME=cmd:COMMAND" in a list; in
# a dict, name -> a function of an Instance (an Allocation, an allocation
# dict or None), "cmd:COMMAND", or None (the built-in of that name).
Methods = Union[Sequence[str], Mapping[str, Union[Callable[[Instance], Any], str, None]]]

def gap_study(count: int = 100, seed: int = 1, methods: Methods = ..., *, instances: Optional[Iterable[Any]] = None,
              options: dict[str, float] = ..., time_limit: float = 0.0, method_time_limit: float = 60.0,
              method_memory: str = "", jobs: int = 1, shrink: bool = False, shrink_runs: int = 500,
              shrink_seconds: float = 60.0) -> GapStudy: ...
def gap_shard(index: int, of: int, count: int = 100, seed: int = 1, methods: Methods = ..., *,
              instances: Optional[Iterable[Any]] = None, options: dict[str, float] = ..., time_limit: float = 0.0,
              method_time_limit: float = 60.0, method_memory: str = "", jobs: int = 1,
              check_only: bool = False, packed: bool = False) -> Union[str, bytes]: ...
class GapShard:
    index: int
    of: int
    rows: int

def parse_gap_shard(data: Union[str, bytes], source: str = "<shard>") -> GapShard: ...
def merge_gap_shards(shards: list[Union[str, bytes, GapShard]], methods: Methods = ...) -> GapStudy: ...
def shrink_gap_study(study: GapStudy, shrink_runs: int = 500, shrink_seconds: float = 60.0,
                     method_time_limit: float = 60.0) -> GapStudy: ...
def shard_range(count: int, index: int, of: int) -> tuple[int, int]: ...
def check(instance: Instance, choice_limit: int = 100000, proof: bool = False) -> TreeCheck: ...
def check_certificate(instance: Instance, text: str, source: str = "<certificate>",
                      epsilon: float = 1e-6) -> CertificateReport: ...

def verify(instance: Instance, allocation: Allocation, epsilon: float = 1e-6) -> Report: ...
# coba.solve (coba/__init__.py) wraps this one: proof=PATH is written there.
def solve(instance: Instance, backend: str = "bb", time_limit: Optional[float] = None,
          node_limit: Optional[int] = None, certificate: bool = False) -> Result: ...
def allocate(instance: Instance, method: str = "coba") -> Result: ...
def generate(seed: int, **options: float) -> Instance: ...
def generate_options() -> list[str]: ...

# --- The submodules _coba.temporal and _coba.sim ---------------------------
# Their stubs are coba/temporal.pyi and coba/sim.pyi (the stubs of the
# modules that re-export them, which is where editors look them up).
