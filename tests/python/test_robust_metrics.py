"""Metrics and target evaluation of the robustness campaign (tools/ims_cosim/robust_metrics.py) against
signals and records whose values are computed by hand."""

import math

import numpy as np
import pytest

from ims_cosim import robust_metrics as RM

H = 0.005


def signals(stop=7.0, **over):
    """A resting run at 0.1 m with the Case 1 load step; columns overridden by arrays or functions of t."""
    n = int(round(stop / H))
    t = np.arange(n + 1) * H
    d = {
        "t": t,
        "x": np.full_like(t, 0.1),
        "x_dot": np.zeros_like(t),
        "P1": np.full_like(t, 5e6),
        "P2": np.full_like(t, 3e6),
        "x_d": np.full_like(t, 0.1),
        "x_r": np.full_like(t, 0.1),
        "x_r_dot": np.zeros_like(t),
        "z1": np.zeros_like(t),
        "u_v1": np.zeros_like(t),
        "u_v2": np.zeros_like(t),
        "F_ext": np.where(t >= 2.0 - 1e-9, -32e3, 0.0),
        "F_hat": np.where(t >= 2.0 - 1e-9, -32e3, 0.0),
        "fault": np.zeros_like(t),
    }
    for k, v in over.items():
        d[k] = v(t) if callable(v) else v
    return d


def test_rms_error_of_a_two_level_error():
    # e = +1 mm on [2, 4.5), -2 mm on [4.5, 7]: 500 and 501 samples of the 1001 in [2, 7].
    d = signals(x=lambda t: 0.1 + np.where(t < 4.5 - 1e-9, 1e-3, -2e-3))
    assert RM.rms_error(d, 2.0, 7.0) == pytest.approx(math.sqrt((500 * 1e-6 + 501 * 4e-6) / 1001), rel=1e-12)


def test_rms_of_the_controllers_z1_output():
    d = signals(z1=lambda t: np.where(t < 4.5 - 1e-9, 3e-4, -3e-4))
    assert RM.rms_z1_ctrl(d, 2.0, 7.0) == pytest.approx(3e-4, rel=1e-9)
    assert RM.rms_error(d, 2.0, 7.0) == 0.0
    assert RM.run_metrics(d, 1)["rms_z1_ctrl"] == pytest.approx(3e-4, rel=1e-9)


def test_sensing_z1_target_is_judged_on_the_true_error():
    # the controller's z1 may look perfect while the true position is off: the target uses x - x_d
    records = [rec("sensing", "S3", 1, 1, "gauss-seidel", good(1, rms_e=1.2e-3, rms_z1_ctrl=0.0))]
    rows = RM.evaluate(records)
    assert row(rows, "sensing.S3.case1.rms_z1").passed == {"gauss-seidel": False}
    assert row(rows, "sensing.S3.case1.rms_z1_ctrl").passed == {}


def test_hold_peak_to_peak_and_total_variation():
    # In the hold [6.5, 7] (101 samples): x alternates +-5 um, u_v1 alternates +-0.01 every sample.
    alt = lambda t: np.where(np.round(t / H).astype(int) % 2 == 0, 1.0, -1.0)  # noqa: E731
    d = signals(x=lambda t: 0.1 + 5e-6 * alt(t), u_v1=lambda t: 0.01 * alt(t))
    assert RM.peak_to_peak(d, "x", 6.5, 7.0) == pytest.approx(10e-6, rel=1e-9)
    assert RM.tv_rate(d, "u_v1", 6.5, 7.0) == pytest.approx(100 * 0.02 / 0.5, rel=1e-12)
    m = RM.run_metrics(d, 1)
    assert m["hold_p2p"] == pytest.approx(10e-6, rel=1e-9) and m["hold_tv_u1"] == pytest.approx(4.0)
    assert not m["holds"]  # TV 4 1/s >= 0.2


def test_hold_criterion_is_strict():
    assert RM.holds({"hold_p2p": 19.9e-6, "hold_tv_u1": 0.199})
    assert not RM.holds({"hold_p2p": 20e-6, "hold_tv_u1": 0.0})
    assert not RM.holds({"hold_p2p": 0.0, "hold_tv_u1": 0.2})


def test_a_drift_before_the_hold_does_not_count():
    d = signals(x=lambda t: 0.1 + np.where(t < 6.5 - 1e-9, 1e-3 * np.sin(40 * t), 0.0))
    m = RM.run_metrics(d, 1)
    assert m["hold_p2p"] == 0.0 and m["holds"]


def test_load_entry_time_of_a_ramp():
    # F_hat ramps from 0 at 2 s to -32 kN at 3 s: within 1.6 kN (5 %) from 2.95 s.
    d = signals(F_hat=lambda t: np.where(t >= 2.0, -32e3 * np.clip(t - 2.0, 0, 1), 0.0))
    assert RM.load_entry_time(d) == pytest.approx(0.95, abs=1e-9)
    d = signals(F_hat=lambda t: 0 * t)
    assert RM.load_entry_time(d) == math.inf


def test_final_load_error_and_pressure_extremes_and_faults():
    d = signals(
        F_hat=lambda t: np.where(t >= 2.0, -28.8e3, 0.0),
        P1=lambda t: 5e6 + 1e6 * np.sin(t),
        fault=lambda t: (np.abs(t - 3.0) < 0.012).astype(float),
    )
    m = RM.run_metrics(d, 1)
    assert m["load_final_err"] == pytest.approx(0.10, rel=1e-12)
    assert m["P_max"] == pytest.approx(6e6, rel=1e-6) and m["P_min"] == pytest.approx(3e6)
    assert m["fault_samples"] == 5  # t = 2.990 ... 3.010
    assert m["finite"]
    bad = signals(x=lambda t: np.where(t > 5, np.nan, 0.1))
    assert not RM.run_metrics(bad, 1)["finite"]


def test_case3_settle_time():
    d = signals(
        stop=4.0, x=lambda t: 0.5 - 2e-3 * np.exp(-(t - 2.0).clip(0) * 10) * (t >= 2.0), x_d=lambda t: 0.5 + 0 * t
    )
    d["x"][: int(2.0 / H)] = 0.1
    m = RM.run_metrics(d, 3)
    # 2 mm * exp(-10 (t - 2)) <= 0.5 mm from t = 2 + ln(4)/10 = 2.1386 s: first sample after is 2.140 s.
    assert m["settle"] == pytest.approx(2.140, abs=1e-9)
    assert "rms_e" not in m


# ------------------------------------------------------------------ evaluation of records
def rec(set_, group, case, mode, master, metrics, plant_index=None):
    cfg = {"set": set_, "group": group, "case": case, "mode": mode, "master": master, "plant_index": plant_index}
    if metrics is None:
        return {"config": cfg, "status": "error", "error": "boom", "metrics": None}
    return {"config": cfg, "status": "ok", "error": "", "metrics": metrics}


def good(case, **over):
    m = {
        "finite": True,
        "P_min": 1e6,
        "P_max": 10e6,
        "fault_samples": 0,
        "hold_p2p": 1e-6,
        "hold_tv_u1": 0.01,
        "load_final_err": 0.01,
        "holds": True,
    }
    if case == 1:
        m.update(rms_e=0.1e-3, rms_z1_ctrl=0.1e-3, load_entry=0.5)
    if case == 3:
        m.update(settle=2.3)
    m.update(over)
    m["holds"] = RM.holds(m)
    return m


def row(rows, key):
    (r,) = [r for r in rows if r.key == key]
    return r


def test_nominal_rows_judge_c1_per_master():
    records = [
        rec("nominal", "ideal", 1, mode, master, good(1, rms_e=0.15e-3))
        for mode in (1, 2, 4)
        for master in ("gauss-seidel", "jacobi")
    ]
    rows = RM.evaluate(records)
    assert row(rows, "nominal.ideal.case1.rms_e.GS").passed == {"gauss-seidel": False}  # 0.15 > 0.13
    assert row(rows, "nominal.ideal.case1.rms_e.J").passed == {"jacobi": True}  # 0.15 <= 0.20
    assert row(rows, "nominal.ideal.case1.load_entry").passed == {"gauss-seidel": True, "jacobi": True}


def test_a_failed_run_fails_its_targets():
    records = [rec("sensing", "S1", 1, 1, "gauss-seidel", None), rec("sensing", "S1", 1, 1, "jacobi", good(1))]
    r = row(RM.evaluate(records), "sensing.S1.case1.hold_p2p")
    assert r.passed == {"gauss-seidel": False, "jacobi": True}
    assert r.values[1, "gauss-seidel"] is None


def test_margin_gain_rows_need_a_completed_run():
    records = [
        rec("margins", "kv2x0.5", 1, 1, "gauss-seidel", good(1, finite=False)),
        rec("margins", "kv2x0.5", 1, 1, "jacobi", good(1, fault_samples=3)),
    ]
    rows = RM.evaluate(records)
    r = row(rows, "margins.kv2x0.5.case1.rms_e")
    assert r.passed == {"gauss-seidel": False, "jacobi": True} and r.values[1, "gauss-seidel"] == math.inf
    r = row(rows, "margins.kv2x0.5.case1.faults")
    assert r.passed == {} and r.values[1, "jacobi"] == 3


def test_soft_spring_margin_needs_no_fault():
    records = [rec("margins", "soft400", 3, 1, "gauss-seidel", good(3, fault_samples=1))]
    rows = RM.evaluate(records)
    assert row(rows, "margins.soft400.case3.faults").passed == {"gauss-seidel": False}
    assert row(rows, "margins.soft400.case3.hold_p2p").passed == {"gauss-seidel": True}


def mc_records(n, rms_c1, rms_m4, settle=None, c1_case1_over=None):
    out = []
    for p in range(n):
        for mode, rms in ((1, rms_c1[p]), (2, 1e-3), (4, rms_m4[p])):
            over = (c1_case1_over or {}).get(p, {}) if mode == 1 else {}
            out.append(rec("mc", f"plant{p}", 1, mode, "gauss-seidel", good(1, rms_e=rms, **over), p))
            out.append(
                rec(
                    "mc",
                    f"plant{p}",
                    3,
                    mode,
                    "gauss-seidel",
                    good(3, settle=(settle[p] if settle and mode == 1 else 2.3)),
                    p,
                )
            )
    return out


def test_mc_required_share():
    assert RM.mc_required(100) == 95
    assert RM.mc_required(20) == 19
    assert RM.mc_required(1) == 1


def test_mc_percentile_worst_and_counts():
    n = 20
    rms = np.linspace(0.1e-3, 2.1e-3, n)  # worst 2.1 mm > 2 mm
    settle = [2.3] * 18 + [2.6, math.inf]  # 18 of 20 < 19 required
    rows = RM.evaluate(mc_records(n, rms, rms * 2, settle))
    assert row(rows, "mc.rms_p95").values[1, "gauss-seidel"] == pytest.approx(np.percentile(rms, 95))
    assert row(rows, "mc.rms_p95").passed == {"gauss-seidel": np.percentile(rms, 95) <= 1e-3}
    assert row(rows, "mc.rms_worst").values[1, "gauss-seidel"] == pytest.approx(2.1e-3)
    assert row(rows, "mc.rms_worst").passed == {"gauss-seidel": False}
    assert row(rows, "mc.settle").values[1, "gauss-seidel"] == 18
    assert row(rows, "mc.settle").passed == {"gauss-seidel": False}
    assert row(rows, "mc.beats_m4").values[1, "gauss-seidel"] == 20
    assert row(rows, "mc.beats_m4").passed == {"gauss-seidel": True}
    assert row(rows, "mc.rms_median").passed == {}


def test_mc_faults_and_limit_cycles_in_any_plant_fail():
    n = 20
    rms = np.full(n, 0.3e-3)
    over = {4: {"fault_samples": 1}, 7: {"hold_p2p": 25e-6}}
    rows = RM.evaluate(mc_records(n, rms, rms * 2, c1_case1_over=over))
    assert row(rows, "mc.faults").values[1, "gauss-seidel"] == 1
    assert row(rows, "mc.limit_cycles").values[1, "gauss-seidel"] == 1
    assert row(rows, "mc.faults").passed == {"gauss-seidel": False}
    assert row(rows, "mc.rms_p95").passed == {"gauss-seidel": True}
    rows = RM.evaluate(mc_records(n, rms, rms * 0.5))
    assert row(rows, "mc.beats_m4").values[1, "gauss-seidel"] == 0


def test_mc_a_failed_run_fails_the_set():
    records = mc_records(20, np.full(20, 0.3e-3), np.full(20, 0.6e-3))
    records[0] = dict(records[0], status="error", metrics=None)  # plant 0, Case 1, C1
    rows = RM.evaluate(records)
    for key in ("mc.rms_p95", "mc.rms_worst", "mc.faults", "mc.beats_m4"):
        assert row(rows, key).passed == {"gauss-seidel": False}, key


def test_format():
    assert RM.fmt(0.316e-3, "mm") == "0.316"
    assert RM.fmt(17.4e6, "MPa") == "17.4"
    assert RM.fmt(math.inf, "s") == "inf"
    assert RM.fmt(None, "mm") == "err"
    assert RM.fmt(19, "plants") == "19"


def test_sets_with_the_same_group_names_stay_apart():
    records = [
        rec("sensing", "S1", 1, 1, "gauss-seidel", good(1, rms_e=1.2e-3)),
        rec("sens_d0", "S1", 1, 1, "gauss-seidel", good(1, rms_e=0.1e-3)),
    ]
    rows = RM.evaluate(records)
    judged = row(rows, "sensing.S1.case1.rms_z1")
    assert judged.values[1, "gauss-seidel"] == 1.2e-3 and judged.passed == {"gauss-seidel": False}
    known = row(rows, "sens_d0.S1.case1.rms_z1")
    assert known.values[1, "gauss-seidel"] == 0.1e-3 and known.passed == {}


def test_interface_metrics_read_the_events():
    """The step of u_v1 at re-enabling, the overshoot past where the reference comes to rest (seen from x at
    re-enabling), and the fastest planned extension 0.3 s after v_max was lowered."""
    # Re-enabled at 3.5 s 50 mm above a reference that rests at 0.1 m; x then dips 2 mm below it.
    x = lambda t: np.where(  # noqa: E731
        t < 3.5, 0.15, 0.1 + 0.05 * np.exp(-(t - 3.5) / 0.1) - 0.002 * np.exp(-((t - 5.0) ** 2) / 0.01)
    )
    u = lambda t: np.where(t < 3.5 - 1e-9, 0.0, 0.04)  # noqa: E731
    d = signals(x=x, u_v1=u, x_r_dot=lambda t: np.where(t < 2.9, 0.4, 0.19))
    events = [
        {"t": 3.0, "controller": {"enable": False}},
        {"t": 3.5, "controller": {"enable": True}},
        {"t": 2.6, "controller": {"v_max": 0.2}},
    ]
    m = RM.run_metrics(d, 1, events)
    assert m["enable_jump_u1"] == pytest.approx(0.04, abs=1e-12)
    assert m["overshoot_rest"] == pytest.approx(0.002, rel=1e-3)
    assert m["xr_dot_max_after"] == pytest.approx(0.19, abs=1e-12)
    assert "enable_jump_u1" not in RM.run_metrics(d, 1)


def test_reference_overshoot_counts_from_the_received_set_point():
    # x_d ramps down to 0.1 m, reaching it at 5.2 s; quantized to 1 mm it is 0.100 from 5.165 s on (below
    # 0.1005 m). A plan that dips 0.3 mm below 0.1 m at 5.18 s passes that set-point while the smooth x_d
    # still moves: it counts for the quantized reference, and not for the exact one (which then still moves).
    def ramp(t):
        return np.where(t < 5.0, 0.1025, np.where(t < 5.2, 0.1025 - 0.0125 * (t - 5.0), 0.1))

    def dip(t):
        return np.where(np.abs(t - 5.18) < 1e-9, 0.0997, ramp(t))

    d = signals(x_d=ramp, x_r=dip, x=ramp)
    q = RM.reference_metrics(d, {"quant": 1e-3})
    assert q["ref_over"] == pytest.approx(0.3e-3, abs=1e-12)
    assert RM.reference_metrics(d, {})["ref_over"] == 0.0
    # The final hold still starts when the move ends: u_v1 moving before 5.2 s adds no variation.
    d["u_v1"] = np.where(d["t"] < 5.19, np.sin(d["t"] * 100.0), 0.0)
    assert RM.reference_metrics(d, {"quant": 1e-3})["ref_tv"] == 0.0


def test_reference_final_hold_behind_an_infeasible_x_d_starts_when_the_plan_arrives():
    # x_d stops at 2.2 s; the plan, behind it, arrives (within 0.1 mm of its rest) at 2.4 s, and u_v1
    # works until then. Behind (Case 3) the hold starts at 2.4 s; otherwise at the end of x_d's move.
    def x_d(t):
        return np.where(t < 2.2, 0.1 + 0.4 * (t - 2.0) / 0.2 * (t > 2.0), 0.5)

    def x_r(t):
        return np.where(t < 2.4, 0.1 + 0.4 * np.clip((t - 2.0) / 0.4, 0.0, 1.0), 0.5)

    d = signals(stop=4.0, x_d=x_d, x_r=x_r, x=x_r)
    d["u_v1"] = np.where((d["t"] > 2.0) & (d["t"] < 2.39), 0.5 * np.sin(d["t"] * 300.0), 0.0)
    assert RM.reference_metrics(d, {}, behind=True)["ref_tv"] == 0.0
    assert RM.reference_metrics(d, {})["ref_tv"] > 1.0
