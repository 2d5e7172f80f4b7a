"""The two runners behind a campaign, one interface: `run_batch(runner, configs, fmu_dir) -> [result]`.

A config is the dict of `spec.config` (the ims-runner's RunConfig). A result is
`{"status": "ok" | "error", "error": str | None, "seconds": float, "signals": {name: ndarray},
"messages": [str]}`; a failed run is a result, never an exception.

- "native": the `ims-runner` binary (tools/ims-runner), one long-lived process per worker process and FMU
  directory: the FMUs are loaded once, each batch is one request line (the answer: a JSON line, then the
  recorded samples as raw f64), each run resets the instances.
- "fmpy": `ims_cosim.run` (the paper's harness), whose FMUs are also loaded once per process.
"""

import contextlib
import io
import json
import os
import pathlib
import subprocess
import tempfile
import threading
import time

import numpy as np

from . import paths

RUNNERS = ("native", "fmpy")
MEASURED = ["x_meas", "x_dot_meas", "P1_meas", "P2_meas"]


def native_binary():
    """Path of the ims-runner binary: $IMS_RUNNER; from a checkout the workspace's release build; else the
    binary installed with the package (the wheel puts it beside the interpreter's scripts)."""
    if "IMS_RUNNER" in os.environ:
        return pathlib.Path(os.environ["IMS_RUNNER"])
    root = paths.checkout_root()
    if root is not None:
        return root / "target" / "release" / paths.RUNNER_NAME
    return paths.installed_runner() or pathlib.Path(paths.RUNNER_NAME)


def build_native(log=print):
    """The ims-runner binary, ready: from a checkout built if it is missing or older than its sources (cargo
    decides); from an installed package the wheel's binary, which must exist."""
    binary = native_binary()
    if "IMS_RUNNER" in os.environ or paths.checkout_root() is None:
        if not binary.is_file():
            raise FileNotFoundError(
                f"the native runner {binary} does not exist"
                + (
                    " (IMS_RUNNER)"
                    if "IMS_RUNNER" in os.environ
                    else ": reinstall the ims-fmu-tools wheel, which carries it"
                )
            )
        return binary
    log("[campaign] building the native runner (cargo build --release -p ims-runner)")
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "-p", "ims-runner"], cwd=paths.checkout_root(), check=True
    )
    return binary


class NativeProcess:
    """One ims-runner process: request lines in, response lines out."""

    def __init__(self, binary, fmu_dir):
        self.stderr = tempfile.TemporaryFile()
        self.proc = subprocess.Popen(
            [str(binary), "--fmu-dir", str(fmu_dir)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self.stderr,
            bufsize=1 << 20,
        )

    def alive(self):
        return self.proc.poll() is None

    def _died(self):
        self.proc.wait()
        self.stderr.seek(0)
        tail = self.stderr.read().decode(errors="replace").strip()[-2000:]
        return RuntimeError(f"ims-runner exited with status {self.proc.returncode}: {tail}")

    def request(self, configs):
        """The results of `configs`, each with its signals as numpy arrays (views of one buffer)."""
        line = json.dumps({"runs": configs}).encode() + b"\n"
        try:
            self.proc.stdin.write(line)
            self.proc.stdin.flush()
            reply = self.proc.stdout.readline()
        except BrokenPipeError:
            raise self._died() from None
        if not reply:
            raise self._died()
        resp = json.loads(reply)
        if "error" in resp:
            raise RuntimeError(f"ims-runner: {resp['error']}")
        results = resp["results"]
        total = sum(n for r in results for _, n in r.get("signals", []))
        raw = self.proc.stdout.read(8 * total)
        if len(raw) != 8 * total:
            raise self._died()
        samples = np.frombuffer(raw, dtype="<f8")
        at = 0
        for r in results:
            sig = {}
            for name, n in r.get("signals", []):
                sig[name] = samples[at : at + n]
                at += n
            r["signals"] = sig
        return results

    def close(self):
        if self.alive():
            self.proc.stdin.close()
            self.proc.wait(timeout=30)


_NATIVE = {}
_NATIVE_LOCK = threading.Lock()


def _native(fmu_dir):
    key = (os.getpid(), threading.get_ident(), str(native_binary()), str(pathlib.Path(fmu_dir).resolve()))
    with _NATIVE_LOCK:
        p = _NATIVE.get(key)
        if p is None or not p.alive():
            if not native_binary().exists():
                raise FileNotFoundError(
                    f"the native runner {native_binary()} is missing (a checkout builds it with "
                    f"`cargo build --release -p ims-runner`; the wheel installs it)"
                )
            p = _NATIVE[key] = NativeProcess(native_binary(), fmu_dir)
    return p


def run_native(configs, fmu_dir):
    return [
        {
            "status": r["status"],
            "error": r.get("error"),
            "seconds": r["seconds"],
            "signals": r["signals"],
            "messages": r.get("messages", []),
        }
        for r in _native(fmu_dir).request(configs)
    ]


def _fmpy_one(cfg, fmu_dir):
    from ims_cosim.cosim import COLUMNS, run

    record = cfg.get("record", [])
    unknown = [r for r in record if r not in COLUMNS and r not in MEASURED]
    if unknown:
        raise KeyError(f"record: the fmpy runner has no signal {unknown} (it has {COLUMNS + MEASURED})")
    sensor = None
    measured = any(r in MEASURED for r in record)
    if cfg.get("sensor") or measured:
        from ims_cosim.sensor import Sensor  # the Python twin of physics/ims-sensor

        # Also the ideal one when the readings are recorded: its history is what was fed (NaN where nothing
        # was, as at the last point), as the native runner records it.
        sensor = Sensor(dict(cfg.get("sensor") or {}), cfg["step"], cfg["seed"])
    ctrl = dict(cfg.get("controller", {}))
    mode = int(ctrl.pop("mode", 1))
    d = run(
        cfg["case"],
        mode=mode,
        master=cfg["master"],
        h=cfg["step"],
        stop=cfg.get("stop"),
        controller=ctrl,
        plant=cfg.get("plant", {}),
        scenario=cfg.get("scenario") or None,
        events=cfg.get("events") or None,
        fmu_dir=fmu_dir,
        sensor=sensor,
    )
    signals = {k: d[k] for k in record if k in COLUMNS}
    if measured:
        fed = np.full((len(d["t"]), 4), np.nan)
        hist = np.array(sensor.history)
        fed[: len(hist)] = hist
        for i, name in enumerate(MEASURED):
            if name in record:
                signals[name] = fed[:, i]
    return signals


def run_fmpy(configs, fmu_dir):
    out = []
    for cfg in configs:
        t0 = time.perf_counter()
        messages = io.StringIO()  # fmpy prints the FMUs' log messages
        try:
            with contextlib.redirect_stdout(messages):
                signals = _fmpy_one(cfg, fmu_dir)
            res = {"status": "ok", "error": None, "signals": signals}
        except Exception as e:  # noqa: BLE001 - a failed run is a result, the campaign goes on
            res = {"status": "error", "error": f"{type(e).__name__}: {e}", "signals": {}}
        res["seconds"] = time.perf_counter() - t0
        res["messages"] = [m for m in messages.getvalue().splitlines() if m.strip()]
        out.append(res)
    return out


def run_batch(runner, configs, fmu_dir):
    if runner == "native":
        return run_native(configs, fmu_dir)
    if runner == "fmpy":
        return run_fmpy(configs, fmu_dir)
    raise ValueError(f"runner must be one of {RUNNERS}, not {runner!r}")
