"""ImsController through fmpy: sampled-data semantics, safe state, parameter checks, and the closed-loop
behaviour of the printed structure and of modes 2 and 3 (the default structure's claims are in
test_paper_claims.py)."""

import math

import numpy as np
import pytest
from fmu_util import Slave

from ims_cosim import run

PRINTED = {"structure": 2, "k1": 13.7, "k2": 56.9, "k3": 51.8, "kp2": 20.3, "w3": 1e-10, "gamma_3": 300.0}
INPUTS = ("x", "x_dot", "P1", "P2", "x_d")


def meas(k):
    s = 0.001 * k
    return {
        "x": 0.1 + 0.05 * math.sin(s),
        "x_dot": 0.05 * math.cos(s),
        "P1": 5e6,
        "P2": 3e6,
        "x_d": 0.1 + 0.1 * (1 - math.cos(2 * s)),
    }


def test_short_master_steps_hold_outputs_between_samples(controller_fmu):
    c = Slave(controller_fmu)
    c.init(**meas(0))
    t, h = 0.0, 0.001
    seen = []
    for k in range(100):
        c.set(**meas(k))
        seen.append((c.get("u_v1", "samples")))
        c.fmu.doStep(t, h)
        t += h
    c.close()
    u = np.array([s[0] for s in seen])
    samples = np.array([s[1] for s in seen])
    changes = np.nonzero(np.diff(u))[0] + 1
    # Updates only at multiples of T_s = 5 ms (every 5th master step).
    assert len(changes) > 10
    assert all(k % 5 == 0 for k in changes), changes
    assert samples[-1] == 20


def test_long_master_steps_run_every_update_and_warn_once(controller_fmu):
    c = Slave(controller_fmu)
    c.init(**meas(0))
    t = 0.0
    for k in range(10):
        c.set(**meas(20 * k))
        c.fmu.doStep(t, 0.02)
        t += 0.02
    assert c.get("samples") == 40
    warnings = [m for m in c.messages if "longer than T_s" in m[2]]
    assert len(warnings) == 1
    c.close()


def test_gauss_seidel_sees_no_delay_and_jacobi_exactly_one_sample(controller_fmu):
    """Outputs read after setting inputs at a sample instant are that sample's; the step commits them."""
    a, b = Slave(controller_fmu, name="a"), Slave(controller_fmu, name="b")
    a.init(**meas(0))
    b.init(**meas(0))
    t = 0.0
    for k in range(50):
        a.set(**meas(5 * k))
        preview = a.get("u_v1", "u_v2", "x_r")
        a.fmu.doStep(t, 0.005)
        assert a.get("u_v1", "u_v2", "x_r") == preview, "the step commits the previewed sample"
        before = b.get("u_v1")
        b.set(**meas(5 * k))
        b.fmu.doStep(t, 0.005)
        if k > 0:
            assert before == last_b  # noqa: F821 - a Jacobi master reads the previous sample's output
        last_b = b.get("u_v1")
        assert last_b == preview[0], "same inputs, same sample: same result"
        t += 0.005
    a.close()
    b.close()


@pytest.mark.parametrize("bad", [{"P1": float("nan")}, {"x": float("inf")}, {"P2": 80e6}, {"P1": -20e6}])
def test_bad_inputs_close_both_valves_and_warn(controller_fmu, bad):
    c = Slave(controller_fmu)
    c.init(**meas(0))
    t = 0.0
    for k in range(20):
        c.set(**meas(5 * k))
        c.fmu.doStep(t, 0.005)
        t += 0.005
    theta_before = c.get("theta_hat_3")
    c.set(**{**meas(100), **bad})
    status = c.fmu.fmi2DoStep(c.fmu.component, t, 0.005, 1)
    assert status == 1, "fmi2Warning"
    u1, u2, fault = c.get("u_v1", "u_v2", "fault")
    assert (u1, u2) == (0.0, 0.0) and fault in (1, 3)
    outs = c.fmu.getReal(
        [v.valueReference for v in c.md.modelVariables if v.causality == "output" and v.type == "Real"]
    )
    assert all(math.isfinite(x) for x in outs), "outputs are never NaN"
    assert c.get("theta_hat_3") == theta_before, "the control law's state is kept"
    assert any(m[0] == 1 and ("non-finite" in m[2] or "plausible" in m[2]) for m in c.messages), c.messages
    # Valid inputs again: control resumes.
    c.set(**meas(105))
    c.fmu.doStep(t + 0.005, 0.005)
    assert c.get("fault") == 0
    c.close()


@pytest.mark.parametrize(
    "params,name",
    [
        ({"A2": 0.01}, "'A2'"),
        ({"v_max": -0.1}, "'v_max'"),
        ({"T_s": 0.0}, "T_s"),
        ({"theta_hat_0_3": 1e3}, "'theta_hat_0_3'"),
        ({"mode": 5}, "mode"),
        ({"velocity_source": 3}, "velocity_source"),
        ({"meas_delay": 9}, "meas_delay"),
        ({"psi_min": 1.5}, "psi_min"),
    ],
)
def test_impossible_parameters_are_rejected_naming_them(controller_fmu, params, name):
    c = Slave(controller_fmu)
    errors = c.init_refused(**params)
    assert any(name in e for e in errors), c.messages
    c.close()


def _fhat_entry(d):
    t, err = d["t"], np.abs(d["F_hat"] - d["F_ext"]) / 32e3
    inside = np.nonzero((t >= 2.0) & (err <= 0.05))[0]
    assert len(inside), "F_hat never enters the 5 % band"
    k = inside[0]
    return t[k] - 2.0, err[k:].max()


def test_printed_structure_meets_the_load_estimate_claim_under_gauss_seidel():
    entry, worst = _fhat_entry(run(1, mode=1, master="gauss-seidel", controller=PRINTED))
    assert entry <= 1.5 and worst <= 0.10, (entry, worst)


def test_mode_2_does_not_adapt_the_load():
    d = run(1, mode=2, master="gauss-seidel")
    assert np.all(d["F_hat"] == 0.0) and np.all(d["theta_hat_3"] == 0.0)


@pytest.mark.parametrize("master", ["gauss-seidel", "jacobi"])
def test_mode_3_does_not_plan(master):
    d = run(3, mode=3, master=master)
    # x_r is the reference itself (sampled x_d, one sample later under Jacobi).
    lag = 1 if master == "jacobi" else 0
    assert np.array_equal(d["x_r"][1 + lag :], d["x_d"][1 : len(d["x_d"]) - lag])
    assert np.max(np.abs(d["x_r_dot"])) > 0.59, "C3 follows the reference's 0.6 m/s"


def test_the_machine_interface_enable_and_tunable_parameters(controller_fmu):
    """enable = false closes both valves and holds the plan at the measured position; the gains, the
    planner's limits and `mode` may change while running (tunable), taking effect at the next sample; a
    tunable value that fails the checks is refused naming it, and the previous value is kept; a fixed
    parameter stays fixed; a state saved right after a change restores."""
    md = {v.name: v for v in Slave(controller_fmu).md.modelVariables}
    assert md["enable"].causality == "input" and md["enable"].start in ("true", True)
    for name in ("mode", "v_max", "a_max", "kx", "base_p2", "k1", "P_eps"):
        assert md[name].variability == "tunable", name
    for name in ("T_s", "A1", "structure", "psi_max"):
        assert md[name].variability == "fixed", name
    c = Slave(controller_fmu)
    c.init(**meas(0))
    t = 0.0
    for k in range(40):
        c.set(**meas(5 * k))
        c.fmu.doStep(t, 0.005)
        t += 0.005
    assert c.get("u_v1") != 0.0
    c.set(enable=False)
    c.set(**meas(200))
    c.fmu.doStep(t, 0.005)
    t += 0.005
    assert c.get("u_v1", "u_v2", "fault") == [0.0, 0.0, 0]
    assert c.get("x_r") == pytest.approx(meas(200)["x"], abs=1e-12), "the plan holds at the measured x"
    c.set(enable=True)
    assert c.set_status("v_max", 0.2) == 0  # fmi2OK: tunable
    c.set(mode=4)  # raises unless fmi2OK
    state = c.fmu.getFMUstate()
    assert c.set_status("v_max", -1.0) == 3, "fmi2Error for an impossible tunable value"
    assert any("v_max" in m[2] for m in c.messages), c.messages
    assert c.get("v_max") == 0.2, "the previous value is kept"
    assert c.set_status("T_s", 0.01) == 3, "T_s is fixed"
    for k in range(41, 80):
        c.set(**meas(5 * k))
        c.fmu.doStep(t, 0.005)
        t += 0.005
        assert c.get("x_r_dot") <= 0.2 + 1e-12
        assert c.get("fault") == 0
    c.fmu.setFMUstate(state)
    assert c.get("mode", "v_max") == [4, 0.2], "the state saved after the change restores"
    c.close()
