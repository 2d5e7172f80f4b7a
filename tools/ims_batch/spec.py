"""Campaign specs (TOML): parsing, checking against the packaged FMUs, and sampling every run up front.

A spec has an [experiment] table, optional [plant], [controller] and [sensor] tables, and a `metrics`
list (docs/campaigns.md). An entry of [plant], [controller] or [sensor] is a fixed value,
`{ uniform = [low, high] }`, `{ normal = [mean, std] }` or `{ values = [...] }`. The `values` entries
span a grid (every combination); `experiment.runs` random draws are made at each grid point, so a spec
has runs x (grid size) runs. Run i is grid point i // runs, draw i % runs.

Everything random is drawn here, before any run starts, from generators seeded by (seed, run index): the
same spec and seed give the same runs whatever the number of workers or the order in which they finish.
"""

import itertools
import math
import pathlib
import tomllib
from dataclasses import dataclass, field

import numpy as np

from ims_cosim.cases import STOP

from . import metrics as MET

MASTERS = ("gauss-seidel", "jacobi")
EXPERIMENT_KEYS = {"case", "master", "step", "stop", "runs", "seed", "window", "metrics"}
TABLES = ("plant", "controller", "sensor")
SENSOR_KEYS = {
    "x_quant": "Real",
    "x_noise": "Real",
    "p_noise": "Real",
    "v_noise": "Real",
    "delay": "Integer",
    "velocity": "String",
}
VELOCITY = ("measured", "difference", "unused")
DEFAULT_METRICS = ["rms_e_mm", "max_abs_e_mm", "P_max_MPa", "P_min_MPa", "fault_samples", "F_hat_final_N"]
MAX_RUNS = 10_000_000
# The plant's integrator tolerance in campaigns unless a spec sets plant.tolerance: 2.4x faster than the FMU's
# default 1e-11 on Case 1, deviating from a 1e-13 reference by 6e-10 m in x and 3 Pa in the pressures
# (docs/campaigns.md, "Plant tolerance": three orders below a 1 um position sensor's resolution).
CAMPAIGN_TOLERANCE = 1e-8


class SpecError(ValueError):
    """A spec the campaign refuses; the message names the key."""


@dataclass
class Entry:
    """One [plant]/[controller]/[sensor] entry."""

    table: str
    name: str
    kind: str  # "fixed", "uniform", "normal", "values"
    arg: object  # the value, [low, high], [mean, std] or the list of values
    vtype: str  # "Real", "Integer", "Boolean", "String"

    @property
    def column(self):
        return f"{self.table}.{self.name}"


@dataclass
class Spec:
    case: int
    master: str
    step: float
    stop: float
    runs: int  # random draws per grid point
    seed: int
    window: tuple
    metrics: list
    entries: list = field(default_factory=list)
    text: str = ""

    @property
    def grid(self):
        return [e for e in self.entries if e.kind == "values"]

    @property
    def total_runs(self):
        return self.runs * math.prod(len(e.arg) for e in self.grid)


def _err(key, msg):
    raise SpecError(f"{key}: {msg}")


def _number(key, v, integer=False):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        _err(key, f"must be a number, not {v!r}")
    if not math.isfinite(v):
        _err(key, f"must be finite, not {v!r}")
    if integer and v != int(v):
        _err(key, f"must be a whole number, not {v!r}")
    return int(v) if integer else float(v)


def _value(key, v, vtype):
    """A fixed or grid value checked against the variable's type."""
    if vtype == "Boolean":
        if isinstance(v, bool):
            return v
        if v in (0, 1) and not isinstance(v, float):
            return bool(v)
        _err(key, f"must be true or false, not {v!r}")
    if vtype == "String":
        if not isinstance(v, str):
            _err(key, f"must be a string, not {v!r}")
        return v
    return _number(key, v, integer=(vtype == "Integer"))


def _entry(table, name, raw, vtype):
    key = f"{table}.{name}"
    if isinstance(raw, dict):
        if len(raw) != 1:
            _err(
                key,
                f"a distribution is one of {{ uniform = [low, high] }}, {{ normal = [mean, std] }}, "
                f"{{ values = [...] }}, not {raw!r}",
            )
        ((kind, arg),) = raw.items()
        if kind in ("uniform", "normal"):
            if vtype != "Real":
                _err(key, f"{kind} needs a Real variable; this one is {vtype}: use a fixed value or values = [...]")
            if not isinstance(arg, list) or len(arg) != 2:
                _err(f"{key}.{kind}", f"must be a list of two numbers, not {arg!r}")
            a, b = (_number(f"{key}.{kind}", x) for x in arg)
            if kind == "uniform" and not a <= b:
                _err(f"{key}.uniform", f"needs low <= high, not [{a!r}, {b!r}]")
            if kind == "normal" and not b >= 0.0:
                _err(f"{key}.normal", f"needs std >= 0, not {b!r}")
            return Entry(table, name, kind, [a, b], vtype)
        if kind == "values":
            if not isinstance(arg, list) or not arg:
                _err(f"{key}.values", f"must be a non-empty list, not {arg!r}")
            return Entry(table, name, "values", [_value(f"{key}.values", v, vtype) for v in arg], vtype)
        _err(key, f"unknown distribution '{kind}' (uniform, normal or values)")
    if isinstance(raw, list):
        _err(key, "a list is not a value: write values = [...] for a grid")
    return Entry(table, name, "fixed", _value(key, raw, vtype), vtype)


def _fmu_parameters(fmu_dir):
    """{table: {name: FMI type}} of the parameters of the packaged plant and controller."""
    from fmpy import read_model_description

    out = {}
    for table, ident in (("plant", "ImsPlant"), ("controller", "ImsController")):
        path = pathlib.Path(fmu_dir) / f"{ident}.fmu"
        if not path.exists():
            raise FileNotFoundError(f"{path} is missing: build the FMUs with `cargo run --release -p fmu-build`")
        md = read_model_description(str(path))
        out[table] = {v.name: v.type for v in md.modelVariables if v.causality == "parameter"}
    return out


def parse(text, fmu_dir, source="spec"):
    """The Spec of TOML `text`, checked against the FMUs in `fmu_dir`; SpecError names the offending key."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SpecError(f"{source}: not valid TOML: {e}") from None
    params = _fmu_parameters(fmu_dir)
    top_metrics = doc.pop("metrics", None)
    for key in doc:
        if key not in ("experiment",) + TABLES:
            _err(key, f"unknown table or key (known: experiment, {', '.join(TABLES)}, metrics)")
    exp = doc.get("experiment")
    if not isinstance(exp, dict):
        _err("experiment", "the [experiment] table is required")
    for key in exp:
        if key not in EXPERIMENT_KEYS:
            _err(f"experiment.{key}", f"unknown key (known: {', '.join(sorted(EXPERIMENT_KEYS))})")
    for key in ("case", "master"):
        if key not in exp:
            _err(f"experiment.{key}", "is required")
    case = _number("experiment.case", exp["case"], integer=True)
    if case not in (1, 2, 3):
        _err("experiment.case", f"must be 1, 2 or 3, not {case}")
    master = exp["master"]
    if master not in MASTERS:
        _err("experiment.master", f"must be one of {MASTERS}, not {master!r}")
    step = _number("experiment.step", exp.get("step", 0.005))
    if step <= 0:
        _err("experiment.step", f"must be > 0, not {step!r}")
    stop = _number("experiment.stop", exp.get("stop", STOP[case]))
    if stop < step:
        _err("experiment.stop", f"must be >= the step ({step}), not {stop!r}")
    runs = _number("experiment.runs", exp.get("runs", 1), integer=True)
    if runs < 1:
        _err("experiment.runs", f"must be >= 1, not {runs}")
    seed = _number("experiment.seed", exp.get("seed", 0), integer=True)
    if seed < 0:
        _err("experiment.seed", f"must be >= 0, not {seed}")
    window = exp.get("window", [0.0, stop])
    if not isinstance(window, list) or len(window) != 2:
        _err("experiment.window", f"must be [t0, t1], not {window!r}")
    window = tuple(_number("experiment.window", w) for w in window)
    if not 0.0 <= window[0] < window[1] <= stop + 1e-9:
        _err("experiment.window", f"needs 0 <= t0 < t1 <= stop ({stop}), not {list(window)}")
    if "metrics" in exp and top_metrics is not None:
        _err("metrics", "given both at the top and in [experiment]: keep one")
    metrics = exp.get("metrics", top_metrics)
    metrics = list(DEFAULT_METRICS) if metrics is None else metrics
    if not isinstance(metrics, list) or not metrics:
        _err("metrics", f"must be a non-empty list of metric names, not {metrics!r}")
    for m in metrics:
        if m not in MET.METRICS:
            _err("metrics", f"unknown metric {m!r} (known: {', '.join(MET.METRICS)})")
    if len(set(metrics)) != len(metrics):
        _err("metrics", "lists a metric twice")

    entries = []
    for table in TABLES:
        t = doc.get(table, {})
        if not isinstance(t, dict):
            _err(table, "must be a table")
        known = SENSOR_KEYS if table == "sensor" else params[table]
        for name, raw in t.items():
            if name not in known:
                what = (
                    ("sensor settings: " + ", ".join(SENSOR_KEYS))
                    if table == "sensor"
                    else f"{'ImsPlant' if table == 'plant' else 'ImsController'}.fmu has no parameter '{name}'"
                )
                _err(f"{table}.{name}", f"unknown ({what})")
            if table == "controller" and name == "mode" and isinstance(raw, (int, float)) and raw != int(raw):
                _err("controller.mode", f"must be a whole number, not {raw!r}")
            e = _entry(table, name, raw, known[name])
            entries.append(e)
            _check_sensor(e)
    if "tolerance" in params["plant"] and not any(e.column == "plant.tolerance" for e in entries):
        entries.append(Entry("plant", "tolerance", "fixed", CAMPAIGN_TOLERANCE, "Real"))
    spec = Spec(case, master, step, stop, runs, seed, window, metrics, entries, text)
    if spec.total_runs > MAX_RUNS:
        _err("experiment.runs", f"the spec has {spec.total_runs} runs, more than {MAX_RUNS}")
    _check_velocity(spec, params)
    return spec


def _check_sensor(e):
    if e.table != "sensor":
        return
    vals = e.arg if e.kind == "values" else [e.arg] if e.kind == "fixed" else []
    for v in vals:
        if e.name == "velocity" and v not in VELOCITY:
            _err("sensor.velocity", f"must be one of {VELOCITY}, not {v!r}")
        if e.name != "velocity" and v < 0:
            _err(f"sensor.{e.name}", f"must be >= 0, not {v!r}")


def _check_velocity(spec, params):
    """velocity = "unused" feeds x_dot = 0: the controller must estimate velocity itself."""
    vel = next((e for e in spec.entries if e.column == "sensor.velocity"), None)
    if vel is None or "unused" not in (vel.arg if vel.kind == "values" else [vel.arg]):
        return
    if "velocity_source" not in params["controller"]:
        _err(
            "sensor.velocity",
            "'unused' needs the controller parameter velocity_source, which this ImsController.fmu does not have",
        )
    vs = next((e for e in spec.entries if e.column == "controller.velocity_source"), None)
    if vs is not None and not (vs.kind == "fixed" and vs.arg == 2):
        _err("controller.velocity_source", "must be 2 (estimated) when sensor.velocity = 'unused'")


def load(path, fmu_dir):
    path = pathlib.Path(path)
    return parse(path.read_text(), fmu_dir, source=str(path))


def run_seeds(seed, index):
    """(parameter generator, sensor seed) of run `index`: independent streams from (seed, index)."""
    ss = np.random.SeedSequence([seed, index])
    params_ss, sensor_ss = ss.spawn(2)
    return np.random.Generator(np.random.PCG64(params_ss)), int(sensor_ss.generate_state(1, np.uint64)[0] >> 1)


RECORD_ALWAYS = ["t"]


def expand(spec):
    """Every run of the spec: a list of (sampled values {column: value}, run config for the runners)."""
    grid = spec.grid
    points = list(itertools.product(*[e.arg for e in grid])) or [()]
    record = sorted(set(RECORD_ALWAYS).union(*[MET.METRICS[m].signals for m in spec.metrics]))
    out = []
    for i in range(spec.total_runs):
        point = points[i // spec.runs]
        rng, sensor_seed = run_seeds(spec.seed, i)
        values = {}
        for e in spec.entries:  # in spec order: one spec, one sequence of draws
            if e.kind == "fixed":
                v = e.arg
            elif e.kind == "values":
                v = point[next(j for j, g in enumerate(grid) if g is e)]
            elif e.kind == "uniform":
                v = float(rng.uniform(*e.arg))
            else:
                v = float(rng.normal(*e.arg))
            values[e.column] = v
        out.append((values, config(spec, values, sensor_seed, record)))
    return out


def config(spec, values, sensor_seed, record):
    """The runners' run config of one run's sampled values."""
    tables = {t: {} for t in TABLES}
    for col, v in values.items():
        table, name = col.split(".", 1)
        tables[table][name] = v
    controller = {"mode": 1, **tables["controller"]}
    sensor = tables["sensor"] or None
    if sensor is not None and sensor.get("velocity") == "unused":
        controller.setdefault("velocity_source", 2)
    return {
        "case": spec.case,
        "master": spec.master,
        "step": spec.step,
        "stop": spec.stop,
        "plant": tables["plant"],
        "controller": controller,
        "sensor": sensor,
        "seed": sensor_seed,
        "record": record,
    }
