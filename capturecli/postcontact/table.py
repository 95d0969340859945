"""The paper-reproduction table: optimal vs naive for each scenario, and the V-B (Fig 8) findings.

Each scenario is solved by both methods; rows give peak force and the integral of squared force. When the
gravity-free V-B cases are among the inputs (recognised by their numbers: gravity off, force limit and
position limit), the seven cases are compared with what the paper says about them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from capturecli.errors import CaptureError
from capturecli.postcontact.stage import PostcontactInfeasible, optimise_postcontact
from capturecli.scenario import Scenario
from capturecli.spatial import Array

PAPER_VB = {  # (force limit N, state limit m) -> what section V-B says
    (10.0, 1.0): "no feasible solution",
    (11.0, 1.0): "(not discussed in the text)",
    (15.0, 1.0): "valid solution, different from 20 N",
    (20.0, 1.0): "valid solution",
    (30.0, 1.0): "identical to 20 N: the largest force needed is 16.66 N",
    (30.0, 0.6): "valid; a tighter state limit needs more force",
    (30.0, 0.4): "no valid solution",
}
SAME_TRAJECTORY_M = 1e-4  # two optima "identical": knot poses within 0.1 mm
SAME_COST_REL = 1e-4


@dataclass
class MethodOutcome:
    status: str  # solved / computed / infeasible / failed
    peak_force_n: float | None = None
    peak_component_n: float | None = None
    cost_n2s: float | None = None
    squeeze_force_n: float | None = None
    solve_time_s: float | None = None
    iterations: int | None = None
    note: str = ""
    knots_x: Array | None = None


@dataclass
class Row:
    scenario: Scenario
    optimal: MethodOutcome
    naive: MethodOutcome

    @property
    def force_limit_n(self) -> float:
        pc = self.scenario.postcontact.wrench_limits
        return float(max(abs(v) for v in pc.min[:3] + pc.max[:3]))

    @property
    def state_limit_m(self) -> float:
        return float(max(v for v in self.scenario.postcontact.state_limits.x_max[:3] if v is not None))

    @property
    def speed_m_s(self) -> float:
        from capturecli.scenario.env import object_state_at_contact_end

        return float(np.linalg.norm(object_state_at_contact_end(self.scenario)[1][:3]))


@dataclass
class Finding:
    case: str
    paper: str
    here: str
    reproduced: str  # "yes" / "no" / "n/a"


@dataclass
class ReproductionTable:
    rows: list[Row]
    findings: list[Finding] = field(default_factory=list)


def _outcome(s: Scenario, method: str) -> MethodOutcome:
    try:
        r = optimise_postcontact(s, method)  # type: ignore[arg-type]
    except PostcontactInfeasible as e:
        return MethodOutcome("infeasible", note=e.details[0] if e.details else "")
    except CaptureError as e:
        return MethodOutcome("failed", note=e.message)
    sm = r.summary
    return MethodOutcome(sm["status"], sm["peak_force_n"], sm["peak_component_n"], sm["cost_n2s"],
                         sm["squeeze_force_n"], sm.get("solve_time_s"), sm.get("iterations"), knots_x=r.knots.x)


def build_table(scenarios: Sequence[Scenario], on_done: Callable[[str], None] | None = None) -> ReproductionTable:
    """Solve every scenario by both methods and evaluate the V-B findings."""
    rows = []
    for s in scenarios:
        rows.append(Row(s, _outcome(s, "optimal"), _outcome(s, "naive")))
        if on_done:
            on_done(s.name)
    return ReproductionTable(rows, vb_findings(rows))


def _vb_key(row: Row) -> tuple[float, float] | None:
    if row.scenario.postcontact.gravity:
        return None
    key = (round(row.force_limit_n, 6), round(row.state_limit_m, 6))
    return key if key in PAPER_VB else None


def vb_findings(rows: Sequence[Row]) -> list[Finding]:
    """Compare the gravity-free V-B cases present in `rows` with the paper's statements."""
    vb = {k: r.optimal for r in rows if (k := _vb_key(r)) is not None}
    out: list[Finding] = []

    def solved(k: tuple[float, float]) -> bool:
        return k in vb and vb[k].status == "solved"

    def same(a: tuple[float, float], b: tuple[float, float]) -> bool:
        oa, ob = vb[a], vb[b]
        assert oa.knots_x is not None and ob.knots_x is not None and oa.cost_n2s and ob.cost_n2s
        return (oa.knots_x.shape == ob.knots_x.shape and np.abs(oa.knots_x - ob.knots_x).max() < SAME_TRAJECTORY_M
                and abs(oa.cost_n2s - ob.cost_n2s) < SAME_COST_REL * ob.cost_n2s)

    for key, paper in PAPER_VB.items():
        if key not in vb:
            continue
        o = vb[key]
        case = f"({key[0]:g} N, {key[1]:g} m)"
        here = o.status if o.status != "solved" else f"solved, peak {o.peak_component_n:.2f} N"
        rep = "n/a"
        if key in ((10.0, 1.0), (30.0, 0.4)):
            rep = "yes" if o.status == "infeasible" else "no"
            if o.status == "infeasible" and o.note:
                here += f" ({o.note})"
        elif key == (15.0, 1.0) and solved(key) and solved((20.0, 1.0)):
            differ = not same(key, (20.0, 1.0))
            here += ", differs from 20 N" if differ else ", same as 20 N"
            rep = "yes" if differ else "no"
        elif key == (20.0, 1.0):
            rep = "yes" if solved(key) else "no"
        elif key == (30.0, 1.0) and solved(key) and solved((20.0, 1.0)):
            ident = same(key, (20.0, 1.0))
            here += ", identical to 20 N" if ident else ", differs from 20 N"
            rep = "yes" if ident and (o.peak_component_n or 0) < 20.0 else "no"
        elif key == (30.0, 0.6) and solved(key) and solved((30.0, 1.0)):
            more = (o.peak_component_n or 0) > (vb[(30.0, 1.0)].peak_component_n or 0) + 1e-6
            here += f", {'more' if more else 'not more'} than at 1 m"
            rep = "yes" if more else "no"
        elif key == (11.0, 1.0) and o.status == "infeasible" and o.note:
            here += f" ({o.note})"
        out.append(Finding(case, paper, here, rep))
    return out


def _num(v: Any, fmt: str = ".1f") -> str:
    return "-" if v is None else format(v, fmt)


def markdown(table: ReproductionTable) -> str:
    """The table as Markdown (the text `capture postcontact-table -o` writes)."""
    lines = [
        "| scenario | m (kg) | v0 (m/s) | gravity | force limit (N) | x max (m) | optimal: status | peak (N) | "
        "peak component (N) | squeeze (N) | integral F^2 (N^2 s) | solver (ms) | iterations | naive: peak (N) | "
        "naive: integral F^2 (N^2 s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in table.rows:
        o, n = r.optimal, r.naive
        ms = None if o.solve_time_s is None else o.solve_time_s * 1e3
        lines.append(
            f"| {r.scenario.name} | {r.scenario.object.mass_kg:g} | {r.speed_m_s:g} | "
            f"{'on' if r.scenario.postcontact.gravity else 'off'} | {r.force_limit_n:g} | {r.state_limit_m:g} | "
            f"{o.status} | {_num(o.peak_force_n)} | {_num(o.peak_component_n)} | {_num(o.squeeze_force_n)} | "
            f"{_num(o.cost_n2s)} | {_num(ms, '.0f')} | {_num(o.iterations, 'd')} | {_num(n.peak_force_n)} | "
            f"{_num(n.cost_n2s)} |")
    if table.findings:
        lines += ["", "| V-B case (force limit, state limit) | paper | here | reproduced |", "|---|---|---|---|"]
        lines += [f"| {f.case} | {f.paper} | {f.here} | {f.reproduced} |" for f in table.findings]
    return "\n".join(lines) + "\n"
