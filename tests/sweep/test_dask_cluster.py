"""A sweep on a real Dask cluster: `dask scheduler` and two `dask worker` processes started here, the
sweep run from the client: one task per case, named by its case; the dashboard renders; the rows come
back to the client."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import urllib.request
from collections.abc import Iterator
from pathlib import Path

import pytest

from capturecli.sweep.cases import build_cases, load_sweep
from capturecli.sweep.executor import task_key, tracked
from capturecli.sweep.study import run_sweep
from tests.helpers import ROOT
from tests.sweep.test_sweep_run import _sweep_file

distributed = pytest.importorskip("distributed")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[str, str]]:
    d = tmp_path_factory.mktemp("dask")
    env = {**os.environ, "PYTHONPATH": str(ROOT), "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    port, dash = _free_port(), _free_port()
    address = f"tcp://127.0.0.1:{port}"
    bin_dir = Path(sys.executable).parent
    procs = [subprocess.Popen([str(bin_dir / "dask"), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                               "--dashboard-address", f"127.0.0.1:{dash}"], cwd=d, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)]
    try:
        for i in range(2):
            procs.append(subprocess.Popen([str(bin_dir / "dask"), "worker", address, "--nthreads", "1",
                                           "--name", f"w{i}", "--local-directory", str(d / f"w{i}")], cwd=d,
                                          env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                          start_new_session=True))
        with distributed.Client(address, timeout="60s") as client:
            client.wait_for_workers(2, timeout=120)
        yield {"address": address, "dashboard": f"http://127.0.0.1:{dash}"}
    finally:
        for p in procs:
            os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()


def test_a_sweep_on_a_real_cluster_names_each_task_by_its_case(cluster, tmp_path: Path) -> None:
    sweep = _sweep_file(tmp_path, [20, 10, 30, 15], [1.0, 1.0, 1.0, 1.0])
    out = tmp_path / "out"
    with distributed.Client(cluster["address"]) as client, distributed.get_task_stream(client) as ts:
        r = run_sweep(sweep, out, dask_address=cluster["address"])
    assert r.counts == {"ok": 3, "infeasible": 1, "failed": 0}
    cases = build_cases(*load_sweep(sweep))
    keys = {str(rec["key"]) for rec in ts.data}
    assert keys == {task_key("small", c.case_id, out) for c in cases}
    assert all(f"small-{c.case_id}-" in k for c, k in zip(cases, sorted(keys), strict=True))
    assert len({rec["worker"] for rec in ts.data}) == 2, "both workers took cases"
    for c in cases:  # the client wrote each row it got back
        row = json.loads((out / "cases" / c.case_id / "result.json").read_text())
        assert row["case_id"] == c.case_id and row["status"] in ("ok", "infeasible")


def test_the_dashboard_renders(cluster) -> None:
    with urllib.request.urlopen(f"{cluster['dashboard']}/status", timeout=30) as page:
        body = page.read().decode()
    assert page.status == 200 and "Bokeh" in body and "needs bokeh" not in body.lower()


def test_a_worker_without_the_clients_folder_works_in_its_own(tmp_path: Path) -> None:
    """Without a shared file system the worker cannot create DIR/cases/<id>: it works in a temporary folder
    of its own and says where in the row, which the client keeps."""
    blocker = tmp_path / "not_a_folder"
    blocker.write_text("")

    def work(case_dir: str, case_id: str) -> dict[str, object]:
        (Path(case_dir) / "post.mcap").write_bytes(b"artifact")
        return {"case_id": case_id, "status": "ok"}

    row = tracked(work, str(blocker / "cases" / "0000-abc"), "0000-abc")
    host, _, where = str(row["artifacts"]).partition(":")
    assert host == socket.gethostname() and (Path(where) / "post.mcap").read_bytes() == b"artifact"
    assert not (Path(where) / ".running").exists()
