"""The trials of a robustness study: what each one draws, and running one in a worker.

Trial i of a study seeded S draws its world (scenario/world.py) and its sensors' noise from generators
seeded (stream, S, i), so the same scenario, seed and trial give the same result on any machine, in any
order, alone or in a batch. The plans do not depend on the draw: every trial reads the same two planning
artifacts.
"""

from __future__ import annotations

import hashlib
import math
import time
from pathlib import Path
from typing import Any

from capturecli.scenario import Scenario, scenario_hash
from capturecli.scenario.world import sample_world, varied_names, world_rng
from capturecli.sweep.cases import Case

TRIAL_RESULT_KEYS = ("success", "failure_kind", "failure")


def trial_id(s: Scenario, seed: int, index: int) -> str:
    """A trial's id: its index and a hash of everything its result depends on (the whole scenario, the study
    seed, the index), so a changed scenario never serves an old result."""
    digest = hashlib.sha256(f"{scenario_hash(s)}/{seed}/{index}".encode()).hexdigest()[:8]
    return f"{index:04d}-{digest}"


def drawn_inputs(s: Scenario, seed: int, index: int) -> dict[str, float]:
    """The values trial `index` draws (only the ones the scenario makes random or offsets)."""
    values = sample_world(s, world_rng(seed, index)).values
    return {k: values[k] for k in varied_names(s)}


def build_trials(s: Scenario, seed: int, trials: int) -> list[Case]:
    """The study's trials as sweep cases (one scenario, the drawn values as inputs)."""
    return [Case(i, trial_id(s, seed, i), drawn_inputs(s, seed, i), s, None) for i in range(trials)]


def _scalars(d: dict[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in d.items():
        if isinstance(v, bool) or isinstance(v, str):
            out[k] = v
        elif isinstance(v, (int, float)):
            out[k] = float(v) if math.isfinite(float(v)) else None
    return out


def run_trial(case_dir: str, case_id: str, index: int, inputs: dict[str, Any], scenario_json: str | None,
              error: str | None, stages: list[str], metrics: list[str], key: str = "", *, plan_dir: str,
              seed: int, keep_log: bool = False) -> dict[str, Any]:
    """Simulate trial `index` with the study's plans; write and return its row (status ok: the capture
    succeeded, failed: it did not or the trial could not run, with why). Never raises for the capture."""
    from capturecli.artifacts.postcontact_trajectory import read_postcontact_trajectory
    from capturecli.artifacts.precontact_plan import read_precontact_plan
    from capturecli.contact.metrics import capture_metrics
    from capturecli.contact.simulate import simulate_capture
    from capturecli.errors import CaptureError
    from capturecli.jsonio import write_json_atomic
    from capturecli.sweep.results import KEY_FIELD, RESULT_FILE

    t0 = time.perf_counter()
    d = Path(case_dir)
    row: dict[str, Any] = {"index": index, "case_id": case_id, "trial": index, **inputs}
    assert scenario_json is not None
    s = Scenario.model_validate_json(scenario_json)
    try:
        plan = read_precontact_plan(Path(plan_dir) / "pre.mcap", s)
        post = read_postcontact_trajectory(Path(plan_dir) / "post.mcap", s)
        log = simulate_capture(s, plan, post, trial=index, study_seed=seed)
        m = capture_metrics(s, log)
        row.update(_scalars(m._asdict()))
        row.update(status="ok" if m.success else "failed", error="" if m.success else m.failure)
        row["sim_wall_time_s"] = log.timing["setup_s"] + log.timing["loop_s"] + log.timing["assemble_s"]
        row["retarget_max_decision_time_s"] = log.timing.get("retarget_max_s", float("nan"))
        row["retarget_max_decision_cpu_time_s"] = log.timing.get("retarget_max_cpu_s", float("nan"))
        if keep_log:
            from capturecli.artifacts import SIMULATION_LOG, ArtifactWriter
            from capturecli.artifacts.simulation_log import write_simulation_channels

            with ArtifactWriter(d / "sim.mcap", SIMULATION_LOG, s, params={"trial": index, "seed": seed},
                                command="capture robustness") as w:
                write_simulation_channels(w, log)
                w.summary.update(m._asdict())
    except CaptureError as e:
        row.update(status="failed", success=False, failure_kind="error", failure=e.message, error=e.message)
    row["case_time_s"] = time.perf_counter() - t0
    row[KEY_FIELD] = key
    write_json_atomic(d / RESULT_FILE, row)
    return row
