#!/usr/bin/env python3
"""Benchmark of the campaign runners on Case 1 (C1, Gauss-Seidel, 5 ms, 1400 steps); prints a Markdown table.

Usage: .venv/bin/python tools/bench_campaign.py [--runs N] [--scaling-runs N] [--before COMMIT] [--skip-scaling]

  fmpy harness   ims_cosim.run as the paper's reproduction uses it (FMUs loaded once, reset per run)
  fmpy before    the harness as of COMMIT (default 3701092: extract and instantiate three FMUs per run),
                 loaded from git history
  native         the ims-runner process through the campaign backend (JSON request, the metric signals
                 back as base64), one process
  Dask 1 -> 2    a campaign of N runs (native runner, plant tolerance as the campaign default) on a
                 LocalCluster of 1 and of 2 workers: wall time from the first submission to the last result;
                 next to it the same N runs in one bare runner process and split over two concurrent ones,
                 the scaling the machine's cores allow at that moment

CPU time is the process's own (with the runner's child process for "native"): on a shared machine it
counts only the cycles the runs got; wall time includes waiting for the cores. The load average is printed.
Not a test: nothing is asserted.
"""

import argparse
import importlib.util
import os
import pathlib
import resource
import subprocess
import sys
import tempfile
import time

from ims_batch import backends
from ims_batch import campaign as C
from ims_batch import spec as S
from ims_cosim import run

ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"


def cpu():
    s, c = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return s.ru_utime + s.ru_stime + c.ru_utime + c.ru_stime


def child_cpu_of(pid):
    """CPU seconds of a running child process (utime + stime from /proc)."""
    fields = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def timed(fn, n, extra_cpu=lambda: 0.0):
    fn()  # warm-up: loads the FMUs
    w0, c0, e0 = time.perf_counter(), cpu(), extra_cpu()
    for _ in range(n):
        fn()
    return (time.perf_counter() - w0) / n, (cpu() - c0 + extra_cpu() - e0) / n


def old_harness(commit):
    src = subprocess.run(
        ["git", "show", f"{commit}:tools/ims_cosim/cosim.py"], cwd=ROOT, check=True, capture_output=True, text=True
    ).stdout
    d = pathlib.Path(tempfile.mkdtemp())
    (d / "cosim_before.py").write_text(src)
    spec = importlib.util.spec_from_file_location("cosim_before", d / "cosim_before.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.run


def scaling(n_runs, log):
    text = f"""
[experiment]
case = 1
master = "gauss-seidel"
runs = {n_runs}
seed = 1
[plant]
m = {{ uniform = [350.0, 450.0] }}
"""
    spec = S.parse(text, FMU_DIR)
    out = {}
    for workers in (1, 2):
        walls = []
        for _ in range(2):
            d = tempfile.mkdtemp()
            C.execute(spec, d, workers=workers, fmu_dir=FMU_DIR, progress=False, log=lambda *_: None)
            walls.append(__import__("json").loads((pathlib.Path(d) / "campaign.json").read_text())["wall_s"])
        out[workers] = min(walls)
        log(f"  {workers} worker(s): {n_runs} runs in {out[workers]:.2f} s (best of 2)")
    return out


def bare_processes(n_runs, log):
    """Wall time of n_runs Case 1 runs in one runner process, and split over two concurrent ones: what the
    machine's cores give right now, without Dask."""
    import threading

    cfg = {
        "case": 1,
        "master": "gauss-seidel",
        "controller": {"mode": 1},
        "plant": {"tolerance": S.CAMPAIGN_TOLERANCE},
        "record": ["t", "x", "x_d", "P1", "P2", "fault", "F_hat"],
    }
    walls = {}
    for procs in (1, 2):
        ps = [backends.NativeProcess(backends.native_binary(), FMU_DIR) for _ in range(procs)]
        for p in ps:
            p.request([cfg])  # loads the FMUs
        t0 = time.perf_counter()
        threads = [threading.Thread(target=p.request, args=([cfg] * (n_runs // procs),)) for p in ps]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        walls[procs] = time.perf_counter() - t0
        for p in ps:
            p.close()
        log(f"  {procs} bare runner process(es): {n_runs} runs in {walls[procs]:.2f} s")
    return walls


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=50, help="runs per measurement (default 50)")
    ap.add_argument("--before", default="3701092", help="commit of the harness before the rework")
    ap.add_argument("--scaling-runs", type=int, default=1000, help="runs of the 1 -> 2 worker campaign")
    ap.add_argument("--skip-scaling", action="store_true")
    args = ap.parse_args(argv)
    log = lambda m: print(m, file=sys.stderr)  # noqa: E731
    log(f"load average before: {os.getloadavg()}")
    rows = []
    backends.build_native(log)
    w, c = timed(lambda: run(1, mode=1, fmu_dir=FMU_DIR), args.runs)
    rows.append(("fmpy harness (ims_cosim.run)", w, c))
    before = old_harness(args.before)
    w, c = timed(lambda: before(1, mode=1, fmu_dir=FMU_DIR), max(5, args.runs // 5))
    rows.append((f"fmpy harness as of {args.before}", w, c))
    cfg = {
        "case": 1,
        "master": "gauss-seidel",
        "controller": {"mode": 1},
        "record": ["t", "x", "x_d", "P1", "P2", "fault", "F_hat"],
    }
    proc = backends._native(FMU_DIR)
    w, c = timed(lambda: backends.run_native([cfg], FMU_DIR), args.runs, lambda: child_cpu_of(proc.proc.pid))
    rows.append(("native runner via the campaign backend", w, c))
    cfg8 = dict(cfg, plant={"tolerance": 1e-8})
    w, c = timed(lambda: backends.run_native([cfg8], FMU_DIR), args.runs, lambda: child_cpu_of(proc.proc.pid))
    rows.append(("native, plant tolerance 1e-8", w, c))
    print(f"\nCase 1 (C1, Gauss-Seidel, 1400 steps), {args.runs} runs each; load average {os.getloadavg()}\n")
    print("| path | wall ms/run | CPU ms/run | runs/s/core (CPU) |")
    print("|---|---|---|---|")
    for name, w, c in rows:
        print(f"| {name} | {w * 1e3:.2f} | {c * 1e3:.2f} | {1 / c:.0f} |")
    if not args.skip_scaling:
        log("Dask scaling (native runner, campaign default tolerance):")
        bare = bare_processes(args.scaling_runs, log)
        s = scaling(args.scaling_runs, log)
        print(
            f"\nDask LocalCluster, {args.scaling_runs} Case 1 runs: 1 worker {s[1]:.2f} s "
            f"({args.scaling_runs / s[1]:.0f} runs/s), 2 workers {s[2]:.2f} s ({args.scaling_runs / s[2]:.0f} "
            f"runs/s): speed-up {s[1] / s[2]:.2f}x; two bare runner processes without Dask: "
            f"{bare[1] / bare[2]:.2f}x (what the cores give now); load average {os.getloadavg()}"
        )


if __name__ == "__main__":
    sys.exit(main())
