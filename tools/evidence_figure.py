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

from ims_cosim.figures import compact_copy  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
STEPS = (8, 16, 32)  # the campaign's pulling steps [kN]


def evidence(path):
    subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "ims-control", "--example", "quadrants", "--",
         "--step-evidence", "--csv", str(path)],
        cwd=ROOT, check=True,
    )  # fmt: skip
    rows = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.setdefault(r["kind"], []).append((float(r["x"]), float(r["a"]), float(r["b"])))
    return rows


def plot(rows, out):
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    level = {k: rows[k][0] for k in ("held_at_rest", "rest_ceiling", "p2_ceiling")}
    f, gs, j = zip(*rows["step_p1_rest"])
    a.plot(f, gs, label="needed, one sample blind (Gauss-Seidel, 5 ms)")
    a.plot(f, j, label="needed, two samples blind (Jacobi, 10 ms)")
    p_eps = level["held_at_rest"][1]
    a.axhline(p_eps, color="k", ls="--", lw=1, label=f"held at rest by default (P_eps = {p_eps:g} MPa)")
    a.axhline(level["rest_ceiling"][1], color="r", ls=":", lw=1, label="most at rest with P2 <= 0.9 Ps")
    for s in STEPS:
        a.axvline(s, color="0.8", lw=0.8, zorder=0)
    a.set(xlabel="load suddenly pulling the rod [kN]", ylabel="chamber-1 pressure at rest [MPa]",
          title="a pulling step: P1 >= 0.3 MPa until the controller answers")  # fmt: skip
    a.legend(fontsize=8)
    v, p32, p16 = zip(*rows["retract_p2"])
    b.plot(v, p32, label="needed against +32 kN")
    b.plot(v, p16, label="needed against +16 kN")
    v_max, p2_ceiling, _ = level["p2_ceiling"]
    b.axhline(p2_ceiling, color="r", ls=":", lw=1, label="0.9 Ps")
    b.axvline(v_max, color="0.8", lw=0.8, zorder=0)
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
