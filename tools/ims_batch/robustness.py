"""Robustness campaign of ImsController through the packaged FMUs: realistic sensing, valve dynamics, plant
mismatch (Monte Carlo) and stability margins, C1, C2 and the mode-4 baseline side by side; exit 1 if a target
fails.

Usage: ims-robustness [--quick] [--workers N | --scheduler ADDRESS] [--runner native|fmpy]
                      [--out results/robustness] [--docs]   (from a checkout: .venv/bin/python tools/robustness.py ...)

The campaign is a list of run configurations (`campaign()`) built from the sets of tools/ims_cosim/robustness.toml
(which the physics harness of the controller's tests reads too). They run on the campaign engine
(ims_batch.campaign.distribute): a local Dask cluster of --workers processes, or any Dask cluster with
--scheduler, each worker with its runner: by default the native runner (tools/ims-runner, the FMUs loaded once
per worker and reset between runs, the sensor model of physics/ims-sensor), with `--runner fmpy` the paper's
harness ims_cosim.run with the Python sensor twin ims_cosim.sensor. Both give the same results to rounding where
the sensors add no noise (their noise streams differ; tests/python/test_robustness_runner.py compares them).
Each run's metrics are computed on its worker (`record`). Metrics and targets: tools/ims_cosim/robust_metrics.py;
the sets and the sensor model: docs/robustness.md. Writes
  <out>/runs.csv            one row per run: its configuration, status and metrics (also as runs.parquet,
                            the table format of tools/campaign.py),
  <out>/mc_plants.csv       the Monte Carlo plants: drawn parameters and each controller's metrics,
  <out>/signals/*.csv       recorded signals of the nominal, sensing, valve and margin runs and the worst plants,
  <out>/figures/*.png       Monte Carlo histograms, time plots of each sensing case and of the worst plants,
  <out>/table.md, table.txt the table of targets,
  <out>/fmu_messages.log    what the FMUs logged (e.g. the controller's fault warnings), per run,
and with --docs compact copies of the figures in docs/figures/robustness/ and the table in docs/robustness.md.
"""

import argparse
import csv
import functools
import math
import os
import pathlib
import sys
import time

import numpy as np

from ims_cosim import robust_metrics as RM
from ims_cosim.cases import STOP
from ims_cosim.cosim import FMU_DIR, ROOT
from ims_cosim.robust_sets import SETS
from ims_cosim.sensor import SensorSpec

from . import backends, paths

# The sets: tools/ims_cosim/robustness.toml (ims_cosim.robust_sets), which the physics harness reads too.
H = SETS["step"]
MASTERS = tuple(SETS["masters"])
MODES = tuple(SETS["modes"])

# The controller's assumed plant (its defaults): the Monte Carlo plants are drawn around these values.
ASSUMED = dict(SETS["assumed"])
MC_FACTORS = tuple((f["name"], *f["range"]) for f in SETS["mc"]["factors"])
MC_TAU_MAX = SETS["mc"]["tau_spool_max"]
MC_PLANTS, MC_PLANTS_QUICK = SETS["mc"]["plants"], SETS["mc"]["plants_quick"]
MC_CASES = tuple(SETS["mc"]["cases"])
SENSING = SETS["sensing"]
SENSING_CASES = SETS["sensing_cases"]
REFERENCES = SETS["references"]
STEPS = SETS["master_steps"]
VALVE_TAUS = tuple(SETS["valve"]["tau_spool"])
VALVE_CASES = tuple(SETS["valve"]["cases"])
# Each margin: (plant values, cases); `scale` multiplies the assumed value.
MARGINS = {
    name: (
        {**m.get("plant", {}), **{k: ASSUMED[k] * f for k, f in m.get("scale", {}).items()}},
        tuple(m["cases"]),
    )
    for name, m in SETS["margins"].items()
}
QUADRANTS = SETS["quadrants"]
REALISM = SETS["realism"]
INTERFACE = SETS["interface"]


def config(
    set_,
    group,
    case,
    mode,
    master,
    plant=None,
    controller=None,
    sensor=None,
    seed=0,
    keep=True,
    plant_index=None,
    scenario=None,
    events=None,
    step=H,
    step_range=None,
    reference=None,
):
    return {
        "set": set_,
        "group": group,
        "case": case,
        "mode": mode,
        "master": master,
        "step": step,
        "stop": STOP[case],
        "scenario": dict(scenario or {}),
        "events": list(events or []),
        "plant": dict(plant or {}),
        "controller": dict(controller or {}),
        "sensor": dict(sensor or {}),
        "seed": seed,
        "keep": keep,
        "plant_index": plant_index,
        "step_range": dict(step_range) if step_range else None,
        "reference": dict(reference or {}),
    }


def mc_plants(n, seed):
    """The first n of the seeded Monte Carlo plants (always drawn as 100, so a subset is a prefix)."""
    rng = np.random.Generator(np.random.PCG64(seed))
    u = rng.uniform(size=(max(n, MC_PLANTS), len(MC_FACTORS) + 1))
    plants = []
    for row in u[:n]:
        p = {name: float(ASSUMED[name] * (lo + (hi - lo) * r)) for (name, lo, hi), r in zip(MC_FACTORS, row)}
        p["tau_spool"] = float(MC_TAU_MAX * row[-1])
        plants.append(p)
    return plants


def campaign(quick=False, seed=1, n_plants=None):
    """Every run configuration of the campaign (the quick subset: the same sets, 20 Monte Carlo plants)."""
    n_plants = n_plants or (MC_PLANTS_QUICK if quick else MC_PLANTS)
    out = []
    for master in MASTERS:
        for mode in MODES:
            out.append(config("nominal", "ideal", 1, mode, master))
    # The sensing cases: the sensor's extra delay is a known property of the loop, so the controller is told
    # it (meas_delay), as an integrator commissioning the machine would set it; reported only, set "sens_d0":
    # the same with the delay not told (meas_delay = 0).
    for set_, told in (("sensing", True), ("sens_d0", False)):
        for case in SENSING_CASES:
            for i, (name, s) in enumerate(SENSING.items(), start=1):
                controller = {**s["controller"], "meas_delay": s["sensor"]["delay"]} if told else s["controller"]
                for master in MASTERS:
                    for mode in MODES:
                        out.append(
                            config(
                                set_,
                                name,
                                case,
                                mode,
                                master,
                                controller=controller,
                                sensor=s["sensor"],
                                seed=seed * 100 + i,
                            )
                        )
    for tau in VALVE_TAUS:
        for case in VALVE_CASES:
            for master in MASTERS:
                for mode in MODES:
                    out.append(config("valve", f"tau{tau * 1e3:g}ms", case, mode, master, plant={"tau_spool": tau}))
    for k, plant in enumerate(mc_plants(n_plants, seed)):
        for case in MC_CASES:
            for mode in MODES:
                out.append(
                    config("mc", f"plant{k}", case, mode, "gauss-seidel", plant=plant, keep=False, plant_index=k)
                )
    for group, (plant, cases) in MARGINS.items():
        for case in cases:
            for master in MASTERS:
                for mode in MODES:
                    out.append(config("margins", group, case, mode, master, plant=plant))
    out += quadrant_configs()
    for group, i in INTERFACE.items():
        # Switching the mode is C1's own test; the other events run under every controller.
        modes = (1,) if any("mode" in e["controller"] for e in i["events"]) else MODES
        for master in MASTERS:
            for mode in modes:
                out.append(config("interface", group, 1, mode, master, events=i["events"]))
    for group, r in REALISM.items():
        for case in (1, 3):
            for master in MASTERS:
                for mode in MODES:
                    out.append(
                        config("realism", group, case, mode, master, plant=r["plant"], controller=r.get("controller"))
                    )
    # Real references (held, quantized, noisy, missed updates), and master steps other than T_s on Case 1.
    for case in REFERENCES["cases"]:
        for i, (group, ref) in enumerate(REFERENCES["groups"].items(), start=1):
            for master in MASTERS:
                for mode in MODES:
                    out.append(config("references", group, case, mode, master, reference=ref, seed=seed * 100 + 50 + i))
    for h in STEPS["steps"] + [float(k) for k in STEPS["long"]]:
        for master in MASTERS:
            for mode in MODES:
                out.append(config("master_steps", f"h{h * 1e3:g}ms", 1, mode, master, step=h))
    # Random steps: the campaign's Gauss-Seidel master steps the plant first and passes its new outputs, which
    # the controller is told (input_time = 2); a Jacobi master's inputs are those of the step's start.
    lo, hi = STEPS["random"]
    for master in MASTERS:
        for mode in MODES:
            out.append(
                config(
                    "master_steps",
                    "random",
                    1,
                    mode,
                    master,
                    controller={"input_time": STEPS["input_time"][master]},
                    step_range={"min": lo, "max": hi},
                    seed=seed * 100 + 99,
                )
            )
    return out


def quadrant_configs():
    """The four-quadrant runs: (group, case, ImsScenario parameters) per load, every mode and master."""
    q = QUADRANTS
    runs = []
    for f in q["loads"]:
        tag = f"{f / 1e3:+g}kN"
        runs.append((f"const{tag}", 1, {"load": 2, "F_load": f, "t_load": 0.0}, f))
        runs.append((f"step{tag}", 1, {"load": 2, "F_load": f, "t_load": q["step_time"]}, 0.0))
        runs.append((f"case3{tag}", 3, {"load": 2, "F_load": f, "t_load": 0.0}, f))
    sine = q["sine"]
    runs.append(("sine", 1, {"load": 3, "F_load": sine["amplitude"], "load_frequency": sine["frequency"]}, 0.0))
    out = []
    for group, case, scenario, f0 in runs:
        plant = {"P2_0": q["p2_0_pulling"]} if f0 > 0.0 else {}
        for master in MASTERS:
            for mode in MODES:
                out.append(config("quadrants", group, case, mode, master, plant=plant, scenario=scenario))
    return out


# ------------------------------------------------------------------ the backend: one function
_DESCRIPTIONS = {}


def _variables(ident, fmu_dir):
    key = (ident, str(fmu_dir))
    if key not in _DESCRIPTIONS:
        from fmpy import read_model_description

        path = pathlib.Path(fmu_dir) / f"{ident}.fmu"
        if not path.exists():
            raise FileNotFoundError(f"{path} is missing: build the FMUs with `cargo run --release -p fmu-build`")
        _DESCRIPTIONS[key] = {v.name: v for v in read_model_description(str(path)).modelVariables}
    return _DESCRIPTIONS[key]


def check(cfg, fmu_dir=FMU_DIR):
    """Refuses a configuration the packaged FMUs cannot run, naming what is missing."""
    pv, cv = _variables("ImsPlant", fmu_dir), _variables("ImsController", fmu_dir)
    sv = _variables("ImsScenario", fmu_dir)
    for name in cfg.get("scenario", {}):
        if name not in sv or sv[name].causality != "parameter":
            raise KeyError(f"ImsScenario.fmu has no parameter '{name}'")
    for name in cfg["plant"]:
        if name not in pv or pv[name].causality != "parameter":
            raise KeyError(f"ImsPlant.fmu has no parameter '{name}'")
    for name in cfg["controller"]:
        if name not in cv or cv[name].causality != "parameter":
            raise KeyError(f"ImsController.fmu has no parameter '{name}'")
    hi = cv["mode"].max
    if hi is not None and cfg["mode"] > int(hi):
        raise ValueError(f"ImsController.fmu has no mode {cfg['mode']} (mode range [{cv['mode'].min}, {hi}])")
    spec = SensorSpec.from_dict(cfg["sensor"])
    if spec.velocity == "unused" and int(cfg["controller"].get("velocity_source", 1)) != 2:
        raise ValueError("sensor velocity 'unused' needs the controller's velocity_source = 2")
    return spec


MEASURED = tuple(backends.MEASURED)
RUNNERS = backends.RUNNERS


def runner_config(cfg, spec):
    """The runner config (backends.py) of a campaign configuration whose sensor is `spec` (after check())."""
    return {
        "case": cfg["case"],
        "master": cfg["master"],
        "step": cfg["step"],
        "stop": cfg["stop"],
        "scenario": cfg.get("scenario", {}),
        "events": cfg.get("events", []),
        "plant": cfg["plant"],
        "controller": {"mode": cfg["mode"], **cfg["controller"]},
        "sensor": None if spec.ideal else spec.to_dict(),
        "seed": cfg["seed"],
        "record": list(RM.RECORDED) + list(MEASURED),
        **({"reference": cfg["reference"]} if cfg.get("reference") else {}),
        **({"step_range": cfg["step_range"]} if cfg.get("step_range") else {}),
    }


def record(runs, index, result):
    """The campaign's reducer on the engine's workers: run `index`'s result (backends.py) as its record, with
    the metrics of its case (`runs[index]` = (case, keep the signals, the events, the reference's perturbation)).
    The signals of a run that keeps none stay on the worker. A run that failed, or whose metrics fail, is a
    record with status "error"."""
    case, keep, events, reference = runs[index]
    rec = {
        "status": result["status"],
        "error": result["error"] or "",
        "metrics": None,
        "signals": None,
        "seconds": result["seconds"],
        "messages": "".join(m + "\n" for m in result.get("messages", [])),
    }
    if rec["status"] == "ok":
        try:
            rec["metrics"] = RM.run_metrics(result["signals"], case, events, reference)
            rec["signals"] = result["signals"] if keep else None
        except Exception as e:  # noqa: BLE001 - a run whose metrics fail is a failed run
            rec["status"], rec["error"] = "error", f"metrics: {type(e).__name__}: {e}"
    return rec


def simulate(cfg, fmu_dir=FMU_DIR, runner="native"):
    """Runs one configuration here, on the runner the engine's workers use; returns (metrics dict, recorded
    signals dict of numpy arrays, FMU messages). Raises what check() raises, and RuntimeError for a failed run.

    The recorded signals are `RM.RECORDED` plus what the controller received from the sensor (`x_meas`,
    `x_dot_meas`, `P1_meas`, `P2_meas`; NaN where no reading was fed)."""
    spec = check(cfg, fmu_dir)
    (res,) = backends.run_batch(runner, [runner_config(cfg, spec)], fmu_dir)
    rec = record([(cfg["case"], True, cfg.get("events", []), cfg.get("reference"))], 0, res)
    if rec["status"] != "ok":
        raise RuntimeError(rec["error"])
    return rec["metrics"], rec["signals"], rec["messages"]


def job(item):
    """One run here: (index, config[, runner[, fmu_dir]]) -> (index, record with its config); a failed run is
    a record with status "error", never an exception."""
    i, cfg = item[0], item[1]
    runner = item[2] if len(item) > 2 else "native"
    fmu_dir = item[3] if len(item) > 3 else FMU_DIR
    t0 = time.perf_counter()
    try:
        metrics, signals, messages = simulate(cfg, fmu_dir, runner=runner)
        rec = {"status": "ok", "error": "", "metrics": metrics, "signals": signals if cfg["keep"] else None}
    except Exception as e:  # noqa: BLE001 - a failed run is reported, the campaign goes on
        rec = {"status": "error", "error": f"{type(e).__name__}: {e}", "metrics": None, "signals": None}
        messages = ""
    rec.update(config=cfg, seconds=time.perf_counter() - t0, messages=messages)
    return i, rec


def run_all(configs, workers=None, progress=True, runner="native", fmu_dir=FMU_DIR, scheduler=None, log=print):
    """Runs every configuration on the campaign engine (ims_batch.campaign: a local Dask cluster of `workers`
    processes, or the cluster of `scheduler`); returns the records in the order of `configs`. A configuration
    the packaged FMUs cannot run is a failed record without being submitted."""
    from . import campaign as engine

    out = [None] * len(configs)
    submit, runs = [], []
    for i, cfg in enumerate(configs):
        try:
            spec = check(cfg, fmu_dir)
        except Exception as e:  # noqa: BLE001
            out[i] = {"status": "error", "error": f"{type(e).__name__}: {e}", "metrics": None, "signals": None}
            out[i].update(seconds=0.0, messages="")
            continue
        submit.append((i, runner_config(cfg, spec)))
        runs.append((cfg["case"], cfg["keep"], cfg.get("events", []), cfg.get("reference")))
    if submit:
        recs, _ = engine.distribute(
            [rc for _, rc in submit],
            functools.partial(record, runs),
            runner,
            workers,
            scheduler,
            fmu_dir,
            progress=progress,
            log=log,
        )
        for (i, _), rec in zip(submit, recs):
            out[i] = rec
    for cfg, rec in zip(configs, out):
        rec["config"] = cfg
    return out


# ------------------------------------------------------------------ outputs
def label(cfg):
    tag = {1: "C1", 2: "C2", 4: "M4"}.get(cfg["mode"], f"mode{cfg['mode']}")
    return f"{cfg['set']}_{cfg['group']}_case{cfg['case']}_{tag}_{RM.MASTER_TAG[cfg['master']]}"


def flat(rec):
    c = rec["config"]
    row = {
        "set": c["set"],
        "group": c["group"],
        "case": c["case"],
        "mode": c["mode"],
        "master": c["master"],
        "step": c["step"],
        "stop": c["stop"],
        "seed": c["seed"],
        "plant_index": c["plant_index"],
    }
    row.update({f"scenario.{k}": v for k, v in c.get("scenario", {}).items()})
    row.update({f"plant.{k}": v for k, v in c["plant"].items()})
    row.update({f"controller.{k}": v for k, v in c["controller"].items()})
    row.update({f"sensor.{k}": v for k, v in c["sensor"].items()})
    row.update({f"reference.{k}": v for k, v in (c.get("reference") or {}).items()})
    row.update({f"step_range.{k}": v for k, v in (c.get("step_range") or {}).items()})
    row["status"], row["error"], row["seconds"] = rec["status"], rec["error"], round(rec["seconds"], 3)
    row["fmu_messages"] = rec["messages"].count("\n")
    row.update(rec["metrics"] or {})
    return row


def write_csv(path, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (repr(float(v)) if isinstance(v, (float, np.floating)) else v) for k, v in r.items()})


def write_parquet(path, rows):
    """The rows as parquet, columns as in runs.csv (the table format of tools/campaign.py)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    cols = {}
    for k in keys:
        vals = [r.get(k) for r in rows]
        if any(isinstance(v, str) for v in vals):
            vals = [None if v is None else str(v) for v in vals]
        elif any(isinstance(v, float) for v in vals):
            vals = [None if v is None else float(v) for v in vals]
        cols[k] = vals
    path.parent.mkdir(parents=True, exist_ok=True)
    pq.write_table(pa.table(cols), path)


def write_signals(path, signals):
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(signals)
    data = np.column_stack([signals[n] for n in names])
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.10g")


def mc_rows(records):
    """One row per Monte Carlo plant: drawn parameters, then each controller's key metrics."""
    by_plant = {}
    for r in records:
        c = r["config"]
        if c["set"] != "mc":
            continue
        row = by_plant.setdefault(c["plant_index"], {"plant": c["plant_index"], **c["plant"]})
        tag = {1: "C1", 2: "C2", 4: "M4"}[c["mode"]]
        m = r["metrics"]
        pre = f"{tag}.case{c['case']}."
        if m is None:
            row[pre + "status"] = r["error"]
            continue
        row[pre + "status"] = "ok"
        for k in (
            "rms_e",
            "P_max",
            "P_min",
            "settle",
            "fault_samples",
            "holds",
            "hold_p2p",
            "hold_tv_u1",
            "load_final_err",
        ):
            if k in m:
                row[pre + k] = m[k]
    return [by_plant[k] for k in sorted(by_plant)]


def worst_plant(records, case, key):
    """Index of the plant where C1's `key` is largest in `case` (a failed run counts as the worst)."""
    worst, wv = None, -math.inf
    for r in records:
        c = r["config"]
        if c["set"] == "mc" and c["case"] == case and c["mode"] == 1:
            v = math.inf if r["metrics"] is None else r["metrics"][key]
            if v > wv:
                worst, wv = c["plant_index"], v
    return worst


COLS = [(mode, master) for mode, _ in RM.CTRLS for master in MASTERS]
W_SET, W_RUN, W_MET, W_TGT, W_VAL = 8, 14, 25, 10, 7


def text_table(rows):
    """The table as plain text, at most 120 columns; the last column is C1's verdict per master."""
    head = (
        f"{'set':{W_SET}s} {'runs':{W_RUN}s} {'metric':{W_MET}s} {'target':{W_TGT}s}"
        + "".join(f" {name + ' ' + RM.MASTER_TAG[ma]:>{W_VAL}s}" for (mo, ma) in COLS for name in [dict(RM.CTRLS)[mo]])
        + "  C1"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        cells = "".join(f" {RM.fmt(r.values[k], r.unit) if k in r.values else '-':>{W_VAL}s}" for k in COLS)
        # A target the sets document as not met reads "open" (docs/robustness.md), any other miss "FAIL".
        miss = "open" if r.key in RM.NOT_MET else "FAIL"
        verdict = " ".join(("ok" if r.passed[m] else miss) for m in MASTERS if m in r.passed) or "info"
        metric = r.metric + (f" ({r.unit})" if r.unit and r.unit != "plants" else "")
        lines.append(
            f"{r.set:{W_SET}.{W_SET}s} {r.run:{W_RUN}.{W_RUN}s} {metric:{W_MET}.{W_MET}s} "
            f"{r.target:{W_TGT}.{W_TGT}s}{cells}  {verdict}"
        )
    return "\n".join(lines)


def markdown_table(rows):
    heads = [f"{dict(RM.CTRLS)[mo]} {RM.MASTER_TAG[ma]}" for mo, ma in COLS]
    out = ["| set | runs | metric | target | " + " | ".join(heads) + " |", "|---" * (4 + len(COLS)) + "|"]
    for r in rows:
        cells = []
        for k in COLS:
            v = RM.fmt(r.values[k], r.unit) if k in r.values else "–"
            if k[0] == 1 and k[1] in r.passed:
                known = "*" if r.key in RM.NOT_MET else ""
                v = f"{v} {'✓' if r.passed[k[1]] else '**✗**' + known}"
            cells.append(v)
        metric = r.metric + (f" ({r.unit})" if r.unit and r.unit != "plants" else "")
        out.append(f"| {r.set} | {r.run} | {metric.replace('|', '/')} | {r.target} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


class Outcome:
    """What one campaign produced: records (one per run, in campaign order), table rows, files written."""

    def __init__(self, records, rows, table, figures, wall):
        self.records, self.rows, self.table, self.figures, self.wall = records, rows, table, figures, wall

    @property
    def errors(self):
        return [r for r in self.records if r["status"] != "ok"]

    @property
    def failed(self):
        return [r for r in self.rows if r.failed]


def execute(
    quick=False,
    out=ROOT / "results" / "robustness",
    workers=None,
    seed=1,
    n_plants=None,
    progress=True,
    docs=False,
    log=print,
    runner="native",
    fmu_dir=FMU_DIR,
    scheduler=None,
):
    """Runs the campaign on the campaign engine and writes its CSVs, figures and table under `out`."""
    out = pathlib.Path(out)
    workers = workers or os.cpu_count() or 1
    if runner not in RUNNERS:
        raise ValueError(f"runner must be one of {RUNNERS}, not {runner!r}")
    configs = campaign(quick, seed, n_plants)
    where = f"the cluster at {scheduler}" if scheduler else f"{workers} local worker(s)"
    log(f"robustness campaign: {len(configs)} runs ({runner} runner) on {where}, FMUs from {fmu_dir}")
    t0 = time.perf_counter()
    records = run_all(configs, workers, progress, runner, fmu_dir, scheduler, log)
    wall = time.perf_counter() - t0
    errors = [r for r in records if r["status"] != "ok"]
    log(
        f"{len(records)} runs in {wall:.1f} s ({sum(r['seconds'] for r in records):.1f} s of run time), "
        f"{len(errors)} failed to run"
    )

    flat_rows = [flat(r) for r in records]
    write_csv(out / "runs.csv", flat_rows)
    write_parquet(out / "runs.parquet", flat_rows)
    with open(out / "fmu_messages.log", "w") as fh:
        for r in records:
            if r["messages"]:
                fh.write(f"== {label(r['config'])}\n{r['messages']}")
    write_csv(out / "mc_plants.csv", mc_rows(records))
    for r in records:
        if r["signals"] is not None:
            write_signals(out / "signals" / f"{label(r['config'])}.csv", r["signals"])
    worst = {}
    for case, key in ((1, "rms_e"), (3, "settle")):
        p = worst_plant(records, case, key)
        if p is None:
            continue
        runs = {}
        for rec in records:
            c = rec["config"]
            if c["set"] == "mc" and c["plant_index"] == p and c["case"] == case:
                _, again = job((0, dict(c, keep=True), runner, fmu_dir))
                if again["signals"] is not None:
                    runs[c["mode"]] = again["signals"]
                    write_signals(out / "signals" / f"mc_worst_case{case}_{label(c)}.csv", again["signals"])
        worst[case] = (p, runs)

    rows = RM.evaluate(records)
    table = text_table(rows)
    md = markdown_table(rows)
    out.mkdir(parents=True, exist_ok=True)
    (out / "table.txt").write_text(table + "\n")
    (out / "table.md").write_text(md)

    from ims_cosim import robust_figures as RF

    figs = RF.make_figures(records, worst, out / "figures", ASSUMED)
    if docs:
        from ims_cosim.figures import compact_copy

        for f in figs:
            compact_copy(f, ROOT / "docs" / "figures" / "robustness" / f.name)
        RF.insert_table(ROOT / "docs" / "robustness.md", md, len(records), quick)
    return Outcome(records, rows, table, figs, wall)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="CI-sized subset: every set, 20 Monte Carlo plants")
    ap.add_argument("--plants", type=int, default=None, help="number of Monte Carlo plants (default 100, quick 20)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="parallel processes (default: cores)")
    ap.add_argument(
        "--runner",
        default="native",
        choices=RUNNERS,
        help="native: the ims-runner binary (default); fmpy: the ims_cosim harness",
    )
    ap.add_argument("--seed", type=int, default=1, help="seed of the plant draws and sensor noise (default 1)")
    ap.add_argument("--out", default=str(ROOT / "results" / "robustness"), help="output directory")
    ap.add_argument(
        "--docs",
        action="store_true",
        help="also write compact figures to docs/figures/robustness/ and the table into docs/robustness.md",
    )
    ap.add_argument("--fmu-dir", default=str(FMU_DIR), help="directory of the packaged FMUs (default target/fmu)")
    ap.add_argument(
        "--scheduler",
        default=None,
        help="address of a running Dask scheduler (tcp://host:8786); default: a local cluster of --workers processes",
    )
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)
    if args.docs and paths.checkout_root() is None:
        ap.error("--docs writes into the repository's docs/: run it from a checkout (tools/robustness.py)")
    out = pathlib.Path(args.out)
    o = execute(
        args.quick,
        out,
        args.workers,
        args.seed,
        args.plants,
        not args.no_progress,
        args.docs,
        runner=args.runner,
        fmu_dir=pathlib.Path(args.fmu_dir),
        scheduler=args.scheduler,
    )
    print()
    print(o.table)
    print(f"\nCSVs: {out / 'runs.csv'}, {out / 'mc_plants.csv'}, {out / 'signals'}/")
    print(
        f"figures: {out / 'figures'}/ ({len(o.figures)})"
        + (", compact copies in docs/figures/robustness/" if args.docs else "")
    )
    print(f"table: {out / 'table.md'}")
    for r in o.errors[:10]:
        print(f"  run failed: {label(r['config'])}: {r['error']}")
    if len(o.errors) > 10:
        print(f"  ... and {len(o.errors) - 10} more failed runs (runs.csv, column error)")
    n = sum(bool(r.passed) for r in o.rows)
    known = [r for r in o.failed if r.key in RM.NOT_MET]
    if known:
        print(f"\n{len(known)} of {n} target rows are not met, as documented ('open'; docs/robustness.md):")
        for r in known:
            print(f"  {r.key} [{', '.join(RM.MASTER_TAG[m] for m in r.failed)}]: {RM.NOT_MET[r.key]}")
    unexpected = [r for r in o.failed if r.key not in RM.NOT_MET]
    if unexpected:
        print(f"\n{len(unexpected)} of {n} target rows FAIL for C1:")
        for r in unexpected:
            print(f"  {r.key} [{', '.join(RM.MASTER_TAG[m] for m in r.failed)}]: {r.metric} target {r.target}")
        return 1
    if o.errors:
        print(f"\nevery target row passes for C1, but {len(o.errors)} run(s) failed to run")
        return 1
    print(f"\nevery other of the {n} target rows PASSES for C1" if known else f"\nall {n} target rows PASS for C1")
    return 0


if __name__ == "__main__":
    sys.exit(main())
