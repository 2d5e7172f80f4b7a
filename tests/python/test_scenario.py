"""ImsScenario against the independent formulas of the three cases."""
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


@pytest.mark.parametrize("bad", [0, 4, -1])
def test_unknown_case_is_rejected_when_initialization_ends(scenario_fmu, bad):
    s = Slave(scenario_fmu, logging=True)
    s.init_refused(case=bad)
    s.close()


def test_default_experiment(scenario_fmu):
    from fmpy import read_model_description

    de = read_model_description(str(scenario_fmu)).defaultExperiment
    assert float(de.stepSize) == 0.005
