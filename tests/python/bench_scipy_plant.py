"""Right-hand-side evaluations per simulated second that scipy's solvers need on the plant
(Case-1-like open-loop profile, 7 s at 5 ms steps, integration restarted at every
communication point as in co-simulation) to reach the accuracy of the Rust default.

usage: python bench_scipy_plant.py [--target 3.3e-7] [--profile case1]
The target is the worst relative error in x, P1, P2 that the Rust plant reaches at its default
tolerance on this profile (README of physics/ims-hydraulics); for each method the loosest
rtol in a decade ladder that meets it is reported.
"""

import argparse
import time

from plant_profiles import H, sampled
from plant_reference import Params, reference_atol, relative_errors, simulate


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--target", type=float, default=3.3e-7)
    ap.add_argument("--profile", default="case1")
    ap.add_argument("--methods", default="RK45,DOP853,LSODA,Radau,BDF")
    args = ap.parse_args()
    x0, inputs = sampled(args.profile)
    p = Params(x0=x0)
    duration = len(inputs) * H
    ref, _, _ = simulate(p, inputs, H, method="DOP853", rtol=1e-12, atol=reference_atol(p, 1e-14))
    print(f"profile {args.profile}, {duration:.1f} s, target worst rel. error {args.target:.1e}")
    print(f"{'method':8} {'rtol':>8} {'worst err':>10} {'nfev':>9} {'nfev/s':>9} {'wall s':>7}")
    for method in args.methods.split(","):
        found = None
        for rtol in [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12]:
            t0 = time.perf_counter()
            try:
                out, _, nfev = simulate(p, inputs, H, method=method, rtol=rtol, atol=reference_atol(p, rtol))
            except RuntimeError as e:
                print(f"{method:8} {rtol:8.0e} failed: {e}")
                continue
            wall = time.perf_counter() - t0
            err = relative_errors(out[:, :4], ref[:, :4])
            worst = max(err["x"], err["P1"], err["P2"])
            if worst <= args.target:
                found = (rtol, worst, nfev, wall)
                break
            if wall > 300:
                break
        if found is None:
            print(f"{method:8} {'-':>8} {'not reached':>10}")
        else:
            rtol, worst, nfev, wall = found
            print(f"{method:8} {rtol:8.0e} {worst:10.2e} {nfev:9d} {nfev / duration:9.0f} {wall:7.1f}")


if __name__ == "__main__":
    main()
