"""Per-run metrics of a campaign, from the recorded signals (one definition for every runner).

Each metric names the signals it needs; windowed metrics use the samples with t0 <= t <= t1 of the spec's
`experiment.window` (default: the whole run). Units are in the names. The window and the reductions (RMS,
max |.|, total variation) are ims_cosim.metrics', the one definition every metrics module of the tools uses.
"""

from dataclasses import dataclass

import numpy as np

from ims_cosim import metrics as M


@dataclass(frozen=True)
class Metric:
    signals: tuple
    doc: str
    fn: object
    windowed: bool = True
    integer: bool = False


def _e(d):
    return d["x"] - d["x_d"]


def _tv_rate(d):
    u, t = d["u_v1"], d["t"]
    return M.tv_of(u) / (t[-1] - t[0]) if u.size > 1 else float("nan")


METRICS = {
    "rms_e_mm": Metric(("x", "x_d"), "RMS of the tracking error x - x_d (mm)", lambda d: 1e3 * M.rms_of(_e(d))),
    "max_abs_e_mm": Metric(("x", "x_d"), "max |x - x_d| (mm)", lambda d: 1e3 * M.max_abs_of(_e(d))),
    "final_abs_e_mm": Metric(
        ("x", "x_d"), "|x - x_d| at the end of the run (mm)", lambda d: 1e3 * abs(float(_e(d)[-1])), windowed=False
    ),
    "rms_z1_mm": Metric(("z1",), "RMS of the controller's z1 = x - x_r (mm)", lambda d: 1e3 * M.rms_of(d["z1"])),
    "P_max_MPa": Metric(
        ("P1", "P2"),
        "highest chamber pressure (MPa)",
        lambda d: 1e-6 * float(max(d["P1"].max(), d["P2"].max())) if d["P1"].size else float("nan"),
    ),
    "P_min_MPa": Metric(
        ("P1", "P2"),
        "lowest chamber pressure (MPa)",
        lambda d: 1e-6 * float(min(d["P1"].min(), d["P2"].min())) if d["P1"].size else float("nan"),
    ),
    "fault_samples": Metric(
        ("fault",),
        "samples with the controller's fault output set",
        lambda d: int(np.count_nonzero(d["fault"])),
        integer=True,
    ),
    "F_hat_final_N": Metric(
        ("F_hat",),
        "the controller's load estimate at the end of the run (N)",
        lambda d: float(d["F_hat"][-1]),
        windowed=False,
    ),
    "F_hat_error_final_N": Metric(
        ("F_hat", "F_ext"),
        "F_hat - F_ext at the end of the run (N)",
        lambda d: float(d["F_hat"][-1] - d["F_ext"][-1]),
        windowed=False,
    ),
    "x_pp_um": Metric(
        ("x",),
        "peak-to-peak of the plant's x (um)",
        lambda d: 1e6 * float(np.ptp(d["x"])) if d["x"].size else float("nan"),
    ),
    "tv_u_v1_per_s": Metric(("u_v1", "t"), "total variation of u_v1 per second (1/s)", _tv_rate),
}


def compute(names, signals, window):
    """{name: value} of the metrics `names` from `signals` ({name: array}, with `t`)."""
    mask = M.window(signals, *window)
    inside = {k: v[mask] for k, v in signals.items()}
    out = {}
    for name in names:
        m = METRICS[name]
        out[name] = m.fn(inside if m.windowed else signals)
    return out
