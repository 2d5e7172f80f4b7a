"""A campaign over Dask: batches of runs as tasks, one row per run, the table as parquet.

By default a dask.distributed LocalCluster of single-threaded worker processes on this machine; with a
scheduler address the same tasks go to any Dask cluster. Each worker loads the FMUs once (per runner) and
keeps them for every batch it gets. All sampling is done before the first task (spec.expand), so the table
does not depend on the number of workers or on the order in which batches finish.
"""

import functools
import json
import logging
import math
import os
import pathlib
import sys
import threading
import time
import uuid

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from . import backends, fmus, paths, worker
from . import metrics as MET
from . import spec as S

FMU_DIR = paths.default_fmu_dir()


def _schema(spec):
    fields = [pa.field("run", pa.int64())]
    types = {"Real": pa.float64(), "Integer": pa.int64(), "Boolean": pa.bool_(), "String": pa.string()}
    fields += [pa.field(e.column, types[e.vtype]) for e in spec.entries]
    fields += [pa.field("seed", pa.int64())]
    fields += [pa.field(m, pa.int64() if MET.METRICS[m].integer else pa.float64()) for m in spec.metrics]
    fields += [pa.field("status", pa.string()), pa.field("error", pa.string()), pa.field("messages", pa.string())]
    return pa.schema(fields, metadata={"spec": spec.text, "window": json.dumps(list(spec.window))})


def security(tls_ca_file=None, tls_cert=None, tls_key=None):
    """distributed's Security for a tls:// scheduler from certificate files, or None (then the client takes
    Dask's configuration, e.g. distributed.comm.tls.* or DASK_DISTRIBUTED__COMM__TLS__* variables)."""
    if not (tls_ca_file or tls_cert or tls_key):
        return None
    from distributed.security import Security

    missing = [
        n for n, v in (("--tls-ca-file", tls_ca_file), ("--tls-cert", tls_cert), ("--tls-key", tls_key)) if not v
    ]
    if missing:
        raise ValueError(f"TLS needs the CA, the client certificate and its key: {', '.join(missing)} missing")
    return Security(
        tls_ca_file=str(tls_ca_file),
        tls_client_cert=str(tls_cert),
        tls_client_key=str(tls_key),
        require_encryption=True,
    )


def client_for(workers=None, scheduler=None, sec=None):
    """(client, cluster or None): the given scheduler, else a LocalCluster of `workers` processes."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler, security=sec) if sec is not None else Client(scheduler), None
    cluster = LocalCluster(
        n_workers=workers or os.cpu_count() or 1,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
    )
    return Client(cluster), cluster


class _Losses:
    """The scheduler's remove-worker events during a campaign: a worker lost (or closed) and the tasks it
    held, which the scheduler runs again elsewhere (Dask's own retry; a task is given up after
    distributed.scheduler.allowed-failures deaths of its worker)."""

    def __init__(self, log):
        self.log, self.events, self._lock = log, [], threading.Lock()

    def __call__(self, event):
        _, msg = event
        if not isinstance(msg, dict) or msg.get("action") != "remove-worker":
            return
        held = sorted(str(k) for k in msg.get("processing-tasks", ()))
        with self._lock:
            self.events.append({"worker": msg.get("worker"), "tasks": held, "expected": bool(msg.get("expected"))})
        how = "closed" if msg.get("expected") else "lost"
        self.log(
            f"[campaign] worker {msg.get('worker')} {how} while it held {len(held)} task(s)"
            + ("; they are retried on the other workers" if held else "")
        )

    @property
    def lost(self):
        with self._lock:
            return sum(not e["expected"] for e in self.events)

    @property
    def retried(self):
        with self._lock:
            return sum(len(e["tasks"]) for e in self.events)


def _distribute(client, configs, reduce, runner, fmu_dir, batch, bar, log):
    """Submits the batches, collects every run's record exactly once; returns (records, run seconds, losses)."""
    from dask.distributed import as_completed

    n = len(configs)
    # The FMU bundle is a task of the graph rather than scattered data: the scheduler keeps its bytes, one
    # worker computes it, the others copy it from a peer, and if every worker holding it is lost the
    # scheduler computes it again (scattered data would be gone).
    b = fmus.bundle(fmu_dir)
    bundle = client.submit(fmus.checked, b, key=f"ims-fmu-bundle-{b['key'][:16]}-{uuid.uuid4().hex[:8]}")
    losses = _Losses(log)
    client.subscribe_topic("all", losses)
    futures, pending = [], {}
    for start in range(0, n, batch):
        idx = list(range(start, min(n, start + batch)))
        futures.append(client.submit(worker.task, runner, idx, [configs[i] for i in idx], bundle, reduce, pure=False))
        pending[futures[-1].key] = idx
    records, run_seconds = [None] * n, []
    done = as_completed(futures)
    del futures
    for fut in done:
        idx = pending.pop(fut.key)
        try:
            part, secs = fut.result()
        except Exception as e:  # noqa: BLE001 - e.g. KilledWorker: the batch's runs are failed records
            part = [reduce(i, worker.error_result(f"{type(e).__name__}: {e}")) for i in idx]
            secs = []
        fut.release()  # the result is here: a worker lost from now on costs no recomputation
        for i, r in zip(idx, part):
            if records[i] is not None:
                raise RuntimeError(f"run {i} came back twice")
            records[i] = r
        run_seconds += secs
        if bar:
            bar.update(len(part))
    missing = [i for i, r in enumerate(records) if r is None]
    if missing:
        raise RuntimeError(f"{len(missing)} run(s) never came back, e.g. run {missing[0]}")
    client.unsubscribe_topic("all")
    return records, run_seconds, losses


def distribute(
    configs,
    reduce,
    runner="native",
    workers=None,
    scheduler=None,
    fmu_dir=FMU_DIR,
    batch_size=None,
    progress=True,
    log=print,
    sec=None,
):
    """The engine: runs the runner configs `configs` (backends.py) on a Dask cluster, a LocalCluster of
    `workers` processes unless `scheduler` names one, and returns (records, info). `reduce(index, result)`, a
    picklable function of the installed package, turns each run's result into its record on the worker;
    records come back in the order of `configs`, one per run, a failed run as a record of its error."""
    if runner not in backends.RUNNERS:
        raise ValueError(f"runner must be one of {backends.RUNNERS}, not {runner!r}")
    if runner == "native" and scheduler is None:
        backends.build_native(log)  # the local cluster's workers are this installation
    n = len(configs)
    client, cluster = client_for(workers, scheduler, sec)
    bar = None
    try:
        if not client.scheduler_info()["workers"]:
            log("[campaign] the scheduler has no worker yet: waiting for one")
            client.wait_for_workers(1)
        n_workers = len(client.scheduler_info()["workers"])
        batch = batch_size or max(1, min(50, math.ceil(n / (4 * n_workers))))
        log(
            f"[campaign] {n} runs ({runner} runner) in batches of {batch} on {n_workers} worker(s)"
            f"{' at ' + scheduler if scheduler else ''}"
        )
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=n, unit="run", file=sys.stderr, dynamic_ncols=True)
        t0 = time.perf_counter()
        records, run_seconds, losses = _distribute(client, configs, reduce, runner, fmu_dir, batch, bar, log)
        wall = time.perf_counter() - t0
    finally:
        if bar:
            bar.close()
        client.close()
        if cluster is not None:
            cluster.close()
    info = {
        "runs": n,
        "runner": runner,
        "workers": n_workers,
        "scheduler": scheduler,
        "batch": batch,
        "wall_s": wall,
        "runs_per_s": n / wall if wall > 0 else None,
        "mean_run_s": float(np.mean(run_seconds)) if run_seconds else None,
        "workers_lost": losses.lost,
        "workers_closed": len(losses.events) - losses.lost,
        "tasks_retried": losses.retried,
        "load_average_1min": os.getloadavg()[0],
    }
    if losses.events:
        log(
            f"[campaign] {losses.lost} worker(s) lost, {len(losses.events) - losses.lost} closed, "
            f"{losses.retried} task(s) retried; every run is in the table once"
        )
    return records, info


def execute(
    spec,
    out_dir,
    runner="native",
    workers=None,
    scheduler=None,
    fmu_dir=FMU_DIR,
    batch_size=None,
    progress=True,
    log=print,
    sec=None,
):
    """Runs every run of `spec`; writes out_dir/runs.parquet and out_dir/campaign.json; returns the table.

    The FMUs of `fmu_dir` travel to the workers as a content-addressed bundle (fmus.py); the workers use
    their own runner (the installed wheel's, or a checkout's build)."""
    runs = S.expand(spec)
    reduce = functools.partial(worker.spec_row, spec.metrics, spec.window)
    rows, info = distribute(
        [cfg for _, cfg in runs], reduce, runner, workers, scheduler, fmu_dir, batch_size, progress, log, sec
    )
    for (values, cfg), r in zip(runs, rows):
        r.update(values)
        r["seed"] = cfg["seed"]
    table = pa.Table.from_pylist(rows, schema=_schema(spec))
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    pq.write_table(table, out / "runs.parquet")
    failed = sum(r["status"] != "ok" for r in rows)
    info = {"runs": info["runs"], "failed": failed, **{k: v for k, v in info.items() if k != "runs"}}
    (out / "campaign.json").write_text(json.dumps(info, indent=2) + "\n")
    log(
        f"[campaign] {info['runs'] - failed} ok, {failed} failed in {info['wall_s']:.1f} s "
        f"({info['runs_per_s']:.1f} runs/s); -> {out / 'runs.parquet'}"
    )
    return table


def summary(table, metric_names):
    """Text lines: per metric median, p95 and worst over the runs that succeeded."""
    ok = np.array(table.column("status").to_pylist()) == "ok"
    lines = [f"{'metric':18s} {'median':>12s} {'p95':>12s} {'min':>12s} {'max':>12s}"]
    for m in metric_names:
        v = np.array(table.column(m).to_pylist(), dtype=float)[ok]
        if v.size == 0:
            continue
        lines.append(f"{m:18s} {np.median(v):12.5g} {np.percentile(v, 95):12.5g} {v.min():12.5g} {v.max():12.5g}")
    return lines
