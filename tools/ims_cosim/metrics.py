"""Metrics of the paper's three cases, computed from run dicts of `ims_cosim.run` (pure functions, numpy only).

Every claim checked by tools/reproduce.py and tests/python/test_paper_claims.py is listed in `claims()`, with
its target; the targets live in the constants below so that the script and the tests cannot drift apart.

Sample times come from an accumulated `t += h`, so window edges are compared with a small slack (`EPS_T`).
"""

from dataclasses import dataclass

import numpy as np

EPS_T = 1e-9  # slack on window edges (s)
ROUND = 1e-9  # rounding allowance on the planner constraints

# Case 1: load step of -32 kN at t = 2 s.
T_LOAD = 2.0
F_LOAD = 32e3  # magnitude used as the reference of relative errors (N)
LOAD_BAND = 0.05  # the estimate must enter |F_hat - F_ext| <= 5 % of 32 kN ...
LOAD_ENTRY_MAX = 1.5  # ... no later than 1.5 s after the step ...
LOAD_STAY_MAX = 0.10  # ... and stay within 10 % of 32 kN from then to the end of the run.
RMS_WINDOW = (2.0, 7.0)
RMS_RATIO_MIN = 2.0  # RMS(z1) of C2 over that of C1
NEG_LOAD_WINDOW = (3.6, 5.2)  # the return stroke, load assisting the motion (reported only)

# Case 2: velocity jumps of the reference.
V_MAX, A_MAX = 0.5, 1.0  # constraints (37)
JUMPS = (1.8, 3.2, 4.6, 6.0)
JUMP_WINDOW = 0.7
TV_RATIO_MIN = 3.0  # total variation of each pressure after each jump, C3 over C1
PS, P_MIN = 20e6, 2e4  # supply pressure and cavitation floor of the plant (Pa)
P_MARGIN = 1e5  # C1's pressures must stay in [P_MIN + P_MARGIN, PS - P_MARGIN]

# Case 3: point-to-point move to 0.5 m with a 0.6 m/s cruise (over the limit).
X_TARGET = 0.5
SETTLE_TOL = 0.5e-3
SETTLE_MAX = 2.35  # motion starts at 1.0 s; the minimum time under (37) is 1.3 s
VMAX_C1 = 0.51
VMAX_C3_MIN = 0.58
FINAL_ERR_MAX = 1e-4


def window(d, t0, t1):
    """Boolean mask of the samples with t0 <= t <= t1."""
    t = d["t"]
    return (t >= t0 - EPS_T) & (t <= t1 + EPS_T)


# The one definition of each reduction, on a plain array: every metrics module of the tools (the paper's
# claims here, the robustness campaign's, the campaign engine's) uses these. NaN for no samples.
def rms_of(v):
    """sqrt(mean(v^2))."""
    return float(np.sqrt(np.mean(v * v))) if v.size else float("nan")


def max_abs_of(v):
    return float(np.max(np.abs(v))) if v.size else float("nan")


def tv_of(v):
    """Total variation: the sum of |differences| of consecutive samples."""
    return float(np.sum(np.abs(np.diff(v))))


def rms(d, col, t0, t1):
    return rms_of(d[col][window(d, t0, t1)])


def max_abs(d, col, t0=-np.inf, t1=np.inf):
    return max_abs_of(d[col][window(d, t0, t1)])


def total_variation(d, col, t0, t1):
    """Sum of |differences| of consecutive samples of `col` inside [t0, t1]."""
    return tv_of(d[col][window(d, t0, t1)])


# ---------------------------------------------------------------- Case 1
def load_error(d, f_ref=F_LOAD):
    """|F_hat - F_ext| relative to the load magnitude, per sample."""
    return np.abs(d["F_hat"] - d["F_ext"]) / f_ref


def load_entry_time(d, t_step=T_LOAD, band=LOAD_BAND, f_ref=F_LOAD):
    """Time after the load step at which |F_hat - F_ext| first enters the band (inf if it never does)."""
    after = d["t"] >= t_step - EPS_T
    inside = after & (load_error(d, f_ref) <= band)
    if not inside.any():
        return float("inf")
    return float(d["t"][np.argmax(inside)] - t_step)


def load_error_after_entry(d, t_step=T_LOAD, band=LOAD_BAND, f_ref=F_LOAD):
    """Max relative load error from the band entry time to the end of the run (inf if never entered)."""
    te = load_entry_time(d, t_step, band, f_ref)
    if not np.isfinite(te):
        return float("inf")
    return float(np.max(load_error(d, f_ref)[d["t"] >= t_step + te - EPS_T]))


# ---------------------------------------------------------------- Case 2
def planner_peaks(d):
    """(max |x_r_dot|, max |x_r_ddot|) over every sample."""
    return max_abs(d, "x_r_dot"), max_abs(d, "x_r_ddot")


def jump_variations(d, jumps=JUMPS, length=JUMP_WINDOW):
    """{(t_jump, "P1"|"P2"): total variation (Pa) over [t_jump, t_jump + length]}."""
    return {(tj, p): total_variation(d, p, tj, tj + length) for tj in jumps for p in ("P1", "P2")}


def pressure_range(d):
    """(min, max) of both chamber pressures over the run (Pa)."""
    p = np.concatenate([d["P1"], d["P2"]])
    return float(p.min()), float(p.max())


# ---------------------------------------------------------------- Case 3
def settle_time(d, target=X_TARGET, tol=SETTLE_TOL):
    """First sample time after which |x - target| <= tol for every later sample (inf if not at the end)."""
    out = np.abs(d["x"] - target) > tol
    if out[-1]:
        return float("inf")
    if not out.any():
        return float(d["t"][0])
    return float(d["t"][np.nonzero(out)[0][-1] + 1])


def final_error(d):
    return float(abs(d["x"][-1] - d["x_d"][-1]))


# ---------------------------------------------------------------- claims
@dataclass
class Claim:
    case: int
    name: str
    runs: str  # which run(s) the value comes from, e.g. "C1", "C3/C1"
    value: float
    target: str  # human-readable target, e.g. "<= 1.5 s"
    passed: bool  # None for reported-only values
    unit: str = ""
    detail: str = ""  # run-specific detail shown next to the value, e.g. the two totals of a ratio

    def fmt_value(self):
        return self._fmt() + (f" ({self.detail})" if self.detail else "")

    def _fmt(self):
        v = self.value
        if self.unit == "mm":
            return f"{v * 1e3:.4g} mm"
        if self.unit == "MPa":
            return f"{v / 1e6:.3f} MPa"
        if self.unit == "%":
            return f"{v * 100:.2f} %"
        if self.unit in ("m/s", "m/s^2"):
            return f"{v:.6g} {self.unit}"
        if self.unit:
            return f"{v:.4g} {self.unit}"
        return f"{v:.4g}"

    @property
    def verdict(self):
        return "info" if self.passed is None else ("PASS" if self.passed else "FAIL")


def _le(v, lim):
    return bool(np.isfinite(v) and v <= lim)


def _ge(v, lim):
    return bool(np.isfinite(v) and v >= lim)


def claims_case1(c1, c2):
    te = load_entry_time(c1)
    stay = load_error_after_entry(c1)
    r1, r2 = rms(c1, "z1", *RMS_WINDOW), rms(c2, "z1", *RMS_WINDOW)
    zneg = max_abs(c1, "z1", *NEG_LOAD_WINDOW)
    return [
        Claim(
            1,
            "F_hat enters the 5 % band (time after step)",
            "C1",
            te,
            f"<= {LOAD_ENTRY_MAX} s",
            _le(te, LOAD_ENTRY_MAX),
            "s",
        ),
        Claim(
            1,
            "max |F_hat - F_ext| / 32 kN after entry",
            "C1",
            stay,
            f"<= {LOAD_STAY_MAX:.0%}",
            _le(stay, LOAD_STAY_MAX),
            "%",
        ),
        Claim(1, "RMS z1 over [2, 7] s", "C1", r1, "reported", None, "mm"),
        Claim(1, "RMS z1 over [2, 7] s", "C2", r2, "reported", None, "mm"),
        Claim(1, "RMS z1 ratio over [2, 7] s", "C2/C1", r2 / r1, f">= {RMS_RATIO_MIN}", _ge(r2 / r1, RMS_RATIO_MIN)),
        Claim(1, "max |z1| over [3.6, 5.2] s (assisting load)", "C1", zneg, "reported", None, "mm"),
    ]


def claims_case2(c1, c3):
    v, a = planner_peaks(c1)
    out = [
        Claim(2, "max |x_r_dot|", "C1", v, f"<= {V_MAX} m/s", _le(v, V_MAX + ROUND), "m/s"),
        Claim(2, "max |x_r_ddot|", "C1", a, f"<= {A_MAX} m/s^2", _le(a, A_MAX + ROUND), "m/s^2"),
    ]
    tv1, tv3 = jump_variations(c1), jump_variations(c3)
    for key in tv1:
        tj, p = key
        ratio = tv3[key] / tv1[key]
        out.append(
            Claim(
                2,
                f"TV({p}) over [{tj}, {tj + JUMP_WINDOW:.1f}] s",
                "C3/C1",
                ratio,
                f">= {TV_RATIO_MIN}",
                _ge(ratio, TV_RATIO_MIN),
                detail=f"C1 {tv1[key] / 1e6:.2f} MPa, C3 {tv3[key] / 1e6:.2f} MPa",
            )
        )
    lo, hi = pressure_range(c1)
    out.append(
        Claim(
            2,
            "min(P1, P2)",
            "C1",
            lo,
            f">= p_min + 0.1 MPa = {(P_MIN + P_MARGIN) / 1e6:.2f} MPa",
            _ge(lo, P_MIN + P_MARGIN),
            "MPa",
        )
    )
    out.append(
        Claim(
            2,
            "max(P1, P2)",
            "C1",
            hi,
            f"<= Ps - 0.1 MPa = {(PS - P_MARGIN) / 1e6:.2f} MPa",
            _le(hi, PS - P_MARGIN),
            "MPa",
        )
    )
    lo3, hi3 = pressure_range(c3)
    out.append(Claim(2, "min(P1, P2)", "C3", lo3, "reported", None, "MPa"))
    out.append(Claim(2, "max(P1, P2)", "C3", hi3, "reported", None, "MPa"))
    return out


def claims_case3(c1, c3):
    v1, v3 = max_abs(c1, "x_dot"), max_abs(c3, "x_dot")
    ts = settle_time(c1)
    e1, e3 = final_error(c1), final_error(c3)
    return [
        Claim(3, "max |x_dot|", "C1", v1, f"<= {VMAX_C1} m/s", _le(v1, VMAX_C1), "m/s"),
        Claim(3, "max |x_dot|", "C3", v3, f">= {VMAX_C3_MIN} m/s", _ge(v3, VMAX_C3_MIN), "m/s"),
        Claim(3, "time after which |x - 0.5 m| <= 0.5 mm", "C1", ts, f"<= {SETTLE_MAX} s", _le(ts, SETTLE_MAX), "s"),
        Claim(3, "time after which |x - 0.5 m| <= 0.5 mm", "C3", settle_time(c3), "reported", None, "s"),
        Claim(3, "final |x - x_d|", "C1", e1, f"< {FINAL_ERR_MAX * 1e3} mm", bool(e1 < FINAL_ERR_MAX), "mm"),
        Claim(3, "final |x - x_d|", "C3", e3, f"< {FINAL_ERR_MAX * 1e3} mm", bool(e3 < FINAL_ERR_MAX), "mm"),
    ]


RUNS = {1: (1, 2), 2: (1, 3), 3: (1, 3)}  # case -> the two controller modes compared


def claims(runs):
    """All claims from {(case, mode): run dict} of one master."""
    return (
        claims_case1(runs[1, 1], runs[1, 2])
        + claims_case2(runs[2, 1], runs[2, 3])
        + claims_case3(runs[3, 1], runs[3, 3])
    )
