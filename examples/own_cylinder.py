"""Your own cylinder and trajectory, from the datasheet to a closed loop in two calls.

The cylinder: bore 50 mm, rod 28 mm, stroke 400 mm, 160 bar over a 1 bar (absolute) tank, 100 kg
(80-150 kg), valve 1 rated 40 l/min at 35 bar per edge, valve 2 given as kv; sampled at T_s = 2 ms. The
move: 50 mm -> 350 mm from 0.5 s, 0.2 m/s cruise, 1 m/s2, against a 5 kN load from 0.2 s.

1. `fmu-build parameter-set` turns the datasheet into ImsScenario.ssv, ImsController.ssv and ImsPlant.ssv
   (the same cylinder for both, the plant started at the controller's rod pressure and at the reference,
   T_s), and an SSP of the loop after checking the move against the cylinder's force and stroke.
2. `ims_cosim.run` runs the loop with these parameter sets and your x_d(t) and F_ext(t).

Run from the repository root after building the FMUs (`cargo run --release -p fmu-build`):
    .venv/bin/python examples/own_cylinder.py [--out DIR]
"""

import argparse
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

from ims_cosim import run  # noqa: E402

T_S = 0.002
X0, X1, T0, V, A = 0.05, 0.35, 0.5, 0.2, 1.0  # m, m, s, m/s, m/s2
LOAD, T_LOAD = -5e3, 0.2  # N (resisting extension), s

DATASHEET = [
    "--bore-mm",
    "50",
    "--rod-mm",
    "28",
    "--stroke-mm",
    "400",
    "--dead-volume-head-l",
    "0.2",
    "--dead-volume-rod-l",
    "0.2",
    "--supply-bar-abs",
    "161",
    "--tank-bar-abs",
    "1",
    "--valve1-flow-lpm",
    "40",
    "--valve1-dp-bar",
    "35",
    "--valve2-kv",
    "3.5e-7",
    "--mass-kg",
    "100",
    "--mass-min-kg",
    "80",
    "--mass-max-kg",
    "150",
    "--load-min-n",
    "-10000",
    "--load-max-n",
    "10000",
    "--sample-time-ms",
    str(T_S * 1e3),
    "--move-from-mm",
    str(X0 * 1e3),
    "--move-to-mm",
    str(X1 * 1e3),
    "--move-start-s",
    str(T0),
    "--move-speed-m-per-s",
    str(V),
    "--move-accel-m-per-s2",
    str(A),
    "--load-n",
    str(LOAD),
    "--load-start-s",
    str(T_LOAD),
]


def x_d(t):
    """The trapezoidal move [m]: accelerate, cruise, decelerate."""
    t_acc = V / A
    t_end = T0 + t_acc + (X1 - X0) / V
    if t < T0:
        return X0
    if t < T0 + t_acc:
        return X0 + 0.5 * A * (t - T0) ** 2
    if t < t_end - t_acc:
        return X0 + 0.5 * A * t_acc**2 + V * (t - T0 - t_acc)
    if t < t_end:
        return X1 - 0.5 * A * (t_end - t) ** 2
    return X1


def F_ext(t):
    """The external load [N], positive in +x."""
    return LOAD if t >= T_LOAD else 0.0


def parameter_sets(out):
    """Writes out/Ims*.ssv and out/own.ssp with fmu-build; returns the directory."""
    cmd = [
        "cargo",
        "run",
        "--release",
        "--locked",
        "-q",
        "-p",
        "fmu-build",
        "--",
        "parameter-set",
        *DATASHEET,
        "--out",
        str(out),
        "--ssp",
        str(out / "own.ssp"),
    ]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(r.stderr)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "target" / "examples" / "own_cylinder")
    args = ap.parse_args(argv)
    sets = parameter_sets(args.out)
    r = run(
        x_d=x_d,
        F_ext=F_ext,
        h=T_S,
        stop=4.0,
        master="jacobi",
        controller=sets / "ImsController.ssv",
        plant=sets / "ImsPlant.ssv",
    )
    e_plan = abs(r["x"] - r["x_r"]).max()
    e_end = abs(r["x"][-1] - X1)
    faults = int((r["fault"] != 0).sum())
    print(
        f"max |x - x_r| = {e_plan * 1e3:.3f} mm, |x - x_end| at 4 s = {e_end * 1e3:.4f} mm, "
        f"fault samples = {faults}, P1 max = {r['P1'].max() * 1e-5:.1f} bar (absolute)"
    )
    return r


if __name__ == "__main__":
    main()
