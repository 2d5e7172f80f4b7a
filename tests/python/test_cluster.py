"""Campaigns on a Dask cluster as a cluster runs them (docs/campaigns.md, "Running on a cluster").

A scheduler and two workers are separate `dask` processes started in another directory from a virtual
environment that holds only the ims-fmu-tools wheel (target/wheels, built by scripts/test.sh): no checkout on
any path, no target/, no Rust toolchain. The campaign is submitted with the wheel's `ims-campaign --scheduler`
and must give the LocalCluster's table bit for bit; the FMUs reach the workers only as the campaign's
content-addressed bundle. Then a worker is killed while it holds tasks (every run still in the table exactly
once, the log says tasks were retried), a run that crashes its runner process is a row with status = error
while the worker goes on, and a TLS scheduler with self-made certificates refuses a client without them.
"""

import hashlib
import json
import shutil
import socket
import ssl
import subprocess
import time

import cluster_procs as CP
import psutil
import pyarrow.parquet as pq
import pytest
from conftest import FMU_DIR
from external import require

from ims_batch import campaign as C
from ims_batch import fmus
from ims_batch import spec as S

# 240 Case 3 runs (1.5 s, 300 steps each) with a drawn plant mass and a noisy sensor: a few seconds on two
# workers, long enough to lose one of them mid-campaign.
SPEC = """
metrics = ["rms_e_mm", "max_abs_e_mm", "P_max_MPa", "P_min_MPa", "fault_samples", "F_hat_final_N"]
[experiment]
case = 3
master = "gauss-seidel"
stop = 1.5
runs = 240
seed = 7
[plant]
m = { uniform = [350.0, 450.0] }
beta_e = { normal = [0.8e9, 0.05e9] }
[sensor]
x_quant = 1e-6
x_noise = 2e-6
p_noise = 0.02e6
"""
BATCH = 6


@pytest.fixture(scope="module")
def env_bin(tmp_path_factory):
    try:
        wheel = CP.newest_wheel()
    except (FileNotFoundError, RuntimeError) as e:
        pytest.fail(str(e))
    return CP.wheel_env(wheel, tmp_path_factory.mktemp("wheel-env") / "venv")


@pytest.fixture(scope="module")
def client_dir(tmp_path_factory):
    """The submitting side: a directory with the spec and a copy of the FMUs, outside the checkout."""
    d = tmp_path_factory.mktemp("client")
    for name in fmus.NAMES:
        shutil.copy(FMU_DIR / name, d / name)
    (d / "spec.toml").write_text(SPEC)
    return d


@pytest.fixture(scope="module")
def local_table(tmp_path_factory):
    """The same spec on this checkout's LocalCluster of two workers: the reference table."""
    out = tmp_path_factory.mktemp("local")
    C.execute(
        S.parse(SPEC, FMU_DIR), out, workers=2, fmu_dir=FMU_DIR, batch_size=BATCH, progress=False, log=lambda *_: None
    )
    return pq.read_table(out / "runs.parquet")


def campaign(env_bin, client_dir, out, *args, env=None, timeout=300):
    """`ims-campaign` of the wheel, run in the client directory; (exit status, its output)."""
    cmd = [
        str(env_bin / "ims-campaign"),
        "spec.toml",
        "--out",
        str(out),
        "--fmu-dir",
        ".",
        "--no-progress",
        "--batch",
        str(BATCH),
        *args,
    ]
    r = subprocess.run(
        cmd,
        cwd=client_dir,
        env=CP.clean_env(env_bin, client_dir, **(env or {})),
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    return r.returncode, r.stdout + r.stderr


@pytest.fixture(scope="module")
def cluster(env_bin, tmp_path_factory):
    d = tmp_path_factory.mktemp("cluster")
    with CP.Cluster(env_bin, d) as c:
        c.start_scheduler()
        for i in (1, 2):
            c.add_worker(f"w{i}", IMS_FMU_CACHE=d / f"cache-w{i}")  # one FMU cache per "machine"
        yield c


def test_campaign_through_an_external_scheduler_equals_the_local_cluster(
    cluster, env_bin, client_dir, local_table, tmp_path
):
    status, log = campaign(env_bin, client_dir, tmp_path / "out", "--scheduler", cluster.address)
    assert status == 0, log
    assert f"on 2 worker(s) at {cluster.address}" in log
    table = pq.read_table(tmp_path / "out" / "runs.parquet")
    assert table.column("status").to_pylist() == ["ok"] * 240, log
    assert table.equals(local_table, check_metadata=True)
    # The workers ran the wheel's own runner on FMUs from their cache, written from the campaign's bundle.
    key = fmus.bundle(FMU_DIR)["key"]
    cached = [cluster.dir / f"cache-w{i}" / key for i in (1, 2)]
    assert any(d.is_dir() for d in cached)
    for d in cached:
        if d.is_dir():
            for name in fmus.NAMES:
                assert (
                    hashlib.sha256((d / name).read_bytes()).digest()
                    == hashlib.sha256((FMU_DIR / name).read_bytes()).digest()
                )
    runners = [c.exe() for w in ("w1", "w2") for c in psutil.Process(cluster.procs[w].pid).children()]
    assert runners and set(runners) == {str(env_bin / "ims-runner")}, runners


def test_a_worker_lost_mid_campaign_costs_no_run(cluster, env_bin, client_dir, local_table, tmp_path):
    out = tmp_path / "out"
    cmd = [
        str(env_bin / "ims-campaign"),
        "spec.toml",
        "--out",
        str(out),
        "--fmu-dir",
        ".",
        "--no-progress",
        "--batch",
        str(BATCH),
        "--scheduler",
        cluster.address,
    ]
    p = subprocess.Popen(
        cmd,
        cwd=client_dir,
        env=CP.clean_env(env_bin, client_dir),
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    # Kill worker 2 once it is running a batch (its runner process is busy): it holds tasks.
    w2 = psutil.Process(cluster.procs["w2"].pid)
    t0 = time.monotonic()

    def busy():
        try:
            return any(c.cpu_percent(interval=0.05) > 0 for c in w2.children())
        except psutil.NoSuchProcess:
            return False

    while time.monotonic() - t0 < 60 and p.poll() is None and not busy():
        pass
    assert p.poll() is None, "the campaign ended before worker 2 got a task: make it longer"
    cluster.kill("w2")
    log, _ = p.communicate(timeout=300)
    assert p.returncode == 0, log
    assert "lost while it held" in log and "retried" in log, log
    info = json.loads((out / "campaign.json").read_text())
    assert info["workers_lost"] == 1 and info["tasks_retried"] >= 1
    table = pq.read_table(out / "runs.parquet")
    assert table.column("run").to_pylist() == list(range(240))
    assert table.equals(local_table, check_metadata=True)


# A runner that crashes like an FMU dereferencing a bad pointer: it forwards the protocol to the wheel's
# ims-runner, but dies of SIGSEGV on a request with a run whose plant mass is 333 kg.
CRASHER = """
import json, os, signal, subprocess, sys
real = subprocess.Popen([os.environ["IMS_RUNNER_REAL"]] + sys.argv[1:], stdin=subprocess.PIPE,
                        stdout=subprocess.PIPE)
out = sys.stdout.buffer
for line in sys.stdin.buffer:
    if any(r.get("plant", {}).get("m") == 333.0 for r in json.loads(line)["runs"]):
        os.kill(os.getpid(), signal.SIGSEGV)
    real.stdin.write(line)
    real.stdin.flush()
    reply = real.stdout.readline()
    resp = json.loads(reply)
    n = sum(k for r in resp.get("results", []) for _, k in r.get("signals", []))
    out.write(reply + real.stdout.read(8 * n))
    out.flush()
"""


def test_a_run_that_crashes_its_runner_is_an_error_row_and_the_worker_goes_on(env_bin, tmp_path):
    d = tmp_path / "client"
    d.mkdir()
    for name in fmus.NAMES:
        shutil.copy(FMU_DIR / name, d / name)
    (d / "spec.toml").write_text(
        SPEC.replace("runs = 240", "runs = 3").replace(
            "m = { uniform = [350.0, 450.0] }", "m = { values = [400.0, 333.0, 420.0] }"
        )
    )
    crasher = tmp_path / "crashing-runner"
    crasher.write_text(f"#!{env_bin / 'python'}\n{CRASHER}")
    crasher.chmod(0o755)
    status, log = campaign(
        env_bin,
        d,
        tmp_path / "out",
        "--workers",
        "1",
        env={"IMS_RUNNER": crasher, "IMS_RUNNER_REAL": env_bin / "ims-runner"},
    )
    assert status == 0, log
    rows = pq.read_table(tmp_path / "out" / "runs.parquet").to_pylist()
    assert [r["run"] for r in rows] == list(range(9))
    for r in rows:
        if r["plant.m"] == 333.0:
            assert r["status"] == "error" and "ims-runner exited with status -11" in r["error"], r
            assert r["rms_e_mm"] is None
        else:
            assert r["status"] == "ok" and r["error"] == "", r
    info = json.loads((tmp_path / "out" / "campaign.json").read_text())
    assert info["workers"] == 1 and info["workers_lost"] == 0 and info["failed"] == 3


def make_certificates(d):
    """A CA and one certificate for 127.0.0.1 signed by it (openssl), shared by scheduler, worker, client."""

    def ssl(*args):
        subprocess.run([require("openssl"), *args], cwd=d, check=True, capture_output=True)

    ssl(
        "req",
        "-x509",
        "-newkey",
        "rsa:2048",
        "-nodes",
        "-keyout",
        "ca.key",
        "-out",
        "ca.pem",
        "-days",
        "2",
        "-subj",
        "/CN=ims-fmu test CA",
    )
    ssl("req", "-newkey", "rsa:2048", "-nodes", "-keyout", "node.key", "-out", "node.csr", "-subj", "/CN=127.0.0.1")
    (d / "san.ext").write_text("subjectAltName=IP:127.0.0.1\n")
    ssl(
        "x509",
        "-req",
        "-in",
        "node.csr",
        "-CA",
        "ca.pem",
        "-CAkey",
        "ca.key",
        "-CAcreateserial",
        "-out",
        "node.pem",
        "-days",
        "2",
        "-extfile",
        "san.ext",
    )
    return {"ca": d / "ca.pem", "cert": d / "node.pem", "key": d / "node.key"}


def test_a_tls_scheduler_with_self_made_certificates(env_bin, client_dir, local_table, tmp_path):
    require("openssl")
    certs = make_certificates(tmp_path)
    with CP.Cluster(env_bin, tmp_path / "cluster", tls=certs) as c:
        address = c.start_scheduler()
        assert address.startswith("tls://127.0.0.1:")
        c.add_worker("w1")
        tls = ["--tls-ca-file", str(certs["ca"]), "--tls-cert", str(certs["cert"]), "--tls-key", str(certs["key"])]
        status, log = campaign(env_bin, client_dir, tmp_path / "out", "--scheduler", address, *tls)
        assert status == 0, log
        assert pq.read_table(tmp_path / "out" / "runs.parquet").equals(local_table, check_metadata=True)
        # Without the --tls-* options the campaign does not get in.
        status, log = campaign(
            env_bin,
            client_dir,
            tmp_path / "refused",
            "--scheduler",
            address,
            env={"DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT": "3s"},
            timeout=120,
        )
        assert status != 0 and not (tmp_path / "refused" / "runs.parquet").exists(), log
        # The scheduler itself refuses a TLS client that trusts the CA but has no certificate of its own, and
        # keeps the connection of one that has.
        host, port = address.removeprefix("tls://").rsplit(":", 1)
        assert tls_handshake(host, int(port), certs["ca"]) == "refused"
        assert tls_handshake(host, int(port), certs["ca"], (certs["cert"], certs["key"])) == "open"


def tls_handshake(host, port, ca, client_cert=None):
    """'refused' if the server ends the TLS session (no client certificate), 'open' if it keeps it."""
    ctx = ssl.create_default_context(cafile=str(ca))
    ctx.check_hostname = False
    if client_cert:
        ctx.load_cert_chain(str(client_cert[0]), str(client_cert[1]))
    with socket.create_connection((host, port), timeout=5) as raw:
        try:
            with ctx.wrap_socket(raw) as t:
                t.settimeout(3.0)  # a refusal arrives at once; an open session stays silent
                return "refused" if t.recv(1) == b"" else "open"
        except (ssl.SSLError, ConnectionResetError):
            return "refused"
        except (socket.timeout, TimeoutError):
            return "open"
