"""ImsScenario against the independent formulas of the paper's three cases and of case 4 (your own move)."""

import pytest
from cases_reference import CASES
from fmu_util import Slave


def run(path, case, h, accumulate, stop_defined):
    fn, stop = CASES[case]
    s = Slave(path)
    s.init(stop=stop if stop_defined else None, case=case)
    n = int(round(stop / h))
    worst = 0.0
    t = 0.0
    for k in range(n + 1):
        nominal = k * h
        x, v, f = s.get("x_d", "x_d_dot", "F_ext")
        rx, rv, rf = fn(nominal)
        worst = max(worst, abs(x - rx), abs(v - rv), abs(f - rf) / 32e3)
        if k < n:
            s.fmu.doStep(t if accumulate else nominal, h)
            t = t + h if accumulate else (k + 1) * h
    s.close()
    return worst


@pytest.mark.parametrize("case", [1, 2, 3])
@pytest.mark.parametrize("h", [0.001, 0.005])
@pytest.mark.parametrize("accumulate", [True, False])
def test_outputs_match_the_formulas(scenario_fmu, case, h, accumulate):
    assert run(scenario_fmu, case, h, accumulate, stop_defined=False) <= 1e-12


def test_with_stop_time_defined(scenario_fmu):
    assert run(scenario_fmu, 2, 0.005, True, stop_defined=True) <= 1e-12


@pytest.mark.parametrize("bad", [0, 5, -1])
def test_unknown_case_is_rejected_when_initialization_ends(scenario_fmu, bad):
    s = Slave(scenario_fmu, logging=True)
    s.init_refused(case=bad)
    s.close()


def test_default_experiment(scenario_fmu):
    from fmpy import read_model_description

    de = read_model_description(str(scenario_fmu)).defaultExperiment
    assert float(de.stepSize) == 0.005


def own_move(t):
    """Case 4 with x_start = 0.35 m, x_end = 0.05 m, t_start = 0.5 s, v_move = 0.25 m/s, a_move = 2.5 m/s2,
    F_load = 5 kN from 0.3 s: 0.1 s of acceleration, 1.1 s of cruise, 0.1 s of deceleration, downwards."""
    t1, t2, t3 = 0.6, 1.7, 1.8
    if t < 0.5:
        x, v = 0.35, 0.0
    elif t < t1:
        x, v = 0.35 - 0.5 * 2.5 * (t - 0.5) ** 2, -2.5 * (t - 0.5)
    elif t < t2:
        x, v = 0.35 - 0.0125 - 0.25 * (t - t1), -0.25
    elif t < t3:
        x, v = 0.05 + 0.5 * 2.5 * (t3 - t) ** 2, -2.5 * (t3 - t)
    else:
        x, v = 0.05, 0.0
    return x, v, (5e3 if t >= 0.3 else 0.0)


def test_case_4_is_your_own_move_and_load(scenario_fmu):
    s = Slave(scenario_fmu)
    s.init(case=4, x_start=0.35, x_end=0.05, t_start=0.5, v_move=0.25, a_move=2.5, F_load=5e3, t_load=0.3)
    worst = 0.0
    for k in range(500):
        t = k * 0.005
        x, v, f = s.get("x_d", "x_d_dot", "F_ext")
        # x_d and x_d_dot are continuous; the load steps at 0.3 s, which a time within 1e-9 s reaches.
        rx, rv, _ = own_move(t)
        rf = own_move(t + 1e-9)[2]
        worst = max(worst, abs(x - rx), abs(v - rv), abs(f - rf) / 5e3)
        s.fmu.doStep(t, 0.005)
    s.close()
    assert worst <= 1e-12
