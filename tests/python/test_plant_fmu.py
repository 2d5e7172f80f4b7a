"""ImsPlant through fmpy: bad inputs and impossible parameters, solver statistics, direction of motion."""

import math

import pytest
from fmu_util import Slave


@pytest.mark.parametrize(
    "bad", [{"u_v1": float("nan")}, {"u_v2": float("-inf")}, {"F_ext": float("inf")}, {"F_ext": -1e12}]
)
def test_refused_inputs_keep_the_state_and_the_instance_usable(plant_fmu, bad):
    """A NaN, infinite or implausible input is refused when set (fmi2Discard: the standard's fmi2Error
    would end the instance), the previous value is kept, and the next step with finite inputs works."""
    p = Slave(plant_fmu)
    p.init()
    t = 0.0
    for _ in range(40):
        p.set(u_v1=0.2, u_v2=-0.2, F_ext=-5e3)
        p.fmu.doStep(t, 0.005)
        t += 0.005
    before = p.get("x", "x_dot", "P1", "P2")
    name, value = next(iter(bad.items()))
    kept = p.get(name)
    status = p.set_status(name, value)
    assert status == 2, "fmi2Discard"
    assert p.get(name) == kept, "the previous value is kept"
    assert p.get("x", "x_dot", "P1", "P2") == before, "the plant state is unchanged"
    assert any(
        m[0] == 2 and f"'{name}'" in m[2] and ("not a finite number" in m[2] or "F_ext_max" in m[2]) for m in p.messages
    ), p.messages
    p.set(u_v1=0.2, u_v2=-0.2, F_ext=-5e3)
    p.fmu.doStep(t, 0.005)
    assert p.get("x") != before[0], "the instance steps on"
    p.close()


def test_a_tiny_step_does_not_poison_the_next(plant_fmu):
    p = Slave(plant_fmu)
    p.init()
    p.set(u_v1=0.3, u_v2=-0.3, F_ext=0.0)
    t = 0.0
    for h in [1e-16, 0.005, 1e-16, 1e-16, 0.005, 0.005]:
        p.fmu.doStep(t, h)
        t += h
    assert p.get("x") > 0.1
    p.close()


@pytest.mark.parametrize(
    "params,culprit",
    [
        ({"P2_0": 25e6}, "'P2_0' = 2.5e+07"),
        ({"F_ext": 50e3}, "'F_ext' = 50000"),
        ({"F_ext": -200e3}, "'F_ext' = -200000"),
    ],
)
def test_initialization_errors_name_the_culprit_and_its_value(plant_fmu, params, culprit):
    p = Slave(plant_fmu)
    errors = p.init_refused(**params)
    assert any(culprit in e for e in errors), p.messages
    p.close()


@pytest.mark.parametrize(
    "params,name",
    [
        ({"A2": 7e-3}, "A2"),
        ({"V01": 0.0}, "V01"),
        ({"Ps": 2e5, "Pt": 3e5}, "Ps"),
        ({"x0": 0.8}, "x0"),
        ({"x0": -0.1}, "x0"),
        ({"m": -1.0}, "'m'"),
    ],
)
def test_impossible_parameters_are_rejected_naming_them(plant_fmu, params, name):
    p = Slave(plant_fmu)
    errors = p.init_refused(**params)
    assert any(name.strip("'") in e for e in errors), errors
    p.close()


def test_solver_statistics_are_readable_and_grow(plant_fmu):
    p = Slave(plant_fmu)
    p.init()
    p.set(u_v1=0.5, u_v2=-0.5, F_ext=0.0)
    p.fmu.doStep(0.0, 0.005)
    s1 = p.get("solver_steps", "rhs_evals")
    p.fmu.doStep(0.005, 0.005)
    s2 = p.get("solver_steps", "rhs_evals")
    assert s2[0] > s1[0] > 0 and s2[1] > s1[1] >= 6 * s1[0]
    p.close()


@pytest.mark.parametrize("u,sign", [(0.3, 1), (-0.3, -1)])
def test_valve_1_moves_the_piston_the_right_way(plant_fmu, u, sign):
    p = Slave(plant_fmu)
    p.init(x0=0.3)
    t = 0.0
    for _ in range(40):
        p.set(u_v1=u, u_v2=-u, F_ext=0.0)
        p.fmu.doStep(t, 0.005)
        t += 0.005
    x, v = p.get("x", "x_dot")
    assert sign * (x - 0.3) > 0.01 and sign * v > 0 and math.isfinite(x)
    p.close()
