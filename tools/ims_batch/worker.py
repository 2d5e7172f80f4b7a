"""What a Dask worker runs: one task is one batch of runs, its rows back.

Imported on the workers by reference (`ims_batch.worker.task`), so a worker needs this package installed
(the wheel) and nothing of the submitting machine: the FMUs come as the campaign's bundle (fmus.py), the runner
is the worker's own (backends.native_binary).
"""

import math

from . import backends, fmus
from . import metrics as MET


def row(index, result, metric_names, window):
    row = {
        "run": index,
        "status": result["status"],
        "error": result["error"] or "",
        "messages": "\n".join(result.get("messages", [])),
    }
    vals = {m: None for m in metric_names}
    if result["status"] == "ok":
        try:
            vals = MET.compute(metric_names, result["signals"], window)
            bad = [m for m, v in vals.items() if isinstance(v, float) and not math.isfinite(v)]
            if bad:
                row["status"], row["error"] = "error", f"metrics not finite: {', '.join(bad)}"
        except Exception as e:  # noqa: BLE001 - a run whose metrics fail is a failed run
            row["status"], row["error"] = "error", f"metrics: {type(e).__name__}: {e}"
            vals = {m: None for m in metric_names}
    row.update(vals)
    return row, result["seconds"]


def error_result(message):
    return {"status": "error", "error": message, "seconds": 0.0, "signals": {}, "messages": []}


def spec_row(metric_names, window, index, result):
    """A campaign spec's reducer: the row of run `index` with the spec's metrics (row() without the seconds)."""
    return row(index, result, metric_names, window)[0]


def task(runner, indices, configs, fmu_bundle, reduce):
    """One Dask task: runs a batch, returns ([reduce(index, result) per run], [seconds per run]). `reduce` runs
    here, next to the recorded signals, so only what it keeps travels back. Never raises for a run: if the
    runner process dies (a crash in an FMU, a killed process), the batch is run again run by run, each on a
    fresh runner process, so only the culprit is a failed result."""
    fmu_dir = fmus.materialize(fmu_bundle)
    try:
        results = backends.run_batch(runner, configs, fmu_dir)
    except Exception:  # noqa: BLE001
        results = []
        for cfg in configs:
            try:
                results += backends.run_batch(runner, [cfg], fmu_dir)
            except Exception as e:  # noqa: BLE001
                results.append(error_result(f"{type(e).__name__}: {e}"))
    return [reduce(i, r) for i, r in zip(indices, results)], [r["seconds"] for r in results]
