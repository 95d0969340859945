"""Run a sweep's cases in parallel: local worker processes, or a Dask distributed scheduler.

Both backends take the same path: submit one task per unfinished case, collect rows as they complete.
A case's row comes back to the client, which writes it as the case's `result.json` (atomically; the
worker writes it too), so a rerun skips finished cases and reruns any case that was killed; one failing
case never stops the sweep (its error is in its row).

On Dask each task's key names its case (`<sweep>-<case id>-<folder token>`: the dashboard groups the
tasks by sweep and shows each case). Workers need not share the client's output folder: the rows and
the results table are the client's; a worker writes a case's artifacts under DIR/cases/<id>/ when it can
(a shared folder), else in a temporary folder on its own machine, named in the row's `artifacts` column.
"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import multiprocessing as mp
import os
import socket
import tempfile
from collections.abc import Callable, Iterator
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from capturecli import interrupts
from capturecli.errors import BadInput
from capturecli.jsonio import write_json_atomic
from capturecli.sweep.cases import Case, case_key
from capturecli.sweep.results import RESULT_FILE, read_result
from capturecli.sweep.runner import run_case

CaseWork = Callable[..., dict[str, Any]]
Submit = Callable[..., Any]  # submit(key, fn, *args) -> future
AsCompleted = Callable[[list[Any]], Iterator[Any]]
Progress = Callable[[int, int, dict[str, int]], None]  # (cases finished, cases in all, counts by status)


@contextmanager
def _pool(workers: int, dask_address: str | None) -> Iterator[tuple[Submit, AsCompleted]]:
    """(submit, as_completed) of a process pool or a Dask client."""
    if dask_address is not None:
        try:
            from distributed import Client, as_completed
        except ImportError as e:  # the `dask` extra
            raise BadInput(f"--dask needs the `distributed` package: pip install 'capturecli[dask]' ({e}).") from None
        try:
            client = Client(dask_address, timeout="10s")
        except (OSError, TimeoutError) as e:
            raise BadInput(f"cannot reach the Dask scheduler at {dask_address!r}: {e}.") from None
        try:
            yield (lambda key, fn, *a: client.submit(fn, *a, key=key, pure=False)), (lambda fs: iter(as_completed(fs)))
        finally:
            client.close()
        return
    ctx = mp.get_context("spawn")  # MuJoCo/OMPL/casadi are not fork-safe
    ex = cf.ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=interrupts.worker_init,
                                 initargs=(os.getpid(),))
    try:
        yield (lambda _key, fn, *a: ex.submit(fn, *a)), cf.as_completed
    except BaseException:  # interrupted (or failing): stop the workers now instead of finishing their cases
        _stop_workers(ex)
        raise
    ex.shutdown(wait=True)


def _stop_workers(ex: cf.ProcessPoolExecutor) -> None:
    """Cancel the queued cases and SIGTERM the running workers (each deletes its temporary files and exits,
    see tracked); then wait for them."""
    processes = list(getattr(ex, "_processes", {}).values())  # the pool has no public handle on them
    ex.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        if p.is_alive():
            p.terminate()
    for p in processes:
        p.join(timeout=10)
        if p.is_alive():
            p.kill()


def task_key(prefix: str, case_id: str, out_dir: Path) -> str:
    """The Dask key of a case's task: `<prefix>-<case id>-<token of the output folder>` (unique per folder,
    so two sweeps of the same file into different folders never share a task)."""
    token = hashlib.sha256(str(out_dir.resolve()).encode()).hexdigest()[:6]
    return f"{prefix}-{case_id}-{token}"


RUNNING_MARKER = ".running"


def tracked(work: CaseWork, case_dir: str, *args: Any) -> dict[str, Any]:
    """Run one case's work with a marker in its directory while it runs: if the worker process dies, the
    marker says which case was running (the others queued behind it are simply resubmitted). A worker that
    cannot write the client's folder (no shared file system) works in a temporary folder of its own."""
    d = Path(case_dir)
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError:
        d = Path(tempfile.mkdtemp(prefix=f"capture-case-{d.name}-"))
    marker = d / RUNNING_MARKER
    marker.write_text(str(os.getpid()))
    try:
        with interrupts.running_case():
            row = work(str(d), *args)
    except interrupts.Interrupted as e:
        marker.unlink(missing_ok=True)
        if interrupts.in_worker():  # the case's temporary files are gone (finally blocks); so is the worker
            os._exit(e.exit_code)
        raise
    marker.unlink(missing_ok=True)
    if d != Path(case_dir):
        row["artifacts"] = f"{socket.gethostname()}:{d}"
    return row


@contextmanager
def _kept_on_interrupt(rows: dict[str, dict[str, Any]], case_root: Path) -> Iterator[None]:
    """Say, on an interrupt, what the sweep kept: every finished case's row (a rerun resumes from them)."""
    try:
        yield
    except interrupts.Interrupted as e:
        e.kept.append(f"{len(rows)} finished case rows in {case_root} (rerun the sweep to resume; the results "
                      "table was not written)")
        raise


def _crash_row(case: Case, exc: BaseException) -> dict[str, Any]:
    return {"index": case.index, "case_id": case.case_id, **case.inputs, "status": "failed",
            "error": f"worker crashed: {type(exc).__name__}: {exc}"}


def run_cases(
    cases: list[Case],
    out_dir: Path,
    stages: list[str],
    metrics: list[str],
    *,
    workers: int = 1,
    dask_address: str | None = None,
    on_progress: Progress | None = None,
    work: CaseWork = run_case,
    task_prefix: str = "case",
) -> list[dict[str, Any]]:
    """Run every unfinished case; return the rows of all cases (finished earlier or now). `on_progress` is
    called once before the first case and after each case.

    A case whose worker dies (a crash, an out-of-memory kill) is a failed row for this run and has no
    result, so the next run retries it; cases that were only queued behind it are run in a fresh pool."""
    case_root = out_dir / "cases"
    case_root.mkdir(parents=True, exist_ok=True)
    rows: dict[str, dict[str, Any]] = {}
    todo: list[Case] = []
    keys = {c.case_id: case_key(c, stages, metrics) for c in cases}
    for c in cases:
        done = read_result(case_root / c.case_id, c.case_id, keys[c.case_id])
        if done is not None:
            rows[c.case_id] = done
        else:
            todo.append(c)
            (case_root / c.case_id / RUNNING_MARKER).unlink(missing_ok=True)
    counts = {"ok": 0, "infeasible": 0, "failed": 0}
    for r in rows.values():
        counts[r["status"]] += 1

    def report() -> None:
        if on_progress is not None:
            on_progress(len(rows), len(cases), dict(counts))

    report()
    with _kept_on_interrupt(rows, case_root):
        while todo:
            requeue: list[Case] = []
            with _pool(workers, dask_address) as (submit, as_completed):
                futures = {
                    submit(task_key(task_prefix, c.case_id, out_dir), tracked, work, str(case_root / c.case_id),
                           c.case_id, c.index, c.inputs,
                           c.scenario.model_dump_json() if c.scenario is not None else None, c.error, stages,
                           metrics, keys[c.case_id]): c
                    for c in todo
                }
                for fut in as_completed(list(futures)):
                    c = futures[fut]
                    try:
                        row = fut.result()
                    except BrokenProcessPool as e:
                        if not (case_root / c.case_id / RUNNING_MARKER).exists():
                            requeue.append(c)  # queued behind the case that died: run it again
                            continue
                        row = _crash_row(c, e)
                    except Exception as e:  # noqa: BLE001 - a dead worker is one failed case, not a dead sweep
                        row = _crash_row(c, e)
                    else:  # the client's copy of the row (the worker's may be on another machine)
                        (case_root / c.case_id).mkdir(parents=True, exist_ok=True)
                        write_json_atomic(case_root / c.case_id / RESULT_FILE, row)
                    rows[c.case_id] = row
                    counts[row["status"]] += 1
                    report()
            todo = requeue
    return [rows[c.case_id] for c in cases]
