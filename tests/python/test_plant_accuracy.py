"""Accuracy of the packaged plant FMU (target/fmu/ImsPlant.fmu) against the independent
scipy reference (plant_reference.py, DOP853 at rtol 1e-10), on open-loop profiles with steps,
ramps and sines of both valves and the load, reverse flow, cavitation and end stops.

Criterion: max |fmu - ref| / max(|ref|, floor) < 1e-6 for x, P1, P2 at every communication
point, with floors 1e-2 m and 1e5 Pa (so near-zero positions and near-floor pressures are
judged on 1e-8 m and 0.1 Pa absolute).
"""

import pathlib

import numpy as np
import pytest
from plant_profiles import PROFILES, H, sampled
from plant_reference import Params, relative_errors, simulate

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU = ROOT / "target" / "fmu" / "ImsPlant.fmu"

pytestmark = pytest.mark.skipif(not FMU.exists(), reason=f"{FMU} not built yet (run fmu-build first)")

REAL_PARAMS = [
    "m",
    "b",
    "A1",
    "A2",
    "beta_e",
    "kv1",
    "kv2",
    "V01",
    "V02",
    "x_max",
    "Ps",
    "Pt",
    "x0",
    "P2_0",
    "tau_spool",
    "p_cr",
]
OUTPUTS = ["x", "x_dot", "P1", "P2", "x_ddot", "Q1", "Q2"]


def run_fmu(p: Params, inputs: np.ndarray, tolerance=None):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(FMU))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipdir = extract(str(FMU))
    fmu = FMU2Slave(
        guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="plant"
    )
    fmu.instantiate()
    try:
        d = p.as_dict()
        fmu.setReal([vr[n] for n in REAL_PARAMS], [float(d[n]) for n in REAL_PARAMS])
        fmu.setBoolean([vr["init_equilibrium"]], [bool(p.init_equilibrium)])
        if tolerance is not None:
            fmu.setReal([vr["tolerance"]], [tolerance])
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setReal([vr["u_v1"], vr["u_v2"], vr["F_ext"]], [float(c) for c in inputs[0]])
        fmu.exitInitializationMode()
        out_vr = [vr[n] for n in OUTPUTS]
        rows = [fmu.getReal(out_vr)]
        t = 0.0
        for u in inputs:
            fmu.setReal([vr["u_v1"], vr["u_v2"], vr["F_ext"]], [float(c) for c in u])
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)  # raises on failure
            t += H
            rows.append(fmu.getReal(out_vr))
        fmu.terminate()
    finally:
        fmu.freeInstance()
    return np.array(rows)


CASES = [(name, tau) for name in PROFILES for tau in (0.0, 0.01)]


@pytest.mark.parametrize("name,tau", CASES, ids=[f"{n}-tau{t}" for n, t in CASES])
def test_fmu_matches_reference(name, tau):
    x0, inputs = sampled(name)
    p = Params(x0=x0, tau_spool=tau)
    ref, aux, _ = simulate(p, inputs, H)
    got = run_fmu(p, inputs)
    err = relative_errors(got[:, [0, 1, 2, 3]], ref[:, :4])
    assert max(err["x"], err["P1"], err["P2"]) < 1e-6, err
    # algebraic outputs after each step, evaluated with that step's held inputs
    acc_err = np.max(np.abs(got[1:, 4] - aux[:, 0]) / np.maximum(np.abs(aux[:, 0]), 1.0))
    q_err = np.max(np.abs(got[1:, 5:7] - aux[:, 1:3]) / np.maximum(np.abs(aux[:, 1:3]), 1e-5))
    assert acc_err < 1e-4 and q_err < 1e-4, (acc_err, q_err)


def test_fmu_parameters_are_applied():
    # Non-default plant and initial conditions, no equilibrium start.
    x0, inputs = sampled("steps")
    p = Params(
        x0=0.2,
        m=650.0,
        b=3500.0,
        beta_e=0.8e9,
        kv1=1.5e-6,
        kv2=1.9e-6,
        V01=7e-4,
        V02=4e-4,
        Ps=18e6,
        Pt=0.5e6,
        P2_0=3e6,
        p_cr=2e5,
        init_equilibrium=False,
    )
    ref, _, _ = simulate(p, inputs, H)
    got = run_fmu(p, inputs)
    err = relative_errors(got[:, :4], ref[:, :4])
    assert max(err["x"], err["P1"], err["P2"]) < 1e-6, err


def test_tighter_tolerance_is_more_accurate():
    x0, inputs = sampled("case1")
    inputs = inputs[:500]
    p = Params(x0=x0)
    ref, _, _ = simulate(p, inputs, H, rtol=1e-12, atol=np.array([1e-14, 1e-14, 1e-6, 1e-6, 1e-14, 1e-14]))
    loose = relative_errors(run_fmu(p, inputs, tolerance=1e-7)[:, :4], ref[:, :4])
    tight = relative_errors(run_fmu(p, inputs, tolerance=1e-12)[:, :4], ref[:, :4])
    assert tight["P2"] < loose["P2"] / 10, (loose, tight)
