"""Closed loop ImsScenario -> ImsController <-> ImsPlant in FMI 2.0 model exchange, with fmpy's FMU2Model.

The master an equation-based tool (a Modelica or Simulink system model) is: one solver integrates the
plant's continuous states, here fmpy's CVode (BDF, its default in `simulate_fmu`), with the scenario's
load F_ext(t) fed to the plant at every right-hand-side evaluation (tight coupling). The time events of the
three FMUs (the controller's samples at k*T_s, the scenario's breakpoints) stop the solver; at each event
every FMU goes through event mode: the scenario's new segment, then the plant's outputs at the event into
the controller, whose fmi2NewDiscreteStates runs the sample, then its commands into the plant, and the
solver is restarted.

The result has the columns of `ims_cosim.run` at the sample instants t_k = k*T_s (the plant's state at
t_k and the commands applied from t_k), so the paper's claims are checked through it unchanged.
"""

import pathlib
import shutil

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model
from fmpy.sundials import CVodeSolver

from . import ssv
from .cases import STOP
from .cosim import COLUMNS, CTRL_OUT, FMU_DIR, PLANT_OUT, SCEN_OUT, set_by_name

#: The solver's relative tolerance; absolute ones are rtol times the plant's nominal values.
RTOL = 1e-10


class _Model:
    """One packaged FMU instantiated for model exchange."""

    def __init__(self, path, name):
        self.md = read_model_description(str(path))
        if self.md.modelExchange is None:
            raise ValueError(f"{path} has no <ModelExchange>")
        self.dir = extract(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Model(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.modelExchange.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()
        self.nx = self.md.numberOfContinuousStates

    def vr(self, names):
        return [self.vars[n].valueReference for n in names]

    def set_params(self, params):
        set_by_name(self, params)

    def event_iteration(self):
        """fmi2NewDiscreteStates until converged; the next time event (inf if none)."""
        while True:
            needed, terminate, _, _, defined, t_next = self.fmu.newDiscreteStates()
            if terminate:
                raise RuntimeError(f"{self.md.modelName} asked to terminate")
            if not needed:
                return t_next if defined else float("inf")

    def close(self):
        try:
            self.fmu.terminate()
        except Exception:  # noqa: BLE001 - an instance in the error state cannot terminate
            pass
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


class _NoInputs:
    """fmpy's CVodeSolver applies an importer's input signals at root checks: here there are none."""

    def apply(self, *_args, **_kwargs):
        pass


def run_me(case=1, mode=1, controller=None, plant=None, scenario=None, stop=None, fmu_dir=FMU_DIR, rtol=RTOL):
    """One closed loop in model exchange; returns a dict of numpy arrays with the columns of
    `ims_cosim.run`, one row per controller sample. `controller`, `plant`, `scenario`: parameters by
    name (a dict or .ssv paths); `rtol`: CVode's relative tolerance."""
    if stop is None:
        stop = STOP[case]
    fmu_dir = pathlib.Path(fmu_dir)
    scen = _Model(fmu_dir / "ImsScenario.fmu", "scenario")
    ctrl = _Model(fmu_dir / "ImsController.fmu", "controller")
    pl = _Model(fmu_dir / "ImsPlant.fmu", "plant")
    try:
        return _run(scen, ctrl, pl, case, mode, controller, plant, scenario, stop, rtol)
    finally:
        for m in (scen, ctrl, pl):
            m.close()


def _run(scen, ctrl, pl, case, mode, controller, plant, scenario, stop, rtol):
    s, c, p = scen.fmu, ctrl.fmu, pl.fmu
    s_out, p_out = scen.vr(SCEN_OUT), pl.vr(PLANT_OUT)
    c_in, c_out, c_fault = ctrl.vr(["x", "x_dot", "P1", "P2", "x_d"]), ctrl.vr(CTRL_OUT), ctrl.vr(["fault"])
    vr_f_s, vr_f_p, vr_u = scen.vr(["F_ext"]), pl.vr(["F_ext"]), pl.vr(["u_v1", "u_v2"])
    vr_u_c = ctrl.vr(["u_v1", "u_v2"])
    t_s = float(ctrl.vars["T_s"].start)

    for m in (scen, ctrl, pl):
        m.fmu.setupExperiment(startTime=0.0)
    s_params = {**ssv.parameters(scenario)}
    s_params.setdefault("case", case)
    scen.set_params(s_params)
    ctrl.set_params({"mode": mode, **ssv.parameters(controller)})
    c_params = ssv.parameters(controller)
    if "T_s" in c_params:
        t_s = float(c_params["T_s"])
    pl.set_params(ssv.parameters(plant))
    for m in (s, c, p):
        m.enterInitializationMode()
    # The plant starts at rest with the initial load; the controller's first sample sees that state.
    p.setReal(vr_f_p, s.getReal(vr_f_s))
    c.setReal(c_in, p.getReal(p_out) + s.getReal(scen.vr(["x_d"])))
    for m in (s, p, c):
        m.exitInitializationMode()

    def exchange_at_event():
        """Event mode at the current time: scenario, plant outputs into the controller, its sample, its
        commands into the plant. Returns the next time events of the scenario and the controller."""
        t_scen = scen.event_iteration()
        p.setReal(vr_f_p, s.getReal(vr_f_s))
        pl.event_iteration()
        c.setReal(c_in, p.getReal(p_out) + s.getReal(scen.vr(["x_d"])))
        t_ctrl = ctrl.event_iteration()
        p.setReal(vr_u, c.getReal(vr_u_c))
        return t_scen, t_ctrl

    t_scen, t_ctrl = exchange_at_event()
    for m in (s, c, p):
        m.enterContinuousTimeMode()

    def set_time(t):
        s.setTime(t)
        p.setTime(t)
        # Tight coupling: the load of this instant (the scenario holds its segment between events).
        p.setReal(vr_f_p, s.getReal(vr_f_s))

    solver = CVodeSolver(
        nx=pl.nx,
        nz=0,
        get_x=p.getContinuousStates,
        set_x=p.setContinuousStates,
        get_dx=p.getDerivatives,
        get_z=lambda z, n: None,
        get_nominals=p.getNominalsOfContinuousStates,
        set_time=set_time,
        input=_NoInputs(),
        startTime=0.0,
        maxStep=t_s,
        relativeTolerance=rtol,
        maxNumSteps=100_000,
    )

    n = int(round(stop / t_s))
    rows = np.zeros((n + 1, len(COLUMNS)))

    def record(k, t):
        rows[k, 0] = t
        rows[k, 1:4] = s.getReal(s_out)
        rows[k, 4:8] = p.getReal(p_out)
        rows[k, 8 : 8 + len(CTRL_OUT)] = c.getReal(c_out)
        rows[k, -1] = c.getInteger(c_fault)[0]

    record(0, 0.0)
    t = 0.0
    k = 0
    while k < n:
        t_next = min(t_scen, t_ctrl)
        _, _, t_ret = solver.step(t, t_next)
        t = t_next
        for m in (s, c, p):
            m.setTime(t)
        set_time(t)
        for m in (s, c, p):
            m.enterEventMode()
        t_scen, t_ctrl = exchange_at_event()
        for m in (s, c, p):
            m.enterContinuousTimeMode()
        solver.reset(t)
        # A controller sample happened when its next event moved on past this time.
        if abs(t - (k + 1) * t_s) <= 1e-9 * max(1.0, t):
            k += 1
            record(k, t)
    del solver
    return {name: rows[:, i] for i, name in enumerate(COLUMNS)}


def run_cs_sampled(case=1, mode=1, controller=None, plant=None, scenario=None, stop=None, fmu_dir=FMU_DIR):
    """The co-simulation closed loop whose controller samples as in model exchange: at every communication
    point t_k, t_0 included, it receives the plant's outputs at t_k and steps first, then the plant steps
    with its new commands (zero delay). `ims_cosim.run`'s Gauss-Seidel master steps the plant first and
    gives the controller's first step the outputs at t_1: the same loop except that the sample at t_0 is
    shown (its preview at initialization) but not committed. The reference for model exchange's results."""
    from fmpy.fmi2 import FMU2Slave

    if stop is None:
        stop = STOP[case]
    fmu_dir = pathlib.Path(fmu_dir)
    slaves = {}
    try:
        for ident in ("ImsScenario", "ImsController", "ImsPlant"):
            path = fmu_dir / f"{ident}.fmu"
            md = read_model_description(str(path))
            d = extract(str(path))
            f = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier)
            f.instantiate()
            slaves[ident] = (f, md, d, {v.name: v.valueReference for v in md.modelVariables})
        (s, _, _, sv), (c, cmd, _, cv), (p, _, _, pv) = (
            slaves["ImsScenario"],
            slaves["ImsController"],
            slaves["ImsPlant"],
        )
        vr = lambda m, names: [m[n] for n in names]  # noqa: E731
        c_params = {"mode": mode, **ssv.parameters(controller)}
        t_s = float(c_params.get("T_s", next(v.start for v in cmd.modelVariables if v.name == "T_s")))
        s_params = {**ssv.parameters(scenario)}
        s_params.setdefault("case", case)
        for f, vars_, params in ((s, sv, s_params), (c, cv, c_params), (p, pv, ssv.parameters(plant))):
            f.setupExperiment(startTime=0.0)
            f.enterInitializationMode()
            for name, value in params.items():
                if isinstance(value, bool):
                    f.setBoolean([vars_[name]], [value])
                elif isinstance(value, int):
                    f.setInteger([vars_[name]], [value])
                else:
                    f.setReal([vars_[name]], [float(value)])
        p.setReal([pv["F_ext"]], s.getReal([sv["F_ext"]]))
        for f in (s, p, c):
            f.exitInitializationMode()
        n = int(round(stop / t_s))
        rows = np.zeros((n + 1, len(COLUMNS)))
        c_in, c_out = vr(cv, ["x", "x_dot", "P1", "P2", "x_d"]), vr(cv, CTRL_OUT)
        p_out, s_out = vr(pv, PLANT_OUT), vr(sv, SCEN_OUT)
        for k in range(n + 1):
            t = k * t_s
            ref = s.getReal(s_out)
            y = p.getReal(p_out)
            c.setReal(c_in, y + [ref[0]])
            rows[k, 0], rows[k, 1:4], rows[k, 4:8] = t, ref, y
            rows[k, 8 : 8 + len(CTRL_OUT)] = c.getReal(c_out)
            rows[k, -1] = c.getInteger([cv["fault"]])[0]
            if k == n:
                break
            u = c.getReal(vr(cv, ["u_v1", "u_v2"]))
            p.setReal(vr(pv, ["F_ext", "u_v1", "u_v2"]), [ref[2]] + u)
            c.doStep(t, t_s)
            p.doStep(t, t_s)
            s.doStep(t, t_s)
        return {name: rows[:, i] for i, name in enumerate(COLUMNS)}
    finally:
        for f, _, d, _ in slaves.values():
            f.terminate()
            f.freeInstance()
            shutil.rmtree(d, ignore_errors=True)
