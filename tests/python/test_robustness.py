"""Whatever a master feeds them, the FMUs neither crash nor hand on NaN: random inputs, extreme finite
values, NaN and infinities, through fmpy (fixed seeds, so a failure reproduces)."""

import math
import random

import pytest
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
def test_plant_refuses_bad_inputs_and_steps_on(plant_fmu, seed):
    """Non-finite and implausible inputs are refused when set (fmi2Discard, previous value kept); every
    step with the inputs it accepted succeeds and keeps the state finite."""
    rng = random.Random(seed)
    p = Slave(plant_fmu)
    p.init()
    outs = real_outputs(p)
    t, refused = 0.0, 0
    for _ in range(600):
        for name, scale in (("u_v1", 1.0), ("u_v2", 1.0), ("F_ext", 5e4)):
            x = pick(rng, scale)
            kept = p.get(name)
            if p.set_status(name, x) != 0:
                refused += 1
                assert not math.isfinite(x) or abs(x) > 1e6, f"{name} = {x} refused"
                assert p.get(name) == kept, "a refused value leaves the previous one"
        p.fmu.doStep(t, 0.005)
        t += 0.005
        assert all(math.isfinite(x) for x in p.fmu.getReal(outs[:4]))
    assert refused > 0, "the random inputs include non-finite ones"
    p.close()
