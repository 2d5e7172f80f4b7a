"""Metrics and targets of the robustness campaign (tools/robustness.py), from recorded signals only.

Pure functions of a run's signals (a dict of numpy arrays, one sample per communication point, with at least
`RECORDED`), so any runner that records those signals (fmpy's `ims_cosim.run` or a native one) gets the same
numbers. `run_metrics(signals, case)` gives one flat dict per run; `evaluate(records, n_plants)` turns the
records of a campaign into the table rows with the targets (docs/robustness.md defines each one).

Units in the metric dicts are SI (m, Pa, s) except where the key says otherwise.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from . import metrics as M
from .cases import STOP
from .reference import Reference
from .robust_sets import SETS

RECORDED = ("t", "x", "x_dot", "P1", "P2", "x_d", "x_r", "x_r_dot", "z1", "u_v1", "u_v2", "F_hat", "F_ext", "fault")

PS = M.PS  # plant supply pressure (Pa)
RMS_WINDOW = (2.0, 7.0)  # Case 1, from the load step on
HOLD_LENGTH = SETS["hold"]["length"]  # the final hold of each case: its last HOLD_LENGTH seconds, at rest
HOLD = {case: (stop - HOLD_LENGTH, stop) for case, stop in STOP.items()}
HOLD_P2P_MAX = SETS["hold"]["p2p_max"]  # peak-to-peak of the plant's true x in the hold (m), strictly below
HOLD_TV_MAX = SETS["hold"]["tv_max"]  # TV(u_v1) / window length in the hold (1/s), strictly below
LOAD_BAND = 0.05  # |F_hat - F_ext| <= 5 % of the 32 kN load ...
NOMINAL_LOAD_ENTRY = 0.75  # ... entered no later than this after the step (s), nominal
SENSING_LOAD_ENTRY = 1.5  # ... with realistic sensing (s)
NOMINAL_RMS = {"gauss-seidel": 0.13e-3, "jacobi": 0.20e-3}
SENSING_RMS_Z1 = 0.5e-3
P_LOW = 0.5e6  # valve dynamics: both pressures within [P_LOW, P_HIGH]
P_HIGH = 0.9 * PS
MC_RMS_P95 = 1.0e-3
MC_RMS_WORST = 2.0e-3
MC_SETTLE_TOL = M.SETTLE_TOL  # Case 3 within 0.5 mm of the target ...
MC_SETTLE_BY = 2.5  # ... from 2.5 s on
MC_SHARE = 0.95  # "in at least 95 of 100 plants"
# Four quadrants and what a real machine adds (the sets' [quadrants] and [realism]).
QUAD_P_LOW = 0.3e6  # both pressures >= this absolute pressure (Pa) ...
QUAD_P_HIGH = P_HIGH  # ... and <= 0.9 Ps at every sample
QUAD_RMS, QUAD_MAX = 0.15e-3, 1.0e-3  # constant loads on Case 1: RMS and max |x - x_d| over the run (m)
STEP_RMS, STEP_MAX = 0.2e-3, 2.0e-3  # load steps at 2 s: RMS and max over [2, 7] s (m)
SINE_RMS = 0.3e-3  # the sine load: RMS over the run (m)
CASE3_SETTLE_BY, CASE3_FINAL = 2.5, 0.1e-3  # Case 3: within 0.5 mm of the target by 2.5 s; final error (m)
REAL_RMS, REAL_END = 0.3e-3, 50e-6  # realism: Case 1 RMS over [2, 7] s; |x - x_d| at the end, Cases 1, 3 (m)
IFACE_JUMP, IFACE_OVERSHOOT, IFACE_MAX_E = 0.1, 1.0e-3, 2.0e-3  # re-enabling step of u_v1; overshoot; mode switch
V_MAX_LOWERED = SETS["interface"]["v_max"]["events"][0]["controller"]["v_max"]  # m/s
NOT_MET = dict(SETS.get("not_met", {}))  # target key -> why the default controller does not meet it
MARGIN_RMS = 2.0e-3
MARGIN_P_MAX = PS
MARGIN_LOAD_FINAL = 0.10
REFS = SETS["references"]
STEPS = SETS["master_steps"]


def window(d, t0, t1):
    return M.window(d, t0, t1)


def rms_error(d, t0, t1):
    """RMS(x - x_d) over [t0, t1], with the plant's true x."""
    w = window(d, t0, t1)
    return M.rms_of(d["x"][w] - d["x_d"][w])


def rms_z1_ctrl(d, t0, t1):
    """RMS of the controller's own z1 output (its measured x minus its plan) over [t0, t1].

    Not the true error: with a delayed sensor it compares the plan with an old position, and under a Jacobi
    master a row holds the output of the previous sample. The targets use `rms_error` (in Case 1 the plan
    equals the reference, so RMS(x - x_d) is the true z1, aligned in time under every master)."""
    return M.rms(d, "z1", t0, t1)


def peak_to_peak(d, col, t0, t1):
    return float(np.ptp(d[col][window(d, t0, t1)]))


def tv_rate(d, col, t0, t1):
    """Total variation of `col` over the samples in [t0, t1] (sum of |differences|) per second of window."""
    return M.total_variation(d, col, t0, t1) / (t1 - t0)


def pressure_extremes(d):
    """(min, max) over both chamber pressures and every sample (Pa)."""
    return M.pressure_range(d)


def fault_samples(d):
    return int(np.count_nonzero(d["fault"]))


def load_entry_time(d):
    """Time after Case 1's load step at which |F_hat - F_ext| first is within 5 % of 32 kN (inf: never)."""
    return M.load_entry_time(d, M.T_LOAD, LOAD_BAND, M.F_LOAD)


def final_load_error(d):
    """|F_hat - F_ext| / 32 kN at the last sample."""
    return float(abs(d["F_hat"][-1] - d["F_ext"][-1]) / M.F_LOAD)


def holds(m):
    """The hold criterion (no limit cycle) on a run's metrics."""
    return bool(m["hold_p2p"] < HOLD_P2P_MAX and m["hold_tv_u1"] < HOLD_TV_MAX)


def reference_metrics(d, reference=None, behind=False):
    """The references set's metrics of a Case 1 run whose controller received x_d perturbed by `reference`
    ({"hold", "quant", "noise", "miss"}; the recorded x_d is the smooth one): RMS(x - x_d) over RMS_WINDOW
    against x_d half a hold late; how far x_r passes the final set-point once that is constant as received; the
    final |x - x_d| (against the quantized target for a quantized reference); TV(u_v1) per second over the final
    hold, from the end of the move; `behind`: x_d is faster than v_max (Case 3), so the move ends when the plan
    arrives."""
    ref = reference or {}
    t, x_d = d["t"], d["x_d"]
    lag = 0.5 * float(ref.get("hold", 0.0))
    late = np.interp(t - lag, t, x_d)
    w = window(d, *RMS_WINDOW)
    # The set-point is constant from the last change of x_d, or of x_d as received where that comes first: a
    # quantized x_d reaches its final value before the smooth one stops (noise and missed updates are left
    # out: they never make it constant). The final hold starts when the move ends.
    seen = Reference({k: v for k, v in ref.items() if k in ("hold", "quant")})
    received = np.array([seen(tk, xk) for tk, xk in zip(t, x_d)])

    def last_change(x):
        moving = np.nonzero(np.diff(x) != 0.0)[0]
        return int(moving[-1]) + 1 if len(moving) else 0

    i_stop = last_change(x_d)
    i_const = min(i_stop, last_change(received))
    # The final hold: from the end of the move; behind an x_d faster than v_max, from when the plan is within
    # final_max of where it rests.
    away = np.nonzero(np.abs(d["x_r"] - d["x_r"][-1]) > REFS["final_max"])[0]
    i_hold = max(i_stop, int(away[-1]) + 1 if len(away) else 0) if behind else i_stop
    target = x_d[-1]
    q = float(ref.get("quant", 0.0))
    if q > 0.0:
        target = float(np.floor(target / q + 0.5) * q)
    before = x_d[max(i_stop - int(round(0.1 / max(t[1] - t[0], 1e-9))), 0)]
    direction = np.sign(target - before) or 1.0
    after = slice(i_const, None)
    return {
        "ref_rms": M.rms_of(d["x"][w] - late[w]),
        "ref_over": float(max(0.0, np.max(direction * (d["x_r"][after] - target)))),
        "ref_final": float(abs(d["x"][-1] - target)),
        "ref_tv": tv_rate(d, "u_v1", float(t[min(i_hold, len(t) - 1)]), float(t[-1])),
    }


def target_overshoot(d):
    """Case 1: how far the plant's x passes the turning point 0.5 m and, after the return, the final 0.1 m."""
    after = d["t"] >= 5.2
    return float(max(0.0, np.max(d["x"]) - 0.5, 0.1 - np.min(d["x"][after])))


def interface_metrics(d, events):
    """What the machine interface's targets read, from a run whose `events` set controller variables: the
    step of u_v1 at the sample that re-enables, and from there how far x passes the position where the
    reference comes to rest, beyond it as seen from x at re-enabling; the fastest planned extension once
    v_max was lowered (0.3 s later: time to brake at 1 m/s2)."""
    t, out = d["t"], {}
    for e in events:
        c = e["controller"]
        if c.get("enable") in (True, 1, 1.0):
            k = int(np.searchsorted(t, e["t"] - M.EPS_T))
            if 0 < k < len(t):
                out["enable_jump_u1"] = float(abs(d["u_v1"][k] - d["u_v1"][k - 1]))
                rest = d["x_d"][-1]
                side = 1.0 if rest >= d["x"][k] else -1.0
                out["overshoot_rest"] = float(max(0.0, np.max(side * (d["x"][k:] - rest))))
        if "v_max" in c:
            later = t >= e["t"] + 0.3 - M.EPS_T
            out["xr_dot_max_after"] = float(np.max(d["x_r_dot"][later])) if later.any() else float("nan")
    return out


def run_metrics(d, case, events=(), reference=None):
    """Every per-run metric of the campaign from a run's recorded signals (`events`: what was set while it
    ran; `reference`: how the controller's x_d was perturbed, if it was)."""
    finite = all(np.all(np.isfinite(d[c])) for c in RECORDED)
    lo, hi = pressure_extremes(d)
    h0, h1 = HOLD[case]
    m = {
        "finite": bool(finite),
        "t_end": float(d["t"][-1]),
        "P_min": lo,
        "P_max": hi,
        "fault_samples": fault_samples(d),
        "hold_p2p": peak_to_peak(d, "x", h0, h1),
        "hold_tv_u1": tv_rate(d, "u_v1", h0, h1),
        "max_abs_e": M.max_abs_of(d["x"] - d["x_d"]),
        "F_hat_final": float(d["F_hat"][-1]),
        "load_final_err": final_load_error(d),
    }
    m["holds"] = holds(m)
    m["rms_all"] = rms_error(d, -math.inf, math.inf)
    m["final_e"] = float(abs(d["x"][-1] - d["x_d"][-1]))
    if case == 1:
        w = window(d, *RMS_WINDOW)
        m["max_e_window"] = M.max_abs_of(d["x"][w] - d["x_d"][w])
        m["rms_e"] = rms_error(d, *RMS_WINDOW)
        m["rms_z1_ctrl"] = rms_z1_ctrl(d, *RMS_WINDOW)
        m["load_entry"] = load_entry_time(d)
        m.update(reference_metrics(d, reference))
        m["target_over"] = target_overshoot(d)
    if case == 3:
        m["settle"] = M.settle_time(d, M.X_TARGET, MC_SETTLE_TOL)
        m.update(reference_metrics(d, reference, behind=True))
    if events:
        m.update(interface_metrics(d, events))
    return m


# ------------------------------------------------------------------ targets and the table
CTRLS = ((1, "C1"), (2, "C2"), (4, "M4"))  # controller modes reported side by side
MASTER_TAG = {"gauss-seidel": "GS", "jacobi": "J"}


@dataclass
class Row:
    """One line of the table: a metric of one group of runs per controller and master, and its target.

    values: {(mode, master): float, or None when the run failed}; passed: {master: bool} for C1 (the target
    applies to C1), empty when reported only."""

    set: str
    run: str
    metric: str
    unit: str
    target: str
    values: dict
    passed: dict = field(default_factory=dict)
    key: str = ""  # stable identifier of the target, e.g. "sensing.S1.hold_p2p"

    @property
    def failed(self):
        return [m for m, ok in self.passed.items() if not ok]


def _ok(v, test):
    return v is not None and not (isinstance(v, float) and math.isnan(v)) and bool(test(v))


def _index(records):
    """{(set, group, case, mode, master): metrics} of the single-run groups; metrics None for a failed run."""
    out = {}
    for r in records:
        if r["config"]["set"] == "mc":
            continue
        c = r["config"]
        out[c["set"], c["group"], c["case"], c["mode"], c["master"]] = r["metrics"] if r["status"] == "ok" else None
    return out


def _per_run_row(idx, set_, group, case, masters, key, metric, unit, target, value, test):
    values, passed = {}, {}
    for master in masters:
        for mode, _ in CTRLS:
            m = idx.get((set_, group, case, mode, master), "absent")
            if m == "absent":
                continue
            values[mode, master] = None if m is None else value(m)
        if test is not None and (set_, group, case, 1, master) in idx:
            passed[master] = _ok(values.get((1, master)), test)
    return Row(set_, f"{group} case {case}", metric, unit, target, values, passed, f"{set_}.{group}.case{case}.{key}")


def _hold_rows(idx, set_, group, case, masters):
    return [
        _per_run_row(
            idx,
            set_,
            group,
            case,
            masters,
            "hold_p2p",
            f"hold [{HOLD[case][0]:g},{HOLD[case][1]:g}] p2p x",
            "um",
            f"< {HOLD_P2P_MAX * 1e6:g} um",
            lambda m: m["hold_p2p"],
            lambda v: v < HOLD_P2P_MAX,
        ),
        _per_run_row(
            idx,
            set_,
            group,
            case,
            masters,
            "hold_tv_u1",
            "hold TV(u_v1)/len",
            "1/s",
            f"< {HOLD_TV_MAX:g} 1/s",
            lambda m: m["hold_tv_u1"],
            lambda v: v < HOLD_TV_MAX,
        ),
    ]


def _completed(m):
    """Ran to the end with finite signals."""
    return m["finite"]


def _faultless(m):
    return m["finite"] and m["fault_samples"] == 0


def _groups(records, set_):
    seen = []
    for r in records:
        c = r["config"]
        if c["set"] == set_ and (c["group"], c["case"]) not in seen:
            seen.append((c["group"], c["case"]))
    return seen


def _masters(records, set_, group):
    ms = []
    for r in records:
        c = r["config"]
        if c["set"] == set_ and c["group"] == group and c["master"] not in ms:
            ms.append(c["master"])
    return [m for m in MASTER_TAG if m in ms]


def rows_nominal(records, idx):
    rows = []
    for group, case in _groups(records, "nominal"):
        ms = _masters(records, "nominal", group)
        for master in ms:
            lim = NOMINAL_RMS[master]
            rows.append(
                _per_run_row(
                    idx,
                    "nominal",
                    group,
                    case,
                    [master],
                    f"rms_e.{MASTER_TAG[master]}",
                    "RMS(x-x_d) [2,7] s",
                    "mm",
                    f"<= {lim * 1e3:g} mm",
                    lambda m: m["rms_e"],
                    lambda v, lim=lim: v <= lim,
                )
            )
        rows.append(
            _per_run_row(
                idx,
                "nominal",
                group,
                case,
                ms,
                "load_entry",
                "F_hat enters 5 %",
                "s",
                f"<= {NOMINAL_LOAD_ENTRY:g} s",
                lambda m: m["load_entry"],
                lambda v: v <= NOMINAL_LOAD_ENTRY,
            )
        )
        rows.append(
            _per_run_row(
                idx,
                "nominal",
                group,
                case,
                ms,
                "faults",
                "fault samples",
                "",
                "reported",
                lambda m: m["fault_samples"],
                None,
            )
        )
    return rows


def rows_sensing(records, idx, set_="sensing", judged=True):
    """The sensing set's rows; with judged=False (the variant whose delay is not told to the controller,
    set "sens_d0") the same rows, reported only."""

    def t(test):
        return test if judged else None

    def tgt(text):
        return text if judged else f"({text})"

    rows = []
    for group, case in _groups(records, set_):
        ms = _masters(records, set_, group)
        hold = _hold_rows(idx, set_, group, case, ms)
        rows += hold if judged else [reported_only(r) for r in hold]
        if case != 1:
            # Cases 2 and 3 (`sensing_cases`): the hold, and no chamber near cavitation; their tracking is the
            # planner's (their references violate the limits on purpose), their load constant.
            p_min = _p_min_row(idx, set_, group, case, ms)
            rows.append(p_min if judged else reported_only(p_min))
            continue
        rows.append(
            _per_run_row(
                idx,
                set_,
                group,
                case,
                ms,
                "rms_z1",
                "RMS z1=x-x_d [2,7] s",
                "mm",
                tgt(f"<= {SENSING_RMS_Z1 * 1e3:g} mm"),
                lambda m: m["rms_e"],
                t(lambda v: v <= SENSING_RMS_Z1),
            )
        )
        rows.append(
            _per_run_row(
                idx,
                set_,
                group,
                case,
                ms,
                "rms_z1_ctrl",
                "RMS ctrl's z1 output",
                "mm",
                "reported",
                lambda m: m["rms_z1_ctrl"],
                None,
            )
        )
        rows.append(
            _per_run_row(
                idx,
                set_,
                group,
                case,
                ms,
                "load_entry",
                "F_hat enters 5 %",
                "s",
                tgt(f"<= {SENSING_LOAD_ENTRY:g} s"),
                lambda m: m["load_entry"],
                t(lambda v: v <= SENSING_LOAD_ENTRY),
            )
        )
    return rows


def reported_only(r):
    """A row made reported-only: same values, no verdict, its target in parentheses."""
    return Row(r.set, r.run, r.metric, r.unit, f"({r.target})", r.values, {}, r.key)


def rows_valve(records, idx):
    rows = []
    for group, case in _groups(records, "valve"):
        ms = _masters(records, "valve", group)
        rows.append(
            _per_run_row(
                idx,
                "valve",
                group,
                case,
                ms,
                "P_min",
                "min(P1, P2)",
                "MPa",
                f">= {P_LOW / 1e6:g} MPa",
                lambda m: m["P_min"],
                lambda v: v >= P_LOW,
            )
        )
        rows.append(
            _per_run_row(
                idx,
                "valve",
                group,
                case,
                ms,
                "P_max",
                "max(P1, P2)",
                "MPa",
                f"<= {P_HIGH / 1e6:g} MPa",
                lambda m: m["P_max"],
                lambda v: v <= P_HIGH,
            )
        )
        rows += _hold_rows(idx, "valve", group, case, ms)
    return rows


def rows_margins(records, idx):
    rows = []
    for group, case in _groups(records, "margins"):
        ms = _masters(records, "margins", group)
        if group.startswith("soft"):
            rows += _hold_rows(idx, "margins", group, case, ms)
            rows.append(
                _per_run_row(
                    idx,
                    "margins",
                    group,
                    case,
                    ms,
                    "faults",
                    "fault samples",
                    "",
                    "0",
                    lambda m: m["fault_samples"],
                    lambda v: v == 0,
                )
            )
        else:
            rows.append(
                _per_run_row(
                    idx,
                    "margins",
                    group,
                    case,
                    ms,
                    "rms_e",
                    "RMS(x-x_d), to end",
                    "mm",
                    f"<= {MARGIN_RMS * 1e3:g} mm",
                    lambda m: m["rms_e"] if _completed(m) else math.inf,
                    lambda v: v <= MARGIN_RMS,
                )
            )
            rows.append(
                _per_run_row(
                    idx,
                    "margins",
                    group,
                    case,
                    ms,
                    "P_max",
                    "max(P1, P2)",
                    "MPa",
                    f"<= {MARGIN_P_MAX / 1e6:g} MPa",
                    lambda m: m["P_max"],
                    lambda v: v <= MARGIN_P_MAX,
                )
            )
            rows.append(
                _per_run_row(
                    idx,
                    "margins",
                    group,
                    case,
                    ms,
                    "load_final",
                    "final |F_hat-F|/32 kN",
                    "%",
                    f"<= {MARGIN_LOAD_FINAL:.0%}",
                    lambda m: m["load_final_err"],
                    lambda v: v <= MARGIN_LOAD_FINAL,
                )
            )
            rows.append(
                _per_run_row(
                    idx,
                    "margins",
                    group,
                    case,
                    ms,
                    "faults",
                    "fault samples",
                    "",
                    "reported",
                    lambda m: m["fault_samples"],
                    None,
                )
            )
    return rows


def _p_min_row(idx, set_, group, case, ms):
    """Both chamber pressures at or above QUAD_P_LOW at every sample (no cavitation)."""
    return _per_run_row(
        idx,
        set_,
        group,
        case,
        ms,
        "P_min",
        "min(P1, P2)",
        "MPa",
        f">= {QUAD_P_LOW / 1e6:g} MPa",
        lambda m: m["P_min"],
        lambda v: v >= QUAD_P_LOW,
    )


def _pressure_rows(idx, set_, group, case, ms):
    return [
        _p_min_row(idx, set_, group, case, ms),
        _per_run_row(
            idx,
            set_,
            group,
            case,
            ms,
            "P_max",
            "max(P1, P2)",
            "MPa",
            f"<= {QUAD_P_HIGH / 1e6:g} MPa",
            lambda m: m["P_max"],
            lambda v: v <= QUAD_P_HIGH,
        ),
        _per_run_row(
            idx,
            set_,
            group,
            case,
            ms,
            "faults",
            "fault samples",
            "",
            "0",
            lambda m: m["fault_samples"],
            lambda v: v == 0,
        ),
    ]


def _mm_row(idx, set_, group, case, ms, key, metric, limit, value):
    return _per_run_row(
        idx, set_, group, case, ms, key, metric, "mm", f"<= {limit * 1e3:g} mm", value, lambda v: v <= limit
    )


def rows_quadrants(records, idx):
    """Case 1 with constant loads, load steps and a sine load; Case 3 with constant loads."""
    rows = []
    for group, case in _groups(records, "quadrants"):
        ms = _masters(records, "quadrants", group)
        if group.startswith("const"):
            rows.append(
                _mm_row(idx, "quadrants", group, case, ms, "rms", "RMS(x-x_d), run", QUAD_RMS, lambda m: m["rms_all"])
            )
            rows.append(
                _mm_row(idx, "quadrants", group, case, ms, "max", "max|x-x_d|, run", QUAD_MAX, lambda m: m["max_abs_e"])
            )
        elif group.startswith("step"):
            rows.append(
                _mm_row(idx, "quadrants", group, case, ms, "rms", "RMS(x-x_d) [2,7] s", STEP_RMS, lambda m: m["rms_e"])
            )
            rows.append(
                _mm_row(
                    idx,
                    "quadrants",
                    group,
                    case,
                    ms,
                    "max",
                    "max|x-x_d| [2,7] s",
                    STEP_MAX,
                    lambda m: m["max_e_window"],
                )
            )
        elif group == "sine":
            rows.append(
                _mm_row(idx, "quadrants", group, case, ms, "rms", "RMS(x-x_d), run", SINE_RMS, lambda m: m["rms_all"])
            )
        else:
            rows.append(
                _per_run_row(
                    idx,
                    "quadrants",
                    group,
                    case,
                    ms,
                    "settle",
                    "in 0.5 mm of target from",
                    "s",
                    f"<= {CASE3_SETTLE_BY:g} s",
                    lambda m: m["settle"],
                    lambda v: v <= CASE3_SETTLE_BY,
                )
            )
            rows.append(
                _mm_row(
                    idx,
                    "quadrants",
                    group,
                    case,
                    ms,
                    "final",
                    "|x-x_d| at the end",
                    CASE3_FINAL,
                    lambda m: m["final_e"],
                )
            )
        rows += _pressure_rows(idx, "quadrants", group, case, ms)
    return rows


def rows_realism(records, idx):
    """Friction, spool overlap (told and not) and leakage, alone and together, Cases 1 and 3."""
    rows = []
    for group, case in _groups(records, "realism"):
        ms = _masters(records, "realism", group)
        if case == 1:
            rows.append(
                _mm_row(idx, "realism", group, case, ms, "rms", "RMS(x-x_d) [2,7] s", REAL_RMS, lambda m: m["rms_e"])
            )
        rows += _hold_rows(idx, "realism", group, case, ms)
        rows.append(
            _per_run_row(
                idx,
                "realism",
                group,
                case,
                ms,
                "final",
                "|x-x_d| at the end",
                "um",
                f"<= {REAL_END * 1e6:g} um",
                lambda m: m["final_e"],
                lambda v: v <= REAL_END,
            )
        )
        rows += _pressure_rows(idx, "realism", group, case, ms)
    return rows


def rows_interface(records, idx):
    """The enable input off and on, mode switched while running, v_max lowered below the present speed."""
    rows = []
    for group, case in _groups(records, "interface"):
        ms = _masters(records, "interface", group)
        if group == "enable":
            rows.append(
                _per_run_row(
                    idx,
                    "interface",
                    group,
                    case,
                    ms,
                    "jump",
                    "|du_v1| re-enabling",
                    "",
                    f"<= {IFACE_JUMP:g}",
                    lambda m: m.get("enable_jump_u1", math.inf),
                    lambda v: v <= IFACE_JUMP,
                )
            )
            rows.append(
                _mm_row(
                    idx,
                    "interface",
                    group,
                    case,
                    ms,
                    "overshoot",
                    "overshoot of the rest",
                    IFACE_OVERSHOOT,
                    lambda m: m["overshoot_rest"],
                )
            )
        elif group == "mode":
            rows.append(
                _mm_row(
                    idx, "interface", group, case, ms, "max", "max|x-x_d|, run", IFACE_MAX_E, lambda m: m["max_abs_e"]
                )
            )
        elif group == "v_max":
            rows.append(
                _per_run_row(
                    idx,
                    "interface",
                    group,
                    case,
                    ms,
                    "xr_dot",
                    "x_r_dot from +0.3 s",
                    "m/s",
                    f"<= {V_MAX_LOWERED:g} m/s",
                    lambda m: m["xr_dot_max_after"],
                    lambda v: v <= V_MAX_LOWERED + 1e-9,
                )
            )
        rows.append(
            _per_run_row(
                idx,
                "interface",
                group,
                case,
                ms,
                "faults",
                "fault samples",
                "",
                "0",
                lambda m: m["fault_samples"],
                lambda v: v == 0,
            )
        )
    return rows


def mc_table(records):
    """{(plant, case, mode): metrics or None (failed run)} of the Monte Carlo set."""
    out = {}
    for r in records:
        c = r["config"]
        if c["set"] == "mc":
            out[c["plant_index"], c["case"], c["mode"]] = r["metrics"] if r["status"] == "ok" else None
    return out


NA = object()  # a value that does not apply to a controller (shown as "-")


def mc_required(n_plants):
    """Plants out of n that must meet a "95 of 100" criterion: the same share, rounded up."""
    return math.ceil(MC_SHARE * n_plants - 1e-9)


def rows_mc(records):
    mc = mc_table(records)
    if not mc:
        return []
    plants = sorted({p for p, _, _ in mc})
    n = len(plants)
    need = mc_required(n)
    master = "gauss-seidel"
    modes = sorted({mode for _, _, mode in mc})

    def col(case, mode, f):
        """f(metrics) per plant; None for failed runs."""
        return [None if mc.get((p, case, mode)) is None else f(mc[p, case, mode]) for p in plants]

    def stat(vals, fn):
        if any(v is None for v in vals):
            return None
        return float(fn(np.array(vals, dtype=float)))

    def count(vals):
        """How many are true; None when a run failed."""
        return None if any(v is None for v in vals) else sum(1 for v in vals if v)

    def failing(mode, ok):
        """Plants where Case 1 or Case 3 does not satisfy ok(metrics); None when a run failed."""
        both = [None if a is None or b is None else not (a and b) for a, b in zip(col(1, mode, ok), col(3, mode, ok))]
        return count(both)

    rows = []

    def add(key, cases, metric, unit, target, per_mode, test):
        values = {(mode, master): v for mode in modes for v in [per_mode(mode)] if v is not NA}
        passed = {master: _ok(values.get((1, master)), test)} if test else {}
        rows.append(Row("mc", f"{cases} x{n}", metric, unit, target, values, passed, f"mc.{key}"))

    def rms(mode):
        return col(1, mode, lambda m: m["rms_e"])

    add("rms_median", "case 1", "RMS(x-x_d) median", "mm", "reported", lambda mode: stat(rms(mode), np.median), None)
    add(
        "rms_p95",
        "case 1",
        "RMS(x-x_d) p95",
        "mm",
        f"<= {MC_RMS_P95 * 1e3:g} mm",
        lambda mode: stat(rms(mode), lambda a: np.percentile(a, 95)),
        lambda v: v <= MC_RMS_P95,
    )
    add(
        "rms_worst",
        "case 1",
        "RMS(x-x_d) worst",
        "mm",
        f"<= {MC_RMS_WORST * 1e3:g} mm",
        lambda mode: stat(rms(mode), np.max),
        lambda v: v <= MC_RMS_WORST,
    )
    for case in (1, 3):
        add(
            f"P_max.case{case}",
            f"case {case}",
            "max(P1, P2), worst",
            "MPa",
            f"<= {P_HIGH / 1e6:g} MPa",
            lambda mode, case=case: stat(col(case, mode, lambda m: m["P_max"]), np.max),
            lambda v: v <= P_HIGH,
        )
    add(
        "settle",
        "case 3",
        "in 0.5 mm from <= 2.5 s",
        "plants",
        f">= {need}/{n}",
        lambda mode: count(col(3, mode, lambda m: m["settle"] <= MC_SETTLE_BY)),
        lambda v: v >= need,
    )
    add(
        "faults",
        "cases 1,3",
        "plants with a fault",
        "plants",
        "0",
        lambda mode: failing(mode, _faultless),
        lambda v: v == 0,
    )
    add(
        "limit_cycles",
        "cases 1,3",
        "plants not holding (LC)",
        "plants",
        "0",
        lambda mode: failing(mode, lambda m: m["holds"]),
        lambda v: v == 0,
    )
    add(
        "oscillating",
        "cases 1,3",
        "of which TV(u_v1) >= 0.2",
        "plants",
        "reported",
        lambda mode: failing(mode, lambda m: m["hold_tv_u1"] < HOLD_TV_MAX),
        None,
    )
    add(
        "load_final",
        "case 1",
        "final F_hat within 10 %",
        "plants",
        "reported",
        lambda mode: count(col(1, mode, lambda m: m["load_final_err"] <= MARGIN_LOAD_FINAL)),
        None,
    )

    def beats(mode):
        if mode != 1:
            return NA
        return count([None if x is None or y is None else x < y for x, y in zip(rms(1), rms(4))])

    add("beats_m4", "case 1", "C1 RMS(x-x_d) < M4's", "plants", f">= {need}/{n}", beats, lambda v: v >= need)
    return rows


def rows_references(records, idx):
    """Real references: per group and case, C1 under both masters (no RMS target where x_d is faster than
    v_max: Case 3)."""
    rows = []
    for group, case in _groups(records, "references"):
        ms = _masters(records, "references", group)
        hold = REFS["groups"][group].get("hold", 0.0) if group in REFS["groups"] else 0.0
        against = f"x_d(t-{hold * 500:g} ms)" if hold else "x_d"
        rms = _per_run_row(
            idx,
            "references",
            group,
            case,
            ms,
            "rms",
            f"RMS(x-{against}) [2,7] s",
            "mm",
            f"<= {REFS['rms_max'] * 1e3:g} mm",
            lambda m: m["ref_rms"],
            lambda v: v <= REFS["rms_max"],
        )
        group_rows = [rms] if case == 1 else []
        group_rows += [
            _per_run_row(
                idx,
                "references",
                group,
                case,
                ms,
                "over",
                "x_r beyond the final set-point",
                "mm",
                f"<= {REFS['over_max'] * 1e3:g} mm",
                lambda m: m["ref_over"],
                lambda v: v <= REFS["over_max"],
            ),
            _per_run_row(
                idx,
                "references",
                group,
                case,
                ms,
                "final",
                "final |x-x_d|",
                "mm",
                f"< {REFS['final_max'] * 1e3:g} mm",
                lambda m: m["ref_final"],
                lambda v: v < REFS["final_max"],
            ),
            _per_run_row(
                idx,
                "references",
                group,
                case,
                ms,
                "tv",
                "final hold TV(u_v1)/len",
                "1/s",
                f"< {REFS['tv_max']:g} 1/s",
                lambda m: m["ref_tv"],
                lambda v: v < REFS["tv_max"],
            ),
            _per_run_row(
                idx,
                "references",
                group,
                case,
                ms,
                "faults",
                "fault samples",
                "",
                "0",
                lambda m: m["fault_samples"] if m["finite"] else float("nan"),
                lambda v: v == 0,
            ),
        ]
        rows += group_rows
    return rows


def rows_master_steps(records, idx):
    """Master steps other than T_s: short and random steps against the nominal 5 ms run, long ones absolute."""
    rows = []
    long = {float(k): v for k, v in STEPS["long"].items()}
    for group, case in _groups(records, "master_steps"):
        ms = _masters(records, "master_steps", group)
        h = None if group == "random" else float(group[1:-2]) * 1e-3
        is_long = h is not None and any(abs(h - k) < 1e-12 for k in long)
        if is_long:
            limit = next(v for k, v in long.items() if abs(h - k) < 1e-12)
            rows.append(
                _per_run_row(
                    idx,
                    "master_steps",
                    group,
                    case,
                    ms,
                    "rms",
                    "RMS(x-x_d) [2,7] s",
                    "mm",
                    f"<= {limit * 1e3:g} mm",
                    lambda m: m["rms_e"],
                    lambda v, limit=limit: v <= limit,
                )
            )
            rows.append(
                _per_run_row(
                    idx,
                    "master_steps",
                    group,
                    case,
                    ms,
                    "stable",
                    "stable (no fault, holds)",
                    "",
                    "1",
                    lambda m: float(_faultless(m) and m["holds"]),
                    lambda v: v == 1,
                )
            )
        else:
            values, passed = {}, {}
            for master in ms:
                for mode, _ in CTRLS:
                    m = idx.get(("master_steps", group, case, mode, master), "absent")
                    nom = idx.get(("nominal", "ideal", case, mode, master))
                    if m == "absent":
                        continue
                    values[mode, master] = None if m is None or nom is None else m["rms_e"] / nom["rms_e"]
                if ("master_steps", group, case, 1, master) in idx:
                    passed[master] = _ok(values.get((1, master)), lambda v: v <= STEPS["ratio"])
            rows.append(
                Row(
                    "master_steps",
                    f"{group} case {case}",
                    "RMS(x-x_d) / nominal 5 ms",
                    "x",
                    f"<= {STEPS['ratio']:g}",
                    values,
                    passed,
                    f"master_steps.{group}.case{case}.rms_ratio",
                )
            )
        rows.append(
            _per_run_row(
                idx,
                "master_steps",
                group,
                case,
                ms,
                "target_over",
                "x beyond 0.5 m / 0.1 m",
                "mm",
                f"<= {STEPS['over_max'] * 1e3:g} mm",
                lambda m: m["target_over"],
                lambda v: v <= STEPS["over_max"],
            )
        )
    return rows


def evaluate(records):
    """All table rows of a campaign's records ({"config", "status", "error", "metrics"} dicts)."""
    idx = _index(records)
    return (
        rows_nominal(records, idx)
        + rows_sensing(records, idx)
        + rows_sensing(records, idx, "sens_d0", judged=False)
        + rows_valve(records, idx)
        + rows_mc(records)
        + rows_margins(records, idx)
        + rows_quadrants(records, idx)
        + rows_realism(records, idx)
        + rows_interface(records, idx)
        + rows_references(records, idx)
        + rows_master_steps(records, idx)
    )


# ------------------------------------------------------------------ formatting
SCALE = {
    "mm": 1e3,
    "um": 1e6,
    "MPa": 1e-6,
    "%": 100.0,
    "s": 1.0,
    "1/s": 1.0,
    "m/s": 1.0,
    "": 1.0,
    "x": 1.0,
    "plants": 1.0,
}


def fmt(v, unit):
    if v is None:
        return "err"
    if isinstance(v, (int, np.integer)) or unit in ("plants", ""):
        return f"{int(v)}" if np.isfinite(v) else "inf"
    if not np.isfinite(v):
        return "inf" if v > 0 else ("-inf" if v < 0 else "nan")
    x = v * SCALE[unit]
    if abs(x) >= 100:
        return f"{x:.0f}"
    if abs(x) >= 10:
        return f"{x:.1f}"
    if abs(x) >= 1:
        return f"{x:.2f}"
    return f"{x:.3f}"
