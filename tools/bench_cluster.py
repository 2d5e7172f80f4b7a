#!/usr/bin/env python3
"""Benchmark of campaigns through an external Dask scheduler; prints a Markdown table. Not a test.

Usage: .venv/bin/python tools/bench_cluster.py [--env VENV] [--tasks N] [--scaling-runs N] [--repeat K]

The scheduler and the workers are separate `dask` processes from a virtual environment holding only the
ims-fmu-tools wheel of target/wheels (tools/cluster_procs.py; a new one in a temporary directory unless --env
names one made before, e.g. by an earlier run: its path is printed), and the campaigns are submitted with
that environment's `ims-campaign --scheduler`. Times are the campaign's own (campaign.json: first
submission to last result, the FMU bundle's scatter included), best of --repeat.

  per-task overhead  N Case 3 runs of 0.25 s (50 steps) with --batch 1 on one worker: wall time per task
                     minus the runner's own time per run (campaign.json mean_run_s); the same on a
                     LocalCluster of one worker for comparison
  1 -> 2 workers     --scaling-runs Case 1 runs (the campaign's default batches) on the external scheduler
                     with one worker, then with a second one added: the speed-up
"""

import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile

import cluster_procs as CP

from ims_batch import fmus

FMU_DIR = CP.ROOT / "target" / "fmu"
TINY = """
[experiment]
case = 3
master = "gauss-seidel"
stop = 0.25
runs = {n}
seed = 1
[plant]
m = {{ uniform = [350.0, 450.0] }}
"""
CASE1 = """
[experiment]
case = 1
master = "gauss-seidel"
runs = {n}
seed = 1
[plant]
m = {{ uniform = [350.0, 450.0] }}
"""


def campaign(bin_dir, client, text, *args):
    """campaign.json of one `ims-campaign` run in `client` (which holds the FMUs)."""
    (client / "spec.toml").write_text(text)
    out = client / "out"
    r = subprocess.run(
        [str(bin_dir / "ims-campaign"), "spec.toml", "--out", str(out), "--fmu-dir", ".", "--no-progress", *args],
        cwd=client,
        env=CP.clean_env(bin_dir, client),
        capture_output=True,
        text=True,
    )
    if r.returncode != 0:
        raise RuntimeError(f"ims-campaign failed:\n{r.stdout}{r.stderr}")
    return json.loads((out / "campaign.json").read_text())


def best(k, fn):
    runs = [fn() for _ in range(k)]
    return min(runs, key=lambda i: i["wall_s"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--env", default=None, help="a virtual environment with the wheel (default: a new one)")
    ap.add_argument("--tasks", type=int, default=400, help="tasks of the per-task overhead campaign (default 400)")
    ap.add_argument("--scaling-runs", type=int, default=1000, help="runs of the 1 -> 2 worker campaign")
    ap.add_argument("--repeat", type=int, default=3, help="best of K campaigns (default 3)")
    args = ap.parse_args(argv)
    log = lambda m: print(m, file=sys.stderr, flush=True)  # noqa: E731
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="ims-bench-cluster-"))
    if args.env:
        bin_dir = pathlib.Path(args.env) / "bin"
    else:
        log(f"installing {CP.newest_wheel().name} into {tmp / 'venv'} (pass --env {tmp / 'venv'} next time)")
        bin_dir = CP.wheel_env(CP.newest_wheel(), tmp / "venv")
    client = tmp / "client"
    client.mkdir()
    for name in fmus.NAMES:
        (client / name).write_bytes((FMU_DIR / name).read_bytes())
    load0 = os.getloadavg()
    rows = []
    tiny = TINY.format(n=args.tasks)
    local = best(args.repeat, lambda: campaign(bin_dir, client, tiny, "--workers", "1", "--batch", "1"))
    with CP.Cluster(bin_dir, tmp / "cluster") as c:
        c.start_scheduler()
        c.add_worker("w1")
        ext = best(args.repeat, lambda: campaign(bin_dir, client, tiny, "--scheduler", c.address, "--batch", "1"))
        for name, info in (("LocalCluster, 1 worker", local), ("external scheduler, 1 worker", ext)):
            per_task = info["wall_s"] / info["runs"]
            rows.append(
                (name, info["runs"], per_task * 1e3, info["mean_run_s"] * 1e3, (per_task - info["mean_run_s"]) * 1e3)
            )
            log(f"  {name}: {info['runs']} tasks in {info['wall_s']:.2f} s")
        case1 = CASE1.format(n=args.scaling_runs)
        one = best(args.repeat, lambda: campaign(bin_dir, client, case1, "--scheduler", c.address))
        log(f"  1 worker: {args.scaling_runs} Case 1 runs in {one['wall_s']:.2f} s")
        c.add_worker("w2")
        two = best(args.repeat, lambda: campaign(bin_dir, client, case1, "--scheduler", c.address))
        log(f"  2 workers: {args.scaling_runs} Case 1 runs in {two['wall_s']:.2f} s")
    print(
        f"\nPer-task overhead, {args.tasks} tasks of one Case 3 run (0.25 s, 50 steps), --batch 1, best of "
        f"{args.repeat}; load average {load0} -> {os.getloadavg()}\n"
    )
    print("| cluster | tasks | wall ms/task | runner ms/run | overhead ms/task |")
    print("|---|---|---|---|---|")
    for name, n, w, r, o in rows:
        print(f"| {name} | {n} | {w:.2f} | {r:.2f} | {o:.2f} |")
    print(
        f"\nExternal scheduler, {args.scaling_runs} Case 1 runs (batches of {one['batch']} and {two['batch']}), "
        f"best of {args.repeat}: 1 worker {one['wall_s']:.2f} s ({one['runs_per_s']:.0f} runs/s), 2 workers "
        f"{two['wall_s']:.2f} s ({two['runs_per_s']:.0f} runs/s): speed-up {one['wall_s'] / two['wall_s']:.2f}x; "
        f"load average {os.getloadavg()}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
