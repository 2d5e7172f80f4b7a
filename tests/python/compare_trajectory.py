"""Compares the Rust physics (CSV from `cargo run --example trajectory`) with plant_reference.

usage: python compare_trajectory.py file.csv [more.csv ...]
Exit code 1 if any relative error in x, P1, P2 exceeds 1e-6.
"""

import json
import sys
import time

import numpy as np
from plant_reference import Params, relative_errors, simulate

H = 0.005


def load(path):
    meta = {}
    rows = []
    header = None
    with open(path) as f:
        for line in f:
            if line.startswith("# "):
                key, _, val = line[2:].partition(" ")
                meta[key] = json.loads(val)
            elif header is None:
                header = line.strip().split(",")
            else:
                rows.append([float(c) for c in line.split(",")])
    data = np.array(rows)
    return meta, {n: data[:, i] for i, n in enumerate(header)}


def main(paths):
    worst = 0.0
    for path in paths:
        meta, d = load(path)
        p = Params.from_dict(meta["params"])
        s0 = meta["state0"]
        y0 = [s0["x"], s0["v"], s0["P1"], s0["P2"], s0["s1"], s0["s2"]]
        inputs = np.column_stack([d["u_v1"], d["u_v2"], d["F_ext"]])
        t0 = time.perf_counter()
        ref, aux, nfev = simulate(p, inputs, H, y0=y0)
        wall = time.perf_counter() - t0
        test = np.column_stack([d["x"], d["v"], d["P1"], d["P2"]])
        err = relative_errors(test, ref[1:, :4])
        worst = max(worst, err["x"], err["P1"], err["P2"])
        aux_err = float(np.max(np.abs(d["x_ddot"] - aux[:, 0]) / np.maximum(np.abs(aux[:, 0]), 1.0)))
        print(
            f"{path}: tau={p.tau_spool} "
            + " ".join(f"{k}={v:.2e}" for k, v in err.items())
            + f" x_ddot={aux_err:.2e}; x {ref[:, 0].min():.3f}..{ref[:, 0].max():.3f} m, "
            f"P1 {ref[:, 2].min() / 1e6:.3f}..{ref[:, 2].max() / 1e6:.2f} MPa, "
            f"P2 {ref[:, 3].min() / 1e6:.3f}..{ref[:, 3].max() / 1e6:.2f} MPa; ref nfev {nfev} ({wall:.1f} s)"
        )
    print(f"worst relative error (x, P1, P2): {worst:.3e}")
    return 0 if worst < 1e-6 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
