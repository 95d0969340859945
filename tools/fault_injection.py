"""The long fault-injection campaign of issue 16: fuzzed scenarios (hypothesis), damaged artifacts, odd
output paths, kills and Ctrl-C in every stage, cache edits, concurrent runs.

Every case runs the real `capture` CLI (or, for the fuzzed scenarios, its entry point in-process) and is
*handled* when: the exit code is a documented one (0 1 2 3 4 130 143) and the expected one where a case
names it; stderr has no traceback and no "internal error"; no input changed; no `.partial` / `.tmp` file
is left; nothing ran past its bound. Prints, per category, cases tried and handled, and writes every
case's outcome to OUT/fault_injection.json.

    python tools/fault_injection.py --out /tmp/faults [--examples 200] [--flips 40] [--only damaged,paths]

Run from the repository root (or with PYTHONPATH pointing at it). Read-only and full-disk cases mount
small tmpfs file systems and need root; without it they are skipped (and say so).
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import io
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from collections import defaultdict
from collections.abc import Callable, Iterator
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import yaml

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "paper_va_5kg.yaml"
DOCUMENTED = {0, 1, 2, 3, 4, 130, 143}
BOUND_S = 300.0  # no single case may run longer (a hang)


@dataclass
class Outcome:
    category: str
    case: str
    exit_code: int | None
    handled: bool
    why: str = ""
    seconds: float = 0.0


@dataclass
class Campaign:
    out: Path
    outcomes: list[Outcome] = field(default_factory=list)

    def record(self, o: Outcome) -> None:
        self.outcomes.append(o)
        mark = "ok " if o.handled else "BAD"
        print(f"  [{mark}] {o.category}: {o.case} -> exit {o.exit_code} ({o.seconds:.1f} s) {o.why}", flush=True)


def capture(*args: str, timeout: float = BOUND_S) -> tuple[int | None, str, float]:
    t0 = time.monotonic()
    try:
        p = subprocess.run([sys.executable, "-m", "capturecli", *args], capture_output=True, text=True, cwd=ROOT,
                           timeout=timeout)
        return p.returncode, p.stderr, time.monotonic() - t0
    except subprocess.TimeoutExpired as e:
        return None, f"HANG after {timeout:.0f} s: {e.stderr!r}", time.monotonic() - t0


def leftovers(*dirs: Path) -> list[str]:
    return [str(p) for d in dirs if d.exists() for p in d.rglob("*") if p.name.endswith((".partial", ".tmp"))]


def judge(c: Campaign, category: str, case: str, code: int | None, err: str, seconds: float, *,
          expect: set[int] | None = None, unchanged: dict[Path, bytes] | None = None,
          clean: tuple[Path, ...] = (), must_say: str = "") -> None:
    why = []
    if code is not None and code < 0:  # killed by the signal before Python ran: a shell reports 128 + N
        code = 128 - code
    if code is None:
        why.append("hang")
    elif code not in DOCUMENTED:
        why.append(f"undocumented exit {code}")
    elif expect is not None and code not in expect:
        why.append(f"expected exit {sorted(expect)}")
    if "Traceback" in err or "internal error" in err:
        why.append("traceback/internal error: " + err.strip().splitlines()[-1][:160])
    for p, before in (unchanged or {}).items():
        now = p.read_bytes() if p.is_file() else None
        if now != before:
            why.append(f"input {p} changed")
    left = leftovers(*clean)
    if left:
        why.append(f"left {left[:2]}")
    if must_say and must_say not in err:
        why.append(f"message lacks {must_say!r}: {err.strip()[:160]}")
    c.record(Outcome(category, case, code, not why, "; ".join(why), seconds))


# ------------------------------------------------------------------------------------ the categories
def clobber(c: Campaign, work: Path, arts: dict[str, Path]) -> None:
    d = work / "clobber"
    (d / "x").mkdir(parents=True)
    s = d / "S.yaml"
    shutil.copyfile(SCENARIO, s)
    pre, post = d / "x" / "pre.mcap", d / "x" / "post.mcap"
    shutil.copyfile(arts["pre"], pre)
    shutil.copyfile(arts["post"], post)
    os.symlink(post, d / "link.mcap")
    os.link(pre, d / "hard.mcap")
    keep = {p: p.read_bytes() for p in (s, pre, post)}
    for cmd in ("optimise-postcontact", "plan-precontact", "scene"):
        judge(c, "clobber", f"{cmd} -o SCENARIO", *capture(cmd, str(s), "-o", str(s)), expect={2}, unchanged=keep,
              clean=(d,))
    for out in (pre, post, d / "x" / ".." / "x" / "post.mcap", d / "link.mcap", d / "hard.mcap", s):
        judge(c, "clobber", f"simulate-contact -o {out.relative_to(d)}",
              *capture("simulate-contact", str(s), "--pre", str(pre), "--post", str(post), "-o", str(out)),
              expect={2}, unchanged=keep, clean=(d,))
    for out in (post, pre):
        judge(c, "clobber", f"replay -o {out.name} (an input)", *capture("replay", str(post), str(pre), "-o",
              str(out)), expect={2}, unchanged=keep, clean=(d,))
    fifo = d / "fifo"
    os.mkfifo(fifo)
    judge(c, "clobber", "scene -o FIFO", *capture("scene", str(s), "-o", str(fifo)), expect={2}, clean=(d,))
    if not fifo.is_fifo():
        c.record(Outcome("clobber", "FIFO kept", None, False, "the FIFO was replaced"))
    judge(c, "clobber", "scene -o /dev/null", *capture("scene", str(s), "-o", "/dev/null"), expect={2})
    if not Path("/dev/null").is_char_device():
        c.record(Outcome("clobber", "/dev/null kept", None, False, "/dev/null was replaced"))


def damaged(c: Campaign, work: Path, arts: dict[str, Path], flips: int, rng: random.Random) -> None:
    d = work / "damaged"
    d.mkdir()
    s = str(SCENARIO)
    for name in ("post", "pre"):
        data = arts[name].read_bytes()
        for i in range(flips):
            b = bytearray(data)
            k = rng.randrange(len(b))
            b[k] ^= 1 << rng.randrange(8)
            f = d / f"{name}_flip{i}.mcap"
            f.write_bytes(bytes(b))
            if name == "post":
                args = ("simulate-contact", s, "--pre", str(arts["pre"]), "--post", str(f), "-o", str(d / "sim.mcap"))
            else:
                args = ("inspect", str(f))
            judge(c, "damaged", f"{name}.mcap bit {k * 8}", *capture(*args), expect={2}, clean=(d,),
                  must_say="damaged artifact")
            f.unlink()
        for n in (*range(1, 8), len(data) // 3, len(data) - 1):
            f = d / f"{name}_cut{n}.mcap"
            f.write_bytes(data[:n])
            judge(c, "damaged", f"{name}.mcap cut to {n} bytes", *capture("inspect", str(f)), expect={2},
                  must_say="damaged artifact")
            f.unlink()
    data = arts["post"].read_bytes()
    for key in (b'"peak_force_n":', b'"method":', b"mass_kg: 5.0"):
        k = data.find(key)
        if k < 0:
            continue
        b = bytearray(data)
        j = k + len(key) + 1
        b[j] = ord("9") if b[j] != ord("9") else ord("8")
        f = d / "edited.mcap"
        f.write_bytes(bytes(b))
        judge(c, "damaged", f"post.mcap value edited in place after {key.decode()}",
              *capture("replay", str(f), "-o", str(d / "x.rrd")), expect={2}, clean=(d,), must_say="damaged")


def yaml_inputs(c: Campaign, work: Path) -> None:
    d = work / "yaml"
    d.mkdir()
    text = SCENARIO.read_text()
    bomb = "\n".join(["l0: &l0 [x, x, x, x, x, x, x, x, x]"] + [
        f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]" for i in range(1, 10)])
    cases = {"mass 010": text.replace("mass_kg: 5.0", "mass_kg: 010"),
             "mass 1:30": text.replace("mass_kg: 5.0", "mass_kg: 1:30"),
             "mass 1_0": text.replace("mass_kg: 5.0", "mass_kg: 1_0"),
             "alias bomb": bomb, "self alias": "x: &a [*a]\n" + text,
             "deep nesting": "a: " + "[" * 100000 + "]" * 100000,
             "deep block nesting": "\n".join(" " * i + f"k{i}:" for i in range(2000)),
             "binary junk": "\x00\x01\x02 garbage: [", "empty": ""}
    for name, body in cases.items():
        f = d / "s.yaml"
        f.write_text(body)
        code, err, t = capture("validate", str(f), timeout=60)
        judge(c, "yaml", name, code, err, t, expect={2})
    f = d / "u.yaml"
    f.write_bytes(b"\xff\xfe" + text.encode("utf-16-le"))
    judge(c, "yaml", "utf-16 file", *capture("validate", str(f)), expect={2})


def _leaves(node: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[tuple[Any, ...], Any]]:
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaves(v, (*path, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _leaves(v, (*path, i))
    else:
        yield path, node


def fuzzed(c: Campaign, work: Path, examples: int) -> None:
    """hypothesis: one to three numeric leaves of the default scenario (defaults written out) set to
    arbitrary numbers (huge, tiny, negative, zero, integers beyond 64 bits); `validate`, then for valid ones
    `scene` and `optimise-postcontact`, through the CLI's entry point in-process."""
    try:
        from hypothesis import HealthCheck, given, settings
        from hypothesis import strategies as st
    except ImportError:
        c.record(Outcome("fuzzed", "hypothesis not installed: skipped", None, True))
        return
    from capturecli.cli.app import main
    from capturecli.scenario import load_scenario
    from capturecli.yamlio import to_yaml

    full = yaml.safe_load(to_yaml(load_scenario(SCENARIO)))
    leaves = [p for p, v in _leaves(full) if isinstance(v, (int, float)) and not isinstance(v, bool)]
    d = work / "fuzzed"
    d.mkdir()
    numbers = st.one_of(st.floats(allow_nan=False, allow_infinity=False), st.integers(-(2**70), 2**70),
                        st.sampled_from([0, -1, 1e-300, 1e300, 1e-12, 1e7, 2**64, -0.0]))

    def run(args: list[str]) -> tuple[int, str]:
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                main(args)
                code = 0
            except SystemExit as e:
                code = int(e.code or 0)
        return code, err.getvalue()

    @settings(max_examples=examples, deadline=None, database=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(st.lists(st.tuples(st.sampled_from(leaves), numbers), min_size=1, max_size=3))
    def one(edits: list[tuple[tuple[Any, ...], float]]) -> None:
        data = copy.deepcopy(full)
        for path, value in edits:
            node = data
            for k in path[:-1]:
                node = node[k]
            node[path[-1]] = value
        f = d / "f.yaml"
        f.write_text(yaml.safe_dump(data))
        name = "; ".join(f"{'.'.join(map(str, p))}={v!r}" for p, v in edits)[:150]
        t0 = time.monotonic()
        code, err = run(["validate", str(f)])
        if code == 0:
            for cmd in (["scene", str(f), "-o", str(d / "scene.mcap")],
                        ["optimise-postcontact", str(f), "-o", str(d / "post.mcap")]):
                code, more = run(cmd)
                err += more
                if code != 0:
                    break
        judge(c, "fuzzed", name, code, err, time.monotonic() - t0, clean=(d,))

    one()


def paths(c: Campaign, work: Path, arts: dict[str, Path], root: bool) -> None:
    d = work / "paths"
    d.mkdir()
    f = d / "file"
    f.write_text("keep")
    s, sim = str(SCENARIO), str(arts["sim"])
    cases = {"name > 255": ("scene", s, "-o", str(d / ("n" * 300 + ".mcap"))),
             "replay -o DIR": ("replay", sim, "-o", str(d)),
             "replay -o under a file": ("replay", sim, "-o", str(f / "x.rrd")),
             "figures -o FILE": ("figures", sim, "-o", str(f)),
             "sweep --out FILE": ("sweep", "sweeps/paper_fig8.yaml", "--out", str(f)),
             "run --out FILE": ("run", s, "--out", str(f)),
             "scene -o missing dir": ("scene", s, "-o", str(d / "no" / "x.mcap"))}
    (d / "run_dir" / "post.mcap").mkdir(parents=True)
    cases["run where out/post.mcap is a directory"] = ("run", s, "--out", str(d / "run_dir"), "--stage",
                                                       "optimise-postcontact")
    for name, args in cases.items():
        judge(c, "paths", name, *capture(*args), expect={2}, unchanged={f: b"keep"}, clean=(d,))
    if not root:
        c.record(Outcome("paths", "read-only and full file systems: skipped (needs root to mount tmpfs)", None, True))
        return
    for name, opts, expect, say in (("read-only file system", "ro,size=1m", {2}, "read-only"),
                                    ("full disk", "size=64k", {4}, "no space left on")):
        m = d / name.replace(" ", "_")
        m.mkdir()
        if subprocess.run(["mount", "-t", "tmpfs", "-o", opts, "tmpfs", str(m)]).returncode != 0:
            c.record(Outcome("paths", f"{name}: mount failed, skipped", None, True))
            continue
        try:
            for cmd, args in (("optimise-postcontact", ("optimise-postcontact", s, "-o", str(m / "post.mcap"))),
                              ("replay", ("replay", sim, "-o", str(m / "c.rrd"))),
                              ("run", ("run", s, "--out", str(m / "run"), "--stage", "optimise-postcontact"))):
                code, err, t = capture(*args)
                judge(c, "paths", f"{name}: {cmd}", code, err, t, expect=expect if cmd != "run" else {2, 4},
                      clean=(m,), must_say=say if cmd != "run" or code != 2 else "")
        finally:
            subprocess.run(["umount", str(m)])


def _signal_when(args: tuple[str, ...], sig: int, ready: Callable[[], bool],
                 delay_s: float) -> tuple[int | None, str, float]:
    p = subprocess.Popen([sys.executable, "-m", "capturecli", *args], cwd=ROOT, text=True, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE)
    t0 = time.monotonic()
    while not ready() and p.poll() is None and time.monotonic() - t0 < BOUND_S:
        time.sleep(0.02)
    time.sleep(delay_s)
    p.send_signal(sig)
    t1 = time.monotonic()
    try:
        _, err = p.communicate(timeout=BOUND_S)
    except subprocess.TimeoutExpired:
        p.kill()
        _, err = p.communicate()
        return None, "HANG after the signal " + err, time.monotonic() - t1
    return p.returncode, err, time.monotonic() - t1


def interrupts(c: Campaign, work: Path, rng: random.Random, repeats: int) -> None:
    import psutil

    s = str(SCENARIO)
    for i, (sig, code) in enumerate([(signal.SIGINT, 130), (signal.SIGTERM, 143)] * repeats):
        for stage_file, when in (("", "while starting"), ("post.mcap", "after post.mcap (pre-contact)"),
                                 ("pre.mcap", "after pre.mcap (simulation)"), ("sim.mcap", "after sim.mcap (replay)")):
            out = work / f"int_{i}_{stage_file or 'start'}"
            ready = (lambda o=out, f=stage_file: (o / f).exists()) if stage_file else (lambda: True)
            delay = rng.uniform(0.0, 0.5) if stage_file else rng.uniform(0.05, 1.5)
            rc, err, t = _signal_when(("run", s, "--out", str(out)), sig, ready, delay)
            # a run that had already finished when the signal came exits 0
            judge(c, "interrupts", f"capture run, {signal.Signals(sig).name} {when} +{delay:.2f} s", rc, err, t,
                  expect={code, 0}, clean=(out,))
    for cmd in ("optimise-postcontact", "plan-precontact", "scene"):
        for sig, code in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
            out = work / f"int_{cmd}_{sig}"
            out.mkdir()
            rc, err, t = _signal_when((cmd, s, "-o", str(out / "a.mcap")), sig, lambda: True, rng.uniform(0.5, 4.0))
            judge(c, "interrupts", f"{cmd}, {signal.Signals(sig).name}", rc, err, t, expect={code, 0}, clean=(out,))
    # IPOPT itself: a 401-knot problem solves for seconds inside casadi
    slow = work / "slow.yaml"
    slow.write_text(SCENARIO.read_text().replace("knots: 51", "knots: 401"))
    rc, err, t = _signal_when(("optimise-postcontact", str(slow), "-o", str(work / "slow.mcap")), signal.SIGINT,
                              lambda: True, 8.0)
    judge(c, "interrupts", "optimise-postcontact (401 knots), SIGINT during the solve", rc, err, t,
          expect={130, 0}, clean=(work,))
    # sweeps: Ctrl-C, and kill -9 of the parent
    sweep = work / "int_sweep.yaml"
    sweep.write_text(f"""name: int
base: {SCENARIO}
parameters:
  - name: f
    values: [20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31]
    path: "postcontact.wrench_limits.max[0]"
stages: [optimise-postcontact, plan-precontact]
""")
    for how in ("SIGINT", "SIGKILL"):
        out = work / f"int_sweep_{how}"
        p = subprocess.Popen([sys.executable, "-m", "capturecli", "sweep", str(sweep), "--out", str(out), "--workers",
                              "2"], cwd=ROOT, text=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        workers: list[Any] = []
        t0 = time.monotonic()
        while len(workers) < 2 and p.poll() is None and time.monotonic() - t0 < BOUND_S:
            workers = [w for w in psutil.Process(p.pid).children(recursive=True)
                       if "spawn_main" in " ".join(w.cmdline())]
            time.sleep(0.1)
        time.sleep(rng.uniform(1.0, 5.0))
        p.send_signal(getattr(signal, how))
        _, err = p.communicate(timeout=BOUND_S)
        _, alive = psutil.wait_procs(workers, timeout=60)
        why = f"{len(alive)} workers still alive 60 s after the parent" if alive else ""
        rc = p.returncode
        handled = not alive and ("Traceback" not in err) and (rc in (130, 0) if how == "SIGINT" else True)
        c.record(Outcome("interrupts", f"sweep --workers 2, {how} to the parent", rc, handled, why))
    # kill -9 mid-write, then the next run of the same output removes the stale temporaries
    out = work / "int_kill9"
    rc, err, t = _signal_when(("run", s, "--out", str(out)), signal.SIGKILL, lambda: (out / "pre.mcap").exists(), 1.0)
    stale_before = leftovers(out)
    code, err, t = capture("run", s, "--out", str(out))
    judge(c, "interrupts", f"kill -9 during simulation ({len(stale_before)} temporaries left), then rerun", code,
          err, t, expect={0}, clean=(out,))


def caching(c: Campaign, work: Path) -> None:
    d = work / "cache"
    d.mkdir()
    s = d / "s.yaml"
    shutil.copyfile(SCENARIO, s)
    out = d / "out"
    code, err, t = capture("run", str(s), "--out", str(out))
    judge(c, "caching", "first run", code, err, t, expect={0})

    def rerun(name: str, edit: Callable[[str], str], extra: tuple[str, ...], fresh: set[str]) -> None:
        s.write_text(edit(s.read_text()))
        p = subprocess.run([sys.executable, "-m", "capturecli", "run", str(s), "--out", str(out), *extra],
                           capture_output=True, text=True, cwd=ROOT, env={**os.environ, "COLUMNS": "200"})
        reran = {st for st in ("optimise-postcontact", "plan-precontact", "simulate-contact", "replay")
                 if any(line.split("│")[1:3] and st in line.split("│")[1] and "ok" in line.split("│")[2]
                        for line in p.stdout.splitlines() if "│" in line)}
        ok = p.returncode == 0 and reran == fresh
        c.record(Outcome("caching", f"{name}: reran {sorted(reran) or 'nothing'}", p.returncode, ok,
                         "" if ok else f"expected {sorted(fresh) or 'nothing'}"))

    rerun("description edit", lambda t: t.replace("Paper V-A / Table I.", "Edited."), (), set())
    rerun("name edit", lambda t: t.replace("name: paper_va_5kg", "name: renamed"), (), set())
    rerun("--timeout 3", lambda t: t, ("--timeout", "3"), set())
    rerun("simulation.timestep_s edit", lambda t: t + "simulation:\n  timestep_s: 0.0005\n", (),
          {"simulate-contact", "replay"})
    rerun("object mass edit", lambda t: t.replace("mass_kg: 5.0", "mass_kg: 5.5"), (),
          {"optimise-postcontact", "plan-precontact", "simulate-contact", "replay"})
    # a sweep resumed after its base scenario changed
    base = d / "base.yaml"
    shutil.copyfile(ROOT / "scenarios" / "paper_fig8_f30_s1.yaml", base)
    sweep = d / "sw.yaml"
    sweep.write_text("name: c\nbase: base.yaml\nparameters:\n  - name: f\n    values: [20.0]\n"
                     "    path: \"postcontact.wrench_limits.max[0]\"\nmetrics: [peak_force_n]\n")
    capture("sweep", str(sweep), "--out", str(d / "sw"))
    first = (d / "sw" / "results.csv").read_text()
    base.write_text(base.read_text().replace("mass_kg: 20.0", "mass_kg: 10.0"))
    capture("sweep", str(sweep), "--out", str(d / "sw"))
    resumed = (d / "sw" / "results.csv").read_text()
    capture("sweep", str(sweep), "--out", str(d / "sw_fresh"))
    fresh = (d / "sw_fresh" / "results.csv").read_text()
    def peak(text: str) -> str:
        head, row = text.splitlines()[:2]
        return row.split(",")[head.split(",").index("post.peak_force_n")]

    c.record(Outcome("caching", "sweep resumed after a base-scenario edit", 0,
                     peak(resumed) != peak(first) and peak(resumed) == peak(fresh),
                     f"peak force: first {peak(first)}, resumed {peak(resumed)}, fresh {peak(fresh)} N"))


def concurrency(c: Campaign, work: Path) -> None:
    out = work / "two_runs"
    procs = [subprocess.Popen([sys.executable, "-m", "capturecli", "run", str(SCENARIO), "--out", str(out)], cwd=ROOT,
                              text=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE) for _ in range(2)]
    results = [(p.wait(timeout=BOUND_S), p.stderr.read() if p.stderr else "") for p in procs]
    codes = sorted(r[0] for r in results)
    loser = next((e for code, e in results if code == 2), "")
    ok = codes in ([0, 2], [0, 0]) and (codes == [0, 0] or "another capture run is writing" in loser)
    c.record(Outcome("concurrency", f"two capture run into one --out: exits {codes}", None, ok, loser.strip()[:120]))


# ------------------------------------------------------------------------------------------ main
def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--examples", type=int, default=200, help="fuzzed scenarios (hypothesis examples)")
    ap.add_argument("--flips", type=int, default=40, help="bit flips per artifact kind")
    ap.add_argument("--repeats", type=int, default=4, help="signal rounds over the stages of `capture run`")
    ap.add_argument("--only", default="", help="comma-separated categories")
    ap.add_argument("--seed", type=int, default=16)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    work = a.out / "work"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    c = Campaign(a.out)
    print("making the artifacts the campaign damages ...", flush=True)
    code, err, _ = capture("run", str(SCENARIO), "--out", str(work / "base"))
    if code != 0:
        sys.exit(f"the base run failed: {err}")
    arts = {k: work / "base" / f"{k}.mcap" for k in ("pre", "post", "sim")}
    root = os.geteuid() == 0
    categories: dict[str, Callable[[], None]] = {
        "clobber": lambda: clobber(c, work, arts),
        "damaged": lambda: damaged(c, work, arts, a.flips, rng),
        "yaml": lambda: yaml_inputs(c, work),
        "fuzzed": lambda: fuzzed(c, work, a.examples),
        "paths": lambda: paths(c, work, arts, root),
        "interrupts": lambda: interrupts(c, work, rng, a.repeats),
        "caching": lambda: caching(c, work),
        "concurrency": lambda: concurrency(c, work),
    }
    chosen = [x for x in a.only.split(",") if x] or list(categories)
    for name in chosen:
        print(f"== {name}", flush=True)
        categories[name]()
    by: dict[str, list[Outcome]] = defaultdict(list)
    for o in c.outcomes:
        by[o.category].append(o)
    print("\n| category | cases tried | handled |\n|---|---|---|")
    for name, os_ in by.items():
        print(f"| {name} | {len(os_)} | {sum(o.handled for o in os_)} |")
    (a.out / "fault_injection.json").write_text(json.dumps([asdict(o) for o in c.outcomes], indent=1))
    bad = [o for o in c.outcomes if not o.handled]
    for o in bad:
        print(f"NOT HANDLED: {o.category}: {o.case}: {o.why}")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
