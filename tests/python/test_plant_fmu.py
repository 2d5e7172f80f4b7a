"""ImsPlant through fmpy: bad inputs and impossible parameters, solver statistics, direction of motion."""
import math

import pytest
from fmpy.fmi1 import FMICallException

from fmu_util import Slave


@pytest.mark.parametrize("bad", [{"u_v1": float("nan")}, {"u_v2": float("-inf")}, {"F_ext": float("inf")}])
def test_non_finite_inputs_fail_the_step_and_keep_the_state(plant_fmu, bad):
    p = Slave(plant_fmu)
    p.init()
    t = 0.0
    for _ in range(40):
        p.set(u_v1=0.2, u_v2=-0.2, F_ext=-5e3)
        p.fmu.doStep(t, 0.005)
        t += 0.005
    before = p.get("x", "x_dot", "P1", "P2")
    p.set(**bad)
    with pytest.raises(FMICallException, match="status 3"):
        p.fmu.doStep(t, 0.005)
    assert p.get("x", "x_dot", "P1", "P2") == before, "the plant state is unchanged"
    name = next(iter(bad))
    assert any(m[0] == 3 and f"'{name}'" in m[2] and "not a finite number" in m[2] for m in p.messages), p.messages
    p.fmu.freeInstance()


@pytest.mark.parametrize("params,name", [
    ({"A2": 7e-3}, "A2"),
    ({"V01": 0.0}, "V01"),
    ({"Ps": 2e5, "Pt": 3e5}, "Ps"),
    ({"x0": 0.8}, "x0"),
    ({"x0": -0.1}, "x0"),
    ({"m": -1.0}, "'m'"),
])
def test_impossible_parameters_are_rejected_naming_them(plant_fmu, params, name):
    p = Slave(plant_fmu)
    p.set(**params)
    p.fmu.setupExperiment(startTime=0.0)
    p.fmu.enterInitializationMode()
    with pytest.raises(Exception):
        p.fmu.exitInitializationMode()
    errors = [m[2] for m in p.messages if m[0] >= 3]
    assert any(name.strip("'") in e for e in errors), errors
    p.fmu.freeInstance()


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
