"""A Dask cluster as separate processes, the way a cluster runs campaigns: a scheduler and workers started
with `dask scheduler` / `dask worker` from a virtual environment that holds only the ims-fmu-tools wheel, in a
directory of their own, with a clean environment (no checkout on any path, no PYTHONPATH, no IMS_RUNNER).
Used by tests/python/test_cluster.py and tools/bench_campaign.py; every process is ended by its own pid.
"""

import os
import pathlib
import signal
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
WHEELS = ROOT / "target" / "wheels"
BUILD_WHEEL = ".venv/bin/maturin build --release --locked -o target/wheels"


def newest_wheel():
    """The newest ims-fmu-tools wheel in target/wheels; an error if there is none or it is older than the
    package's sources."""
    wheels = sorted(WHEELS.glob("ims_fmu_tools-*.whl"), key=lambda p: p.stat().st_mtime)
    if not wheels:
        raise FileNotFoundError(f"no ims-fmu-tools wheel in {WHEELS}: build it with `{BUILD_WHEEL}`")
    sources = [p for d in ("ims_batch", "ims_cosim") for p in (ROOT / "tools" / d).glob("*.py")]
    sources += list((ROOT / "tools" / "ims-runner" / "src").rglob("*.rs"))
    newest = max(sources, key=lambda p: p.stat().st_mtime)
    if newest.stat().st_mtime > wheels[-1].stat().st_mtime:
        raise RuntimeError(
            f"{wheels[-1].name} is older than {newest.relative_to(ROOT)}: rebuild it with `{BUILD_WHEEL}`"
        )
    return wheels[-1]


def wheel_env(wheel, venv):
    """A new virtual environment at `venv` with the wheel (and its dependencies) installed; its bin/."""
    venv = pathlib.Path(venv)
    subprocess.run([sys.executable, "-m", "venv", "--clear", str(venv)], check=True)
    # pip keeps this process's environment (proxies, index settings) but none of its Python paths.
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")}
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '/usr/bin:/bin')}"
    # --no-compile: half the install time; the few modules a worker imports are compiled when first imported.
    subprocess.run(
        [
            str(venv / "bin" / "python"),
            "-m",
            "pip",
            "install",
            "-q",
            "--disable-pip-version-check",
            "--no-compile",
            str(wheel),
        ],
        check=True,
        env=env,
    )
    return venv / "bin"


def clean_env(bin_dir, home, **extra):
    env = {"PATH": f"{bin_dir}{os.pathsep}/usr/bin{os.pathsep}/bin", "HOME": str(home), "LANG": "C.UTF-8"}
    env.update({k: str(v) for k, v in extra.items()})
    return env


class Cluster:
    """`dask scheduler` and `dask worker` processes (one single-threaded worker process each, no nanny, so
    that killing one loses the worker), all in `workdir`, with `bin_dir`'s environment."""

    def __init__(self, bin_dir, workdir, tls=None, env=None):
        self.bin, self.dir = pathlib.Path(bin_dir), pathlib.Path(workdir)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.tls = tls or {}  # {"ca": path, "cert": path, "key": path}
        self.extra_env = dict(env or {})
        self.procs = {}
        self.address = None

    def _tls_args(self):
        if not self.tls:
            return []
        return [
            "--tls-ca-file",
            str(self.tls["ca"]),
            "--tls-cert",
            str(self.tls["cert"]),
            "--tls-key",
            str(self.tls["key"]),
        ]

    def env(self, **extra):
        return clean_env(self.bin, self.dir / "home", **{**self.extra_env, **extra})

    def _start(self, name, args, env):
        log = open(self.dir / f"{name}.log", "wb")
        p = subprocess.Popen(
            args,
            cwd=self.dir,
            env=env,
            stdout=log,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
        )
        self.procs[name] = p
        return p

    def log(self, name):
        return (self.dir / f"{name}.log").read_text(errors="replace")

    def _wait_log(self, name, needle, timeout):
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            if needle in self.log(name):
                return
            if self.procs[name].poll() is not None:
                raise RuntimeError(f"{name} exited with {self.procs[name].returncode}:\n{self.log(name)[-3000:]}")
            time.sleep(0.1)
        raise TimeoutError(f"{name}: no '{needle}' after {timeout} s:\n{self.log(name)[-3000:]}")

    def start_scheduler(self, timeout=60):
        sfile = self.dir / "scheduler.json"
        sfile.unlink(missing_ok=True)
        proto = ["--protocol", "tls"] if self.tls else []
        self._start(
            "scheduler",
            [
                str(self.bin / "dask"),
                "scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--no-dashboard",
                "--scheduler-file",
                str(sfile),
            ]
            + proto
            + self._tls_args(),
            self.env(),
        )
        self._wait_log("scheduler", "Scheduler at:", timeout)
        import json

        t0 = time.monotonic()
        while not sfile.exists() and time.monotonic() - t0 < timeout:
            time.sleep(0.05)
        self.address = json.loads(sfile.read_text())["address"]
        return self.address

    def add_worker(self, name, timeout=60, **env):
        self._start(
            name,
            [
                str(self.bin / "dask"),
                "worker",
                self.address,
                "--nthreads",
                "1",
                "--no-nanny",
                "--no-dashboard",
                "--name",
                name,
            ]
            + self._tls_args(),
            self.env(**env),
        )
        self._wait_log(name, "Registered to:", timeout)
        return self.procs[name]

    def kill(self, name):
        """SIGKILL to the process and everything it started (its runner): a machine lost, no goodbye."""
        p = self.procs[name]
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
        p.wait()

    def close(self):
        for name in list(self.procs)[::-1]:
            p = self.procs[name]
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)
                    p.wait()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
