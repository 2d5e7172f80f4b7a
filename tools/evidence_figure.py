#!/usr/bin/env python3
"""The figure of what the valves can deliver against what the open quadrant rows need (docs/robustness.md,
"What is out of reach, and why"): docs/figures/robustness/out_of_reach.png.

Left: the chamber-1 pressure at rest that rides out a load suddenly pulling the rod while the valves are as
they were for one sample (Gauss-Seidel, 5 ms) or two (Jacobi), from the plant's own equations
(`cargo run --release -p ims-control --example quadrants -- --step-evidence --csv FILE`), against what the
controller holds at rest by default (P_eps) and the most it can hold with the rod side at 0.9 Ps. Right: the
rod pressure that retracting against a pulling load needs with valve 1 fully open, against 0.9 Ps.

    .venv/bin/python tools/evidence_figure.py [--out docs/figures/robustness/out_of_reach.png]
"""

import argparse
import csv
import pathlib
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from ims_cosim.figures import compact_copy  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
PS = 20.0  # supply [MPa], the plant's default
A1, A2 = 6.361725123519331e-3, 0.0030638068194869107  # the plant's areas [m^2]
P_EPS = 1.5  # the controller's chamber-1 floor at rest [MPa] (ControllerParams::P_eps)
STEPS = (8, 16, 32)  # the campaign's pulling steps [kN]
V_MAX = 0.5  # the planner's speed limit [m/s]


def evidence(path):
    subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "ims-control", "--example", "quadrants", "--",
         "--step-evidence", "--csv", str(path)],
        cwd=ROOT, check=True,
    )  # fmt: skip
    rows = {"step_p1_rest_MPa": [], "retract_p2_MPa": []}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows[r["kind"]].append((float(r["x"]), float(r["y5ms"]), float(r["y10ms"])))
    return rows


def plot(rows, out):
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    f, gs, j = zip(*rows["step_p1_rest_MPa"])
    a.plot(f, gs, label="needed, one sample blind (Gauss-Seidel, 5 ms)")
    a.plot(f, j, label="needed, two samples blind (Jacobi, 10 ms)")
    a.axhline(P_EPS, color="k", ls="--", lw=1, label=f"held at rest by default (P_eps = {P_EPS} MPa)")
    a.axhline(0.9 * PS * A2 / A1, color="r", ls=":", lw=1, label="most at rest with P2 <= 0.9 Ps")
    for s in STEPS:
        a.axvline(s, color="0.8", lw=0.8, zorder=0)
    a.set(xlabel="load suddenly pulling the rod [kN]", ylabel="chamber-1 pressure at rest [MPa]",
          title="a pulling step: P1 >= 0.3 MPa until the controller answers")  # fmt: skip
    a.legend(fontsize=8)
    v, p32, p16 = zip(*rows["retract_p2_MPa"])
    b.plot(v, p32, label="needed against +32 kN")
    b.plot(v, p16, label="needed against +16 kN")
    b.axhline(0.9 * PS, color="r", ls=":", lw=1, label="0.9 Ps")
    b.axvline(V_MAX, color="0.8", lw=0.8, zorder=0)
    b.set(xlabel="retraction speed [m/s]", ylabel="rod pressure P2 [MPa]",
          title="retracting: valve 1 fully open, P2*A2 = P1*A1 + F + b*v")  # fmt: skip
    b.legend(fontsize=8)
    fig.tight_layout()
    with tempfile.TemporaryDirectory() as d:
        full = pathlib.Path(d) / out.name
        fig.savefig(full, dpi=110)
        compact_copy(full, out)
    plt.close(fig)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "docs/figures/robustness/out_of_reach.png")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as d:
        rows = evidence(pathlib.Path(d) / "evidence.csv")
    print(plot(rows, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
