"""Closed-loop co-simulation of ImsScenario -> ImsController <-> ImsPlant with fmpy's FMU2Slave.

Two master algorithms:
- "gauss-seidel": per macro step the plant steps first with the held valve commands, then the controller
  receives the fresh plant outputs and steps (so its commands for the next step use same-instant data).
- "jacobi": all FMUs step, then all values are exchanged: one step of delay on every connection.

Speed without changing a single result:
- The FMUs are extracted and instantiated once per process and FMU directory; every run starts from
  fmi2Reset (an FMU that fails to reset is loaded anew). A rebuilt FMU file is noticed and reloaded.
- The scenario's outputs depend only on time and its parameters: its trajectory is computed once per
  (parameters, step, length) by stepping it alone, then read from the table.
- Inside the loop each FMU is called through its raw C entry points with value-reference arrays built
  once, one fmi2SetReal and one fmi2GetReal per FMU and step, and the FMUs read and write the run's
  result arrays in place (no per-step Python lists).
"""

import atexit
import csv
import ctypes
import os
import pathlib
import shutil
import threading
from ctypes import CFUNCTYPE, c_double, c_int, c_size_t, c_void_p

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from ims_batch import paths

from . import ssv
from .cases import STOP

MASTERS = ("gauss-seidel", "jacobi")
ROOT = paths.project_root()
FMU_DIR = paths.default_fmu_dir()

SCEN_OUT = ["x_d", "x_d_dot", "F_ext"]
PLANT_OUT = ["x", "x_dot", "P1", "P2"]
CTRL_OUT = [
    "u_v1",
    "u_v2",
    "x_r",
    "x_r_dot",
    "x_r_ddot",
    "F_hat",
    "z1",
    "z2",
    "z3",
    "F_Ld",
    "P2_d",
    "e_p2",
    "theta_hat_1",
    "theta_hat_3",
]
COLUMNS = ["t"] + SCEN_OUT + PLANT_OUT + CTRL_OUT + ["fault"]

# Raw FMI 2.0 entry points, every pointer as an address (int): the loop passes addresses into numpy arrays.
_RW = CFUNCTYPE(c_int, c_void_p, c_void_p, c_size_t, c_void_p)  # fmi2Get/SetReal, fmi2GetInteger
_STEP = CFUNCTYPE(c_int, c_void_p, c_double, c_double, c_int)  # fmi2DoStep
_VR = ctypes.c_uint32


def _raw(dll, name, proto):
    return proto(ctypes.cast(getattr(dll, name), c_void_p).value)


def set_by_name(f, params):
    """Sets `params` ({name: value}) on `f`, an instance with `md`, `vars` and an fmpy `fmu` (co-simulation or
    model exchange), each value converted to its variable's type."""
    for name, value in params.items():
        if name not in f.vars:
            raise KeyError(f"{f.md.modelName} has no variable '{name}'")
        v = f.vars[name]
        if v.type == "Integer":
            f.fmu.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            f.fmu.setBoolean([v.valueReference], [bool(value)])
        else:
            f.fmu.setReal([v.valueReference], [float(value)])


class _Fmu:
    """One packaged FMU, extracted and instantiated once, reset between runs."""

    def __init__(self, path, name):
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()
        dll = self.fmu.dll
        self.get_real = _raw(dll, "fmi2GetReal", _RW)
        self.set_real = _raw(dll, "fmi2SetReal", _RW)
        self.get_integer = _raw(dll, "fmi2GetInteger", _RW)
        self.do_step = _raw(dll, "fmi2DoStep", _STEP)
        self.dirty = False

    @property
    def c(self):
        """The instance's fmi2Component as an address."""
        return self.fmu.component

    def vrs(self, names):
        """A C array of the value references of `names`, and its address."""
        arr = (_VR * len(names))(*[self.vars[n].valueReference for n in names])
        return arr, ctypes.addressof(arr)

    def set_params(self, params):
        set_by_name(self, params)

    def begin(self):
        """The instance as right after instantiation, ready for parameters."""
        if self.dirty:
            self.fmu.reset()
        self.dirty = True

    def close(self):
        # Runs end with fmi2Terminate; fmi2FreeInstance is allowed in any state.
        try:
            self.fmu.freeInstance()
        finally:
            shutil.rmtree(self.dir, ignore_errors=True)


class _Loop:
    """The three FMUs of one directory, for one process and thread."""

    def __init__(self, fmu_dir):
        paths = {}
        for ident in ("ImsScenario", "ImsController", "ImsPlant"):
            p = pathlib.Path(fmu_dir) / f"{ident}.fmu"
            if not p.exists():
                raise FileNotFoundError(f"{p} is missing: build the FMUs with `cargo run --release -p fmu-build`")
            paths[ident] = p
        self.stamp = _stamp(paths.values())
        self.scen = _Fmu(paths["ImsScenario"], "scenario")
        self.ctrl = _Fmu(paths["ImsController"], "controller")
        self.pl = _Fmu(paths["ImsPlant"], "plant")
        self.scenario_cache = {}
        s, p, c = self.scen, self.pl, self.ctrl
        self.s_vr = s.vrs(SCEN_OUT)
        # The plant's inputs in the order F_ext, u_v1, u_v2: one contiguous slice of the command table.
        self.p_in = p.vrs(["F_ext", "u_v1", "u_v2"])
        self.p_out = p.vrs(PLANT_OUT)
        self.c_in = c.vrs(["x", "x_dot", "P1", "P2", "x_d"])
        self.c_out = c.vrs(CTRL_OUT)
        self.c_fault = c.vrs(["fault"])

    def fmus(self):
        return (self.scen, self.ctrl, self.pl)

    def close(self):
        for f in self.fmus():
            f.close()


_POOL = {}
_POOL_LOCK = threading.Lock()


def _stamp(paths):
    return tuple((str(p), p.stat().st_mtime_ns, p.stat().st_size) for p in paths)


def _get_loop(fmu_dir):
    """The process's and thread's loaded FMUs of `fmu_dir`, reloaded when a file changed."""
    fmu_dir = pathlib.Path(fmu_dir).resolve()
    key = (os.getpid(), threading.get_ident(), str(fmu_dir))
    with _POOL_LOCK:
        loop = _POOL.get(key)
    if loop is not None:
        try:
            fresh = _stamp(pathlib.Path(p) for p, _, _ in loop.stamp) == loop.stamp
        except FileNotFoundError:
            fresh = False
        if fresh:
            return loop
        _drop(key)
    loop = _Loop(fmu_dir)
    with _POOL_LOCK:
        _POOL[key] = loop
    return loop


def _drop(key):
    with _POOL_LOCK:
        loop = _POOL.pop(key, None)
    if loop is not None:
        loop.close()


@atexit.register
def _close_all():
    for key in [k for k in list(_POOL) if k[0] == os.getpid()]:
        _drop(key)


def _check(status, what):
    if status > 1:  # fmi2Discard, fmi2Error, fmi2Fatal
        raise FMICallException(what, status)


def _h(h, k):
    """The communication step k of `h`: a number (every step) or a sequence of steps."""
    return h if isinstance(h, float) else h[k]


def _times(h, n):
    """The n + 1 communication points of the steps `h` from t = 0."""
    if isinstance(h, float):
        return h * np.arange(n + 1)
    return np.concatenate(([0.0], np.cumsum(h)))


def _scenario(loop, params, h, n):
    """(n + 1, 3) table of x_d, x_d_dot, F_ext at t_k, k = 0..n, from the scenario FMU stepped alone
    with `params` (its `case` and, for case 4, the move and the load); `h`: the step or the steps."""
    key = (tuple(sorted(params.items())), h, n)
    table = loop.scenario_cache.get(key)
    if table is not None:
        return table
    s = loop.scen
    s.begin()
    s.set_params(params)
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    table = np.zeros((n + 1, 3))
    base, stride = table.ctypes.data, table.strides[0]
    vr, n_vr = loop.s_vr[1], 3
    c = s.c
    _check(s.get_real(c, vr, n_vr, base), "fmi2GetReal")
    t = 0.0
    for k in range(n):
        hk = _h(h, k)
        _check(s.do_step(c, t, hk, 1) | s.get_real(c, vr, n_vr, base + (k + 1) * stride), "fmi2DoStep/fmi2GetReal")
        t += hk
    s.fmu.terminate()
    table.flags.writeable = False
    loop.scenario_cache[key] = table
    return table


def _signal(f, t):
    """Values of `f` at the times `t`: a callable of t, a number, or an array of len(t)."""
    if callable(f):
        return np.array([float(f(tk)) for tk in t])
    return np.broadcast_to(np.asarray(f, dtype=float), t.shape).copy()


def _reference(loop, case, scenario, x_d, F_ext, h, n):
    """The (n + 1, 3) table x_d, x_d_dot, F_ext: from the scenario FMU (case, or its parameters), with
    x_d and F_ext replaced where given (x_d_dot then by central differences of x_d)."""
    params = ssv.parameters(scenario)
    if case is not None:
        params.setdefault("case", case)
    if "case" in params:
        table = np.array(_scenario(loop, params, h, n))
    elif x_d is not None:
        table = np.zeros((n + 1, 3))
    else:
        raise ValueError("give a case, scenario parameters or x_d(t)")
    t = _times(h, n)
    if x_d is not None:
        table[:, 0] = _signal(x_d, t)
        table[:, 1] = np.gradient(table[:, 0], t) if n > 0 else 0.0
    if F_ext is not None:
        table[:, 2] = _signal(F_ext, t)
    table.flags.writeable = False
    return table


def run(
    case=None,
    mode=1,
    master="gauss-seidel",
    h=0.005,
    controller=None,
    plant=None,
    stop=None,
    csv_path=None,
    fmu_dir=FMU_DIR,
    progress=None,
    sensor=None,
    x_d=None,
    F_ext=None,
    scenario=None,
    reference=None,
    events=None,
):
    """Runs one closed loop; returns a dict of numpy arrays (one sample per communication point).
    case: the paper's 1, 2 or 3 (or 4 with `scenario` giving the move); mode: controller mode (1 = C1,
    2 = C2, 3 = C3) unless `controller` sets `mode`; master: "gauss-seidel" or "jacobi";
    controller, plant, scenario: parameters by variable name, as a dict, a path to an .ssv parameter set
    (as `fmu-build parameter-set` writes them) or a list of those (later ones win);
    x_d, F_ext: your own reference position [m] and external load [N] (positive in +x), each a callable
    of t [s], a number or an array with one value per communication point; they replace the scenario's;
    stop: end time [s] (needed unless `case` is one of the paper's);
    csv_path: where to write the run, if given;
    sensor: callable [x, x_dot, P1, P2] -> what the controller receives (e.g. ims_cosim.sensor.Sensor),
    called once per communication point starting with the initial state; None = ideal sensing;
    h: the communication step [s], or a sequence of steps (then `stop` is their sum);
    reference: callable (t, x_d) -> the x_d the controller receives (e.g. ims_cosim.reference.Reference),
    called once per communication point in order; the recorded x_d stays the scenario's.
    events: what the machine changes while running, [{"t": s, "controller": {name: value}}, ...]: controller
    parameters (tunable ones) and inputs (`enable`) set before the controller's sample at t.
    """
    if master not in MASTERS:
        raise ValueError(f"master must be one of {MASTERS}, not {master!r}")
    if case is None and scenario is None and x_d is None:
        raise ValueError("give a case, scenario parameters or x_d(t)")
    if isinstance(h, (int, float)):
        h = float(h)
        if stop is None:
            if case not in STOP:
                raise ValueError("stop is required unless case is 1, 2 or 3")
            stop = STOP[case]
        n = int(round(stop / h))
    else:
        h = tuple(float(x) for x in h)
        n = len(h)
    loop = _get_loop(fmu_dir)
    key = (os.getpid(), threading.get_ident(), str(pathlib.Path(fmu_dir).resolve()))
    try:
        table = _reference(loop, case, scenario, x_d, F_ext, h, n)
        data = _run(
            loop,
            table,
            mode,
            master,
            h,
            n,
            ssv.parameters(controller),
            ssv.parameters(plant),
            progress,
            sensor,
            sorted(events or [], key=lambda e: e["t"]),
            reference,
        )
    except BaseException:
        _drop(key)  # an FMU may be left in an error state: the next run loads fresh instances
        raise
    if csv_path is not None:
        _write_csv(csv_path, data)
    return data


def _run(loop, scen_table, mode, master, h, n, controller, plant, progress, sensor, events, reference=None):
    ctrl, pl = loop.ctrl, loop.pl
    for f in (ctrl, pl):
        f.begin()
    ctrl.set_params({"mode": mode, **(controller or {})})
    pl.set_params(plant or {})
    for f in (ctrl, pl):
        f.fmu.setupExperiment(startTime=0.0)
        f.fmu.enterInitializationMode()

    # The run's tables, written in place by the FMUs:
    #   Y[k] = x, x_dot, P1, P2 (plant outputs at t_k), x_d(t_k): the controller's inputs at t_k;
    #   U[k] = F_ext(t_k), then the controller's outputs at t_k: the plant's inputs at t_k are U[k, :3].
    Y = np.zeros((n + 1, 5))
    U = np.zeros((n + 1, 1 + len(CTRL_OUT)))
    fault = np.zeros(n + 1, dtype=np.int32)
    Y[:, 4] = scen_table[:, 0]
    if reference is not None:
        Y[:, 4] = [reference(tk, xk) for tk, xk in zip(_times(h, n), scen_table[:, 0])]
    U[:, 0] = scen_table[:, 2]
    y0, ys = Y.ctypes.data, Y.strides[0]
    u0, us = U.ctypes.data, U.strides[0]
    f0 = fault.ctypes.data
    p_c, c_c = pl.c, ctrl.c
    p_set, p_get, p_step = pl.set_real, pl.get_real, pl.do_step
    c_set, c_get, c_geti, c_step = ctrl.set_real, ctrl.get_real, ctrl.get_integer, ctrl.do_step
    p_in, p_out = loop.p_in[1], loop.p_out[1]
    c_in, c_out, c_fault = loop.c_in[1], loop.c_out[1], loop.c_fault[1]
    n_out = len(CTRL_OUT)
    if sensor is not None:
        M = np.zeros((n + 1, 5))  # what the controller receives: measured x, x_dot, P1, P2, and x_d
        M[:, 4] = Y[:, 4]
        m0 = M.ctypes.data

    # Initialization: the plant starts at equilibrium with the initial load (zero commands); the
    # controller's first sample sees the initial plant state (through the sensor, if any).
    init_in = (c_double * 3)(scen_table[0, 2], 0.0, 0.0)
    _check(p_set(p_c, p_in, 3, ctypes.addressof(init_in)), "fmi2SetReal")
    _check(p_get(p_c, p_out, 4, y0), "fmi2GetReal")
    if sensor is not None:
        M[0, :4] = sensor(Y[0, :4].tolist())
        c_src = m0
    else:
        c_src = y0
    _check(c_set(c_c, c_in, 5, c_src), "fmi2SetReal")
    for f in loop.fmus()[1:]:
        f.fmu.exitInitializationMode()
    _check(
        c_get(c_c, c_out, n_out, u0 + 8) | p_get(p_c, p_out, 4, y0) | c_geti(c_c, c_fault, 1, f0),
        "fmi2GetReal/fmi2GetInteger",
    )

    t = 0.0
    times = [0.0] * (n + 1)
    jacobi = master == "jacobi"
    pending = list(events)
    for k in range(n):
        h_k = _h(h, k)
        yk, uk = y0 + k * ys, u0 + k * us
        # The events due at the instant whose inputs are set now (t under Jacobi, t + h otherwise).
        at = t if jacobi else t + h_k
        while pending and pending[0]["t"] <= at + 1e-9 * h_k:
            ctrl.set_params(pending.pop(0)["controller"])
        if jacobi:
            if sensor is not None:
                if k > 0:  # t_0's reading was taken at initialization
                    M[k, :4] = sensor(Y[k, :4].tolist())
                ck = m0 + k * ys
            else:
                ck = yk
            st = (
                p_set(p_c, p_in, 3, uk)
                | c_set(c_c, c_in, 5, ck)
                | p_step(p_c, t, h_k, 1)
                | c_step(c_c, t, h_k, 1)
                # exchange at t_{k+1}
                | p_get(p_c, p_out, 4, yk + ys)
                | c_get(c_c, c_out, n_out, uk + us + 8)
                | c_geti(c_c, c_fault, 1, f0 + 4 * (k + 1))
            )
        else:
            st = p_set(p_c, p_in, 3, uk) | p_step(p_c, t, h_k, 1) | p_get(p_c, p_out, 4, yk + ys)
            if sensor is not None:
                M[k + 1, :4] = sensor(Y[k + 1, :4].tolist())
                ck = m0 + (k + 1) * ys
            else:
                ck = yk + ys
            st |= (
                c_set(c_c, c_in, 5, ck)
                | c_step(c_c, t, h_k, 1)
                | c_get(c_c, c_out, n_out, uk + us + 8)
                | c_geti(c_c, c_fault, 1, f0 + 4 * (k + 1))
            )
        if st > 1:
            raise FMICallException(f"an FMI call of step {k} (t = {t!r})", st)
        t += h_k
        times[k + 1] = t
        if progress is not None and k % 200 == 0:
            progress(k / n)
    for f in loop.fmus()[1:]:
        f.fmu.terminate()

    rows = np.empty((n + 1, len(COLUMNS)))
    rows[:, 0] = times
    rows[:, 1:4] = scen_table
    rows[:, 4:8] = Y[:, :4]
    rows[:, 8 : 8 + n_out] = U[:, 1:]
    rows[:, -1] = fault
    return {name: rows[:, i] for i, name in enumerate(COLUMNS)}


def _write_csv(csv_path, data):
    csv_path = pathlib.Path(csv_path)
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    rows = np.column_stack([data[c] for c in COLUMNS])
    with open(csv_path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow([repr(float(v)) for v in r])
