"""`capture run`: the stages in order into one directory, skipping a stage whose artifact is up to date.

Order: optimise-postcontact (post.mcap), plan-precontact (pre.mcap), simulate-contact (sim.mcap, reads
both), replay (capture.rrd, reads whatever exists). A stage is up to date when the manifest
`pipeline.json` in the directory records the same tool version, hash of the scenario fields the stage
reads (its artifact kind's `reads`: a `description` edit reruns nothing, a `simulation.timestep_s` edit
reruns only simulate-contact and replay), parameters that determine its result (`--method`; not
`--timeout`) and input artifacts (by content digest) for an artifact whose bytes still match; anything else
reruns it. The directory is locked while a run writes into it (a second run into it is refused).
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable, Sequence
from functools import partial
from pathlib import Path
from typing import Any, Literal, NamedTuple

from capturecli import __version__, interrupts
from capturecli.artifacts.digest import result_params
from capturecli.artifacts.kinds import POSTCONTACT_TRAJECTORY, PRECONTACT_PLAN, SIMULATION_LOG, ArtifactKind
from capturecli.errors import BadInput, CaptureError, Infeasible, StageFailed
from capturecli.fileio import ensure_output_dir, locked_dir, remove_stale_partials
from capturecli.jsonio import to_jsonable, write_json_atomic
from capturecli.precontact.deadline import DEFAULT_TIMEOUT_S
from capturecli.scenario import Scenario
from capturecli.scenario.projection import projection_hash

StageName = Literal["optimise-postcontact", "plan-precontact", "simulate-contact", "replay"]
STAGES: tuple[StageName, ...] = ("optimise-postcontact", "plan-precontact", "simulate-contact", "replay")
ARTIFACTS: dict[str, str] = {"optimise-postcontact": "post.mcap", "plan-precontact": "pre.mcap",
                             "simulate-contact": "sim.mcap", "replay": "capture.rrd"}
REQUIRES: dict[str, tuple[str, ...]] = {"simulate-contact": ("plan-precontact", "optimise-postcontact")}
MANIFEST = "pipeline.json"
# What each stage's result depends on (its artifact kind's `reads` and `run_params`; replay: everything)
STAGE_KINDS: dict[str, ArtifactKind] = {
    "optimise-postcontact": POSTCONTACT_TRAJECTORY, "plan-precontact": PRECONTACT_PLAN,
    "simulate-contact": SIMULATION_LOG, "replay": ArtifactKind("recording", 1, "capture replay"),
}
Status = Literal["ok", "up to date", "infeasible", "failed", "skipped"]


class StageOutcome(NamedTuple):
    """What one stage did: status, a message, wall time (s), its artifact, its summary, and the exit code
    the stage alone would have given (0 ok, 1 failed, 2 bad input, 3 infeasible)."""

    stage: str
    status: Status
    message: str
    time_s: float
    artifact: Path | None
    summary: dict[str, Any]
    exit_code: int = 0


class RunOptions(NamedTuple):
    """The stage parameters a run can change (all else comes from the scenario)."""

    method: Literal["optimal", "naive"] = "optimal"
    timeout_s: float = DEFAULT_TIMEOUT_S  # plan-precontact's whole stage (s)

    def params(self, stage: str) -> dict[str, Any]:
        return {"optimise-postcontact": {"method": self.method},
                "plan-precontact": {"timeout_s": self.timeout_s}}.get(stage, {})


def file_digest(path: Path) -> str:
    """sha256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def content_digest(path: Path) -> str:
    """What an input artifact computed: its `content` digest (provenance and messages, not wall-clock
    figures), so re-running an upstream stage with the same result does not make downstream stages stale;
    the file's bytes for other files."""
    if path.suffix == ".mcap":
        from capturecli.artifacts import open_artifact

        digest = open_artifact(path).content_sha256
        if digest:
            return digest
    return file_digest(path)


def _load_manifest(out_dir: Path) -> dict[str, Any]:
    try:
        data = json.loads((out_dir / MANIFEST).read_text())
        return data if isinstance(data, dict) else {}
    except (OSError, json.JSONDecodeError):
        return {}


# ------------------------------------------------------------------------------------------- runners
def _run_post(s: Scenario, out_dir: Path, o: RunOptions, inputs: list[Path]) -> dict[str, Any]:
    from capturecli.postcontact import run_optimise_postcontact

    return dict(run_optimise_postcontact(s, out_dir / ARTIFACTS["optimise-postcontact"], o.method,
                                         command="capture run").summary)


def _run_pre(s: Scenario, out_dir: Path, o: RunOptions, inputs: list[Path]) -> dict[str, Any]:
    from capturecli.precontact.plan import run_plan_precontact

    result = run_plan_precontact(s, out_dir / ARTIFACTS["plan-precontact"], timeout_s=o.timeout_s,
                                 command="capture run")
    return dict(result.plan.summary)


def _run_sim(s: Scenario, out_dir: Path, o: RunOptions, inputs: list[Path],
             progress: Callable[[float], None] | None = None) -> dict[str, Any]:
    from capturecli.contact.stage import run_simulate_contact

    r = run_simulate_contact(s, out_dir / ARTIFACTS["plan-precontact"], out_dir / ARTIFACTS["optimise-postcontact"],
                             out_dir / ARTIFACTS["simulate-contact"], command="capture run", progress=progress)
    if not r.metrics.success:
        raise StageFailed(f"the capture failed: {r.metrics.failure}")
    return dict(r.summary)


def _run_replay(s: Scenario, out_dir: Path, o: RunOptions, inputs: list[Path]) -> dict[str, Any]:
    from capturecli.replay.recording import write_recording

    return write_recording(inputs, out_dir / ARTIFACTS["replay"])


Runner = Callable[[Scenario, Path, RunOptions, list[Path]], dict[str, Any]]
RUNNERS: dict[str, Runner] = {
    "optimise-postcontact": _run_post, "plan-precontact": _run_pre, "simulate-contact": _run_sim,
    "replay": _run_replay,
}


DEFAULT_OPTIONS = RunOptions()


def _discard(out_dir: Path, stage: str, manifest: dict[str, Any]) -> None:
    """Remove a stage's old artifact and manifest entry (after it failed or could not run)."""
    old = out_dir / ARTIFACTS[stage]
    if old.is_symlink() or old.is_file():  # never a directory (or a FIFO) that happens to have the name
        old.unlink()
    manifest.pop(stage, None)


def run_stages(
    s: Scenario,
    out_dir: str | Path,
    stages: Sequence[str] = STAGES,
    *,
    options: RunOptions = DEFAULT_OPTIONS,
    force: bool = False,
    on_stage: Callable[[str], None] | None = None,
    on_sim_progress: Callable[[float], None] | None = None,
) -> list[StageOutcome]:
    """Run `stages` (in pipeline order) of scenario `s` into out_dir. Never raises for a stage's failure:
    it is recorded in the stage's outcome, and a stage whose inputs are missing is skipped.
    `on_sim_progress(t_s)` follows the simulation's scenario time."""
    unknown = [st for st in stages if st not in STAGES]
    if unknown:
        raise BadInput(f"unknown stage(s) {unknown}; stages are {list(STAGES)}.")
    out = ensure_output_dir(out_dir)
    with locked_dir(out, "capture run"):
        return _run_locked(s, out, stages, options, force, on_stage, on_sim_progress)


def _run_locked(s: Scenario, out: Path, stages: Sequence[str], options: RunOptions, force: bool,
                on_stage: Callable[[str], None] | None, on_sim_progress: Callable[[float], None] | None
                ) -> list[StageOutcome]:
    manifest = _load_manifest(out)
    for name in (*ARTIFACTS.values(), MANIFEST):  # what a run killed with SIGKILL left, even if up to date now
        remove_stale_partials(out / name)
    outcomes: list[StageOutcome] = []
    # The artifact each earlier stage left in this run (None: none usable); stages not run here use what
    # the directory holds.
    produced: dict[str, Path | None] = {st: (out / ARTIFACTS[st] if (out / ARTIFACTS[st]).is_file() else None)
                                        for st in STAGES if st not in stages}
    for stage in [st for st in STAGES if st in stages]:
        interrupts.check()  # a signal a native library swallowed still stops the run here
        artifact = out / ARTIFACTS[stage]
        unmet = [r for r in REQUIRES.get(stage, ()) if produced.get(r) is None]
        if on_stage is not None and not unmet:  # a skipped stage is in the table, not in the progress
            on_stage(stage)
        if unmet:
            outcomes.append(StageOutcome(stage, "skipped", f"needs {' and '.join(ARTIFACTS[r] for r in unmet)}",
                                         0.0, None, {}))
            _discard(out, stage, manifest)
            produced[stage] = None
            continue
        inputs = [produced[r] for r in STAGES[:STAGES.index(stage)]] if stage == "replay" else []
        if stage == "replay" and not any(inputs):  # every earlier stage failed: there is nothing to replay
            outcomes.append(StageOutcome(stage, "skipped", "no earlier stage left an artifact to replay", 0.0,
                                         None, {}))
            _discard(out, stage, manifest)
            produced[stage] = None
            continue
        try:
            digests = {p.name: content_digest(p)
                       for p in ([produced[r] for r in REQUIRES.get(stage, ())] + inputs) if p}
        except CaptureError as e:  # a damaged input artifact left by an earlier run
            outcomes.append(StageOutcome(stage, "failed", f"{e.label}: {e}", 0.0, None, {}, e.exit_code))
            _discard(out, stage, manifest)
            produced[stage] = None
            continue
        kind = STAGE_KINDS[stage]
        key = {"tool_version": __version__, "inputs_hash": projection_hash(s, kind.reads),
               "params": result_params(options.params(stage), kind.run_params), "inputs": digests}
        entry = manifest.get(stage, {})
        if (not force and artifact.is_file() and all(entry.get(k) == to_jsonable(v) for k, v in key.items())
                and entry.get("artifact_sha256") == file_digest(artifact)):
            outcomes.append(StageOutcome(stage, "up to date", "artifact up to date", 0.0, artifact,
                                         dict(entry.get("summary", {}))))
            produced[stage] = artifact
            continue
        t0 = time.perf_counter()
        status: Status = "ok"
        message, summary, code = "", {}, 0
        try:
            runner = partial(_run_sim, progress=on_sim_progress) if stage == "simulate-contact" else RUNNERS[stage]
            summary = runner(s, out, options, [p for p in inputs if p is not None])
        except Infeasible as e:
            status, message, code = "infeasible", e.message, e.exit_code
        except CaptureError as e:
            status, message, code = "failed", (e.message if isinstance(e, StageFailed) else f"{e.label}: {e}"), \
                e.exit_code
        # A failed simulation still leaves its log (replay can show why); any other failure leaves nothing
        # that could pass for a current artifact.
        keeps_log = status == "failed" and stage == "simulate-contact" and artifact.is_file()
        if status == "ok":
            manifest[stage] = {**key, "artifact_sha256": file_digest(artifact), "summary": summary}
        elif not keeps_log:
            _discard(out, stage, manifest)
        else:
            manifest.pop(stage, None)
        write_json_atomic(out / MANIFEST, manifest)
        produced[stage] = artifact if status == "ok" or keeps_log else None
        outcomes.append(StageOutcome(stage, status, message, time.perf_counter() - t0,
                                     artifact if produced[stage] is not None else None, summary, code))
    return outcomes
