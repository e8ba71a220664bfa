# Type stubs of coba.temporal (python/src/temporal.cpp, re-exported by
# temporal.py); docs/python.md "coba.temporal". Results are read-only.
from collections.abc import Iterable
from typing import Any, Optional, Union

#: A relation: GQR text ("b m o", "( < m o )") or an iterable of names.
RelationLike = Union[str, Iterable[str]]

ALLEN: tuple[str, ...]

class Network:
    def __init__(self, n: int, points: Iterable[int] = (), name: str = "") -> None: ...
    @staticmethod
    def load(path: str) -> list[Network]: ...
    @staticmethod
    def from_text(text: str, source: str = "<string>") -> list[Network]: ...
    def constrain(self, i: int, j: int, relation: RelationLike) -> bool: ...
    def relation(self, i: int, j: int) -> frozenset[str]: ...
    def relation_text(self, i: int, j: int) -> str: ...
    def __getitem__(self, ij: tuple[int, int]) -> frozenset[str]: ...
    def constraints(self) -> list[tuple[int, int, frozenset[str]]]: ...
    def is_point(self, v: int) -> bool: ...
    @property
    def points(self) -> list[int]: ...
    @property
    def size(self) -> int: ...
    name: str
    def to_gqr(self) -> str: ...
    def to_json(self) -> str: ...
    def copy(self) -> Network: ...
    def __len__(self) -> int: ...
    def __eq__(self, other: object) -> bool: ...

class PcResult:
    closed: bool
    consistent: Optional[bool]  # False: refuted; None: closed (undecided)
    network: Network
    empty_pair: Optional[tuple[int, int]]
    certificate: Optional[str]
    edges_processed: int
    revisions: int
    seconds: float
    def __bool__(self) -> bool: ...

class SolveResult:
    status: str  # "consistent" | "inconsistent" | "limit"
    scenario: Optional[Network]
    endpoints: Optional[list[tuple[int, int]]]
    certificate: Optional[str]
    reason: str
    stats: dict[str, Any]
    seconds: float

class ProofVerdict:
    name: str
    claim: str  # "sat" | "unsat"
    valid: bool
    error: str
    line: int
    revisions: int
    splits: int
    branches: int
    nogoods: int

class ProofReport:
    proofs: list[ProofVerdict]
    valid: bool
    def __bool__(self) -> bool: ...

def pc(network: Network, certificate: bool = False) -> PcResult: ...
def solve(network: Network, time_limit: Optional[float] = None, *, node_limit: Optional[int] = None,
          certificate: bool = False, threads: int = 1, local_search: bool = True, restarts: bool = True,
          nogoods: bool = True, scope: str = "chordal") -> SolveResult: ...
def proof_check(certificate: str, source: str = "<certificate>") -> ProofReport: ...
def proof_check_file(path: str) -> ProofReport: ...
def generate(n: int, *, degree: float = 9.5, label_size: float = 6.5, seed: int = 1,
             model: str = "nebel") -> Network: ...
