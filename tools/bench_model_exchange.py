#!/usr/bin/env python3
"""Benchmark of model exchange against co-simulation: the plant's derivative evaluation in ns, then the Case 1
closed loop (C1, 7 s, T_s = 5 ms) in both interfaces, in one run; prints a Markdown table.

Usage: .venv/bin/python tools/bench_model_exchange.py [--runs N] [--skip-cargo]

  derivatives      `cargo bench -p ims-plant-fmu --bench derivatives`: ns per evaluation of the plant's
                   equations, pure and through the C ABI (fmi2SetTime + fmi2SetContinuousStates +
                   fmi2GetDerivatives)
  CS Gauss-Seidel  ims_cosim.run: the plant integrates itself (Dormand-Prince 5(4) at 1e-11) inside fmi2DoStep
  CS sampled       ims_cosim.me.run_cs_sampled: the same FMUs through fmpy's FMU2Slave, controller first
  ME (CVode)       ims_cosim.me.run_me: fmpy's FMU2Model, the plant's states by fmpy's CVode (BDF, rtol 1e-10),
                   the load fed at every right-hand side, restarts at every time event
Median wall time and CPU time of N runs each (default 5), and
max |x - x_CS| against the sampled co-simulation loop. Not a test: nothing is asserted.
"""

import argparse
import os
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import numpy as np  # noqa: E402

from ims_cosim import run  # noqa: E402
from ims_cosim.me import run_cs_sampled, run_me  # noqa: E402


def _timed(f, runs):
    wall, cpu, out = [], [], None
    for _ in range(runs):
        t0, c0 = time.perf_counter(), time.process_time()
        out = f()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return float(np.median(wall)), float(np.median(cpu)), out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--skip-cargo", action="store_true", help="do not run the Rust derivative bench")
    a = ap.parse_args()
    fmu_dir = ROOT / "target" / "fmu"
    if not a.skip_cargo:
        out = subprocess.run(
            ["cargo", "bench", "-q", "-p", "ims-plant-fmu", "--bench", "derivatives"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        print(out.strip())
        print()
    print(f"load average {os.getloadavg()[0]:.2f}; Case 1, C1, 7 s at T_s = 5 ms; median of {a.runs} runs")
    print()
    rows = []
    ref = run_cs_sampled(1, mode=1, fmu_dir=fmu_dir)
    for name, f in [
        ("CS Gauss-Seidel (ims_cosim.run)", lambda: run(1, mode=1, fmu_dir=fmu_dir)),
        ("CS sampled (run_cs_sampled)", lambda: run_cs_sampled(1, mode=1, fmu_dir=fmu_dir)),
        ("ME, CVode (run_me)", lambda: run_me(1, mode=1, fmu_dir=fmu_dir)),
    ]:
        wall, cpu, d = _timed(f, a.runs)
        dx = float(np.max(np.abs(d["x"] - ref["x"])))
        rows.append((name, wall, cpu, dx))
    print("| loop | wall per run | CPU per run | max abs(x - x_CS sampled) |")
    print("|---|---|---|---|")
    for name, wall, cpu, dx in rows:
        print(f"| {name} | {wall * 1e3:.0f} ms | {cpu * 1e3:.0f} ms | {dx:.2g} m |")


if __name__ == "__main__":
    main()
