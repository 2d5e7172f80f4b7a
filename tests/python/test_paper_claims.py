"""The paper's claims on its three cases, through fmpy, under both co-simulation masters and in model
exchange (tools/ims_cosim/me.py: fmpy's FMU2Model, the plant integrated by CVode).

Closed loop ImsScenario -> ImsController <-> ImsPlant with the controller's default parameters (only `mode`
is set). Metrics and targets: tools/ims_cosim/metrics.py (shared with tools/reproduce.py).
"""

import numpy as np
import pytest

from ims_cosim import MASTERS, run
from ims_cosim import metrics as M
from ims_cosim.me import run_me

_CACHE = {}


@pytest.fixture(scope="session", params=(*MASTERS, "model-exchange"))
def runs(request, scenario_fmu, plant_fmu, controller_fmu):
    """{(case, mode): run dict} of one master, computed once per session."""
    master = request.param
    if master not in _CACHE:
        fmu_dir = controller_fmu.parent

        def one(case, mode):
            if master == "model-exchange":
                return run_me(case, mode=mode, fmu_dir=fmu_dir)
            return run(case, mode=mode, master=master, fmu_dir=fmu_dir)

        _CACHE[master] = {(case, mode): one(case, mode) for case, modes in M.RUNS.items() for mode in modes}
    return _CACHE[master]


def test_no_run_faults(runs):
    for key, d in runs.items():
        assert d["fault"].max() == 0, f"case {key[0]} C{key[1]}: controller fault"
        for col in ("x", "x_dot", "P1", "P2", "F_hat"):
            assert np.all(np.isfinite(d[col])), f"case {key[0]} C{key[1]}: {col} not finite"


# ------------------------------------------------------------------ Case 1: C1 vs C2, load step -32 kN at 2 s
def test_case1_load_estimate_enters_5pct_band_within_1_5s(runs):
    te = M.load_entry_time(runs[1, 1])
    assert te <= M.LOAD_ENTRY_MAX, f"F_hat enters the 5 % band {te:.3f} s after the step"


def test_case1_load_estimate_stays_within_10pct(runs):
    err = M.load_error_after_entry(runs[1, 1])
    assert err <= M.LOAD_STAY_MAX, f"max |F_hat - F_ext| / 32 kN after entry = {err:.2%}"


def test_case1_without_adaptation_no_estimate(runs):
    # C2 has no load adaptation: its estimate stays at the initial (zero) value, so the comparison is fair.
    assert M.max_abs(runs[1, 2], "F_hat") < 0.01 * M.F_LOAD


def test_case1_adaptation_halves_rms_error(runs):
    r1 = M.rms(runs[1, 1], "z1", *M.RMS_WINDOW)
    r2 = M.rms(runs[1, 2], "z1", *M.RMS_WINDOW)
    assert r2 / r1 >= M.RMS_RATIO_MIN, f"RMS z1 C1 {r1 * 1e3:.3f} mm, C2 {r2 * 1e3:.3f} mm"


def test_case1_assisting_load_error_reported_and_small(runs):
    # Reported in the table; here only a sanity bound: C1 stays accurate under the assisting load (C2 ~2.6 mm).
    z = M.max_abs(runs[1, 1], "z1", *M.NEG_LOAD_WINDOW)
    assert z < M.max_abs(runs[1, 2], "z1", *M.NEG_LOAD_WINDOW) / M.RMS_RATIO_MIN


# ------------------------------------------------------------------ Case 2: C1 vs C3, jumping reference
def test_case2_planned_velocity_within_constraint(runs):
    v, _ = M.planner_peaks(runs[2, 1])
    assert v <= M.V_MAX + M.ROUND, f"max |x_r_dot| = {v!r}"


def test_case2_planned_acceleration_within_constraint(runs):
    _, a = M.planner_peaks(runs[2, 1])
    assert a <= M.A_MAX + M.ROUND, f"max |x_r_ddot| = {a!r}"


@pytest.mark.parametrize("t_jump", M.JUMPS)
@pytest.mark.parametrize("pressure", ["P1", "P2"])
def test_case2_pressures_vary_less_with_planner(runs, t_jump, pressure):
    t1 = t_jump + M.JUMP_WINDOW
    tv1 = M.total_variation(runs[2, 1], pressure, t_jump, t1)
    tv3 = M.total_variation(runs[2, 3], pressure, t_jump, t1)
    assert tv3 / tv1 >= M.TV_RATIO_MIN, f"TV {pressure} C1 {tv1 / 1e6:.2f} MPa, C3 {tv3 / 1e6:.2f} MPa"


def test_case2_c1_pressures_clear_of_supply_and_cavitation(runs):
    lo, hi = M.pressure_range(runs[2, 1])
    assert lo >= M.P_MIN + M.P_MARGIN, f"min pressure {lo / 1e6:.3f} MPa"
    assert hi <= M.PS - M.P_MARGIN, f"max pressure {hi / 1e6:.3f} MPa"


# ------------------------------------------------------------------ Case 3: C1 vs C3, 0.6 m/s reference
def test_case3_c1_velocity_within_limit(runs):
    v = M.max_abs(runs[3, 1], "x_dot")
    assert v <= M.VMAX_C1, f"C1 max |x_dot| = {v:.4f} m/s"


def test_case3_c3_velocity_exceeds_limit(runs):
    v = M.max_abs(runs[3, 3], "x_dot")
    assert v >= M.VMAX_C3_MIN, f"C3 max |x_dot| = {v:.4f} m/s"


def test_case3_c1_reaches_target_in_near_minimum_time(runs):
    ts = M.settle_time(runs[3, 1])
    assert ts <= M.SETTLE_MAX, f"C1 within 0.5 mm of 0.5 m from t = {ts:.3f} s"


@pytest.mark.parametrize("mode", [1, 3])
def test_case3_same_steady_state_accuracy(runs, mode):
    e = M.final_error(runs[3, mode])
    assert e < M.FINAL_ERR_MAX, f"C{mode} final |x - x_d| = {e * 1e3:.4f} mm"


def test_all_claims_pass(runs):
    failed = [
        f"case {c.case} {c.runs}: {c.name} = {c.fmt_value()} (target {c.target})"
        for c in M.claims(runs)
        if c.passed is False
    ]
    assert not failed, "\n".join(failed)


# ------------------------------------------------------------------ the metrics can fail
def test_metrics_detect_violations(runs):
    c1 = runs[3, 1]
    fast = dict(c1, x_dot=c1["x_dot"] * 1.1)
    assert M.max_abs(fast, "x_dot") > M.VMAX_C1
    late = dict(c1, x=np.where(c1["t"] > 3.0, c1["x"] + 1e-3, c1["x"]))
    assert M.settle_time(late) == float("inf")
    d = runs[1, 1]
    assert M.load_entry_time(dict(d, F_hat=np.zeros_like(d["F_hat"]))) == float("inf")
    assert M.load_entry_time(dict(d, F_hat=d["F_ext"].copy())) == pytest.approx(0.0, abs=1e-9)
    assert not all(c.passed is not False for c in M.claims({**runs, (2, 3): runs[2, 1]}))


# ------------------------------------------------------------------ figures
def test_figures_are_produced(runs, tmp_path):
    from ims_cosim.figures import FIGURES, make_figures

    paths = make_figures(runs, tmp_path)
    assert [p.name for p in paths] == [name for name, _ in FIGURES]
    for p in paths:
        assert p.exists(), p
        data = p.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", p
        assert len(data) > 20_000, f"{p} is only {len(data)} bytes"
