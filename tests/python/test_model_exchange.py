"""Model exchange, the second interface of the same binaries, through fmpy (FMU2Model, simulate_fmu with
fmi_type='ModelExchange' and its CVode): each FMU against its co-simulation results, the controller's
samples bit for bit, and the closed loop of tools/ims_cosim/me.py against co-simulation and the paper's
claims."""

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model, FMU2Slave

from ims_cosim import run
from ims_cosim.me import run_cs_sampled, run_me


def _simulate(fmu, fmi_type, **kw):
    """simulate_fmu with a logger that keeps every message above OK (fmpy reports warnings through it)."""
    messages = []

    def logger(_env, _name, status, _category, message):
        if status != 0:
            messages.append((status, message.decode(errors="replace")))

    r = simulate_fmu(str(fmu), fmi_type=fmi_type, validate=True, logger=logger, debug_logging=False, **kw)
    return r, messages


@pytest.mark.parametrize("ident", ["ImsScenario", "ImsPlant", "ImsController"])
def test_both_interfaces_are_in_one_description_with_one_binary(ident, request):
    md = read_model_description(str(request.getfixturevalue(_fixture(ident))))
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == ident
    assert md.numberOfEventIndicators == 0
    assert md.modelExchange.providesDirectionalDerivative == (ident == "ImsPlant")
    assert not md.coSimulation.providesDirectionalDerivative
    n = {"ImsScenario": 0, "ImsController": 0, "ImsPlant": 6}[ident]
    assert md.numberOfContinuousStates == n
    if ident == "ImsPlant":
        states = [d.variable.derivative.name for d in md.derivatives]
        assert states == ["x", "x_dot", "P1", "P2", "s1", "s2"]
        assert [d.variable.name for d in md.derivatives] == ["x_dot", "x_ddot", "der_P1", "der_P2", "der_s1", "der_s2"]
        assert float(md.derivatives[2].variable.derivative.nominal) == 20e6


def _fixture(ident):
    return {"ImsScenario": "scenario_fmu", "ImsPlant": "plant_fmu", "ImsController": "controller_fmu"}[ident]


@pytest.mark.parametrize("ident", ["ImsScenario", "ImsPlant", "ImsController"])
def test_simulate_fmu_runs_the_default_experiment_in_both_interfaces_without_warnings(ident, request):
    fmu = request.getfixturevalue(_fixture(ident))
    de = read_model_description(str(fmu)).defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 5.0, 0.005)
    for fmi_type in ("ModelExchange", "CoSimulation"):
        r, messages = _simulate(fmu, fmi_type)
        assert messages == [], f"{ident} {fmi_type}: {messages}"
        assert float(r["time"][-1]) == pytest.approx(5.0)
        for name in r.dtype.names:
            assert np.all(np.isfinite(r[name].astype(float))), f"{ident} {fmi_type}: {name}"


def test_scenario_me_equals_cs_at_every_output_point(scenario_fmu):
    for case in (1, 2, 3):
        kw = dict(start_values={"case": case}, stop_time=7.5, output_interval=0.01)
        me, _ = _simulate(scenario_fmu, "ModelExchange", **kw)
        cs, _ = _simulate(scenario_fmu, "CoSimulation", **kw)
        # ME rows include the events (twice at an event time: before and after); compare at the grid.
        grid = np.round(cs["time"] / 0.01)
        for name in ("x_d", "x_d_dot", "F_ext"):
            last = {}
            for t, v in zip(me["time"], me[name]):
                last[round(t / 0.01)] = v  # the value after the event at a grid time
            assert np.array_equal([last[g] for g in grid], cs[name]), f"case {case}: {name}"


def test_plant_me_follows_cs_under_valve_steps(plant_fmu):
    # Valve steps in both directions and a load step: the plant's own DP5(4) at its 1e-11 tolerance in
    # co-simulation against fmpy's CVode at rtol 1e-10 in model exchange.
    t = np.array([0.0, 0.5, 0.5, 1.0, 1.0, 1.5, 1.5, 2.0])
    sig = np.zeros(len(t), dtype=[("time", float), ("u_v1", float), ("u_v2", float), ("F_ext", float)])
    sig["time"] = t
    sig["u_v1"] = [0.2, 0.2, -0.15, -0.15, 0.05, 0.05, 0.0, 0.0]
    sig["u_v2"] = [-0.2, -0.2, 0.15, 0.15, -0.05, -0.05, 0.0, 0.0]
    sig["F_ext"] = [0.0, 0.0, 0.0, 0.0, -20e3, -20e3, -20e3, -20e3]
    kw = dict(input=sig, stop_time=2.0, output_interval=0.005, output=["x", "x_dot", "P1", "P2"])
    me, _ = _simulate(plant_fmu, "ModelExchange", relative_tolerance=1e-10, **kw)
    cs, _ = _simulate(plant_fmu, "CoSimulation", **kw)
    grid = {round(t / 0.005): i for i, t in enumerate(me["time"])}  # after-event rows win
    idx = [grid[round(t / 0.005)] for t in cs["time"]]
    assert np.max(np.abs(me["x"][idx] - cs["x"])) <= 1e-6
    assert np.max(np.abs(me["x"][idx] - cs["x"])) > 0.0, "two integrators never agree to the last bit"
    assert np.max(np.abs(me["P1"][idx] - cs["P1"])) <= 1e-6 * 20e6
    assert np.ptp(cs["x"]) > 0.05, "the test moves the piston"


def _instances(fmu):
    md = read_model_description(str(fmu))
    d = extract(str(fmu))
    ident = md.coSimulation.modelIdentifier
    cs = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=ident, instanceName="cs")
    me = FMU2Model(guid=md.guid, unzipDirectory=d, modelIdentifier=ident, instanceName="me")
    return md, cs, me


def test_controller_samples_are_bit_identical_in_both_interfaces(controller_fmu):
    md, cs, me = _instances(controller_fmu)
    vars_ = {v.name: v.valueReference for v in md.modelVariables}
    inputs = [vars_[n] for n in ("x", "x_dot", "P1", "P2", "x_d")]
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    rng = np.random.default_rng(20)
    t_s = 0.005
    cs.instantiate()
    me.instantiate()
    for f in (cs, me):
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.setReal(inputs, [0.1, 0.0, 1e6, 2e6, 0.1])
        f.exitInitializationMode()
    t = 0.0
    for k in range(400):
        m = [
            0.1 + 0.3 * k / 400 + rng.normal(0, 1e-4),
            rng.normal(0, 1e-2),
            *rng.uniform(1e6, 6e6, 2),
            0.1 + 0.4 * k / 400,
        ]
        cs.setReal(inputs, m)
        cs.doStep(t, t_s)
        # Model exchange: the sample at t_k is an event; the solver's probing between events changes nothing.
        if k > 0:
            me.enterContinuousTimeMode()
            for probe in (t - 0.7 * t_s, t + 0.3 * t_s, t):
                me.setTime(probe)
                me.setReal(inputs, [float(x) for x in rng.normal(0, 1, 5)])
                me.getReal(outputs)
            me.enterEventMode()
        me.setReal(inputs, m)
        needed, _, _, _, defined, t_next = me.newDiscreteStates()
        assert not needed and defined and t_next == pytest.approx(t + t_s, abs=1e-12)
        a, b = cs.getReal(outputs), me.getReal(outputs)
        assert a == b, f"sample {k}: co-simulation {a} != model exchange {b}"
        t = (k + 1) * t_s
        me.setTime(t)
    assert cs.getInteger([vars_["samples"]]) == me.getInteger([vars_["samples"]]) == [400]
    for f in (cs, me):
        f.terminate()
        f.freeInstance()


def test_me_closed_loop_agrees_with_co_simulation_over_case_1(scenario_fmu):
    fmu_dir = scenario_fmu.parent
    me = run_me(1, mode=1, fmu_dir=fmu_dir)
    cs = run_cs_sampled(1, mode=1, fmu_dir=fmu_dir)
    assert np.array_equal(me["t"].round(9), cs["t"].round(9))
    assert np.max(np.abs(me["x"] - cs["x"])) <= 1e-6
    # The same references (the times differ in the last bits: k*T_s against accumulated steps).
    assert np.max(np.abs(me["x_d"] - cs["x_d"])) <= 1e-12 and np.array_equal(me["F_ext"], cs["F_ext"])
    # ims_cosim.run's Gauss-Seidel master does not commit the sample at t_0 (it shows its preview): the
    # loops differ by that start-up transient only, which has died out once the load arrives at 2 s.
    gs = run(1, mode=1, fmu_dir=fmu_dir)
    late = me["t"] >= 2.0
    assert np.max(np.abs(me["x"][late] - gs["x"][late])) <= 1e-6


# The paper's claims in model exchange: tests/python/test_paper_claims.py runs every one of them through
# run_me as a third master.
