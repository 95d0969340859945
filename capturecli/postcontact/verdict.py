"""A proven "no solution" and what to change: the records every infeasible verdict carries."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Diagnosis:
    """What makes the problem infeasible: a one-sentence message, detail lines, and the numbers."""

    message: str
    details: list[str]
    numbers: dict[str, float | None] = field(default_factory=dict)


class CertifiedInfeasible(Exception):
    """The problem has no solution, proven (or, for pre-checks, evident); carries the diagnosis and the
    certificate (what proves it)."""

    def __init__(self, diagnosis: Diagnosis, certificate: str) -> None:
        super().__init__(diagnosis.message)
        self.diagnosis = diagnosis
        self.certificate = certificate
