"""Whatever a master feeds them, the FMUs neither crash nor hand on NaN: random inputs, extreme finite
values, NaN and infinities, through fmpy (fixed seeds, so a failure reproduces)."""
import math
import random

import pytest
from fmpy.fmi1 import FMICallException

from fmu_util import Slave

EXTREMES = [0.0, 1e-300, -1e-300, 1e300, -1e300, 1e10, -1e10, float("nan"), float("inf"), -float("inf")]


def pick(rng, scale):
    return rng.choice(EXTREMES) if rng.random() < 0.3 else rng.uniform(-1.0, 1.0) * scale


def real_outputs(s):
    return [v.valueReference for v in s.md.modelVariables if v.causality == "output" and v.type == "Real"]


@pytest.mark.parametrize("seed", [1, 2])
def test_controller_outputs_stay_finite_and_in_range(controller_fmu, seed):
    rng = random.Random(seed)
    c = Slave(controller_fmu)
    c.init()
    outs = real_outputs(c)
    t, statuses = 0.0, set()
    for _ in range(5000):
        c.set(**{n: pick(rng, sc) for n, sc in zip(("x", "x_dot", "P1", "P2", "x_d"), (0.6, 1.0, 2e7, 2e7, 0.6))})
        statuses.add(c.fmu.fmi2DoStep(c.fmu.component, t, 0.005, 1))
        t += 0.005
        o = c.fmu.getReal(outs)
        assert all(math.isfinite(x) for x in o)
        assert abs(o[0]) <= 1.0 and abs(o[1]) <= 1.0
    assert statuses <= {0, 1}, "only fmi2OK and fmi2Warning: bad inputs are handled, never fatal"
    assert c.get("samples") == 5000
    c.close()


@pytest.mark.parametrize("seed", [1, 2])
def test_plant_refuses_bad_steps_and_recovers_after_reset(plant_fmu, seed):
    rng = random.Random(seed)
    p = Slave(plant_fmu)
    p.init()
    outs = real_outputs(p)
    t, errors = 0.0, 0
    for _ in range(600):
        p.set(u_v1=pick(rng, 1.0), u_v2=pick(rng, 1.0), F_ext=pick(rng, 5e4))
        before = p.fmu.getReal(outs[:4])
        try:
            p.fmu.doStep(t, 0.005)
            t += 0.005
            assert all(math.isfinite(x) for x in p.fmu.getReal(outs[:4]))
        except FMICallException:
            errors += 1
            assert p.fmu.getReal(outs[:4]) == before, "a refused step leaves the state as it was"
            p.fmu.reset()
            p.init()
            t = 0.0
    assert errors > 0, "the random inputs include non-finite ones"
    p.close()
