"""Conformance of every packaged FMU: fmpy validation, exported symbols, shared-library dependencies,
GUID, capability flags, state replay, reset, many instances and threads."""

import pathlib
import re
import subprocess
import sys
import threading
import zipfile

import pytest
from conftest import FMU_DIR, ROOT
from external import require
from fmpy import extract
from fmpy.validation import validate_fmu
from fmu_util import Slave

FMUS = ["ImsScenario", "ImsPlant", "ImsController"]

COMMON = """GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment
EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger GetBoolean GetString
SetReal SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate SerializedFMUstateSize
SerializeFMUstate DeSerializeFMUstate GetDirectionalDerivative""".split()
COSIM = """SetRealInputDerivatives GetRealOutputDerivatives DoStep CancelStep GetStatus GetRealStatus
GetIntegerStatus GetBooleanStatus GetStringStatus""".split()
MODEL_EXCHANGE = """EnterEventMode NewDiscreteStates EnterContinuousTimeMode CompletedIntegratorStep SetTime
SetContinuousStates GetEventIndicators GetContinuousStates GetDerivatives GetNominalsOfContinuousStates""".split()


def packaged():
    return [f for f in FMUS if (FMU_DIR / f"{f}.fmu").exists()]


def path_of(ident):
    p = FMU_DIR / f"{ident}.fmu"
    if not p.exists():
        pytest.fail(f"{p} is missing: build it with `cargo run --release -p fmu-build`")
    return p


@pytest.fixture(params=FMUS)
def fmu(request):
    return path_of(request.param)


def test_validation_reports_no_problem(fmu):
    assert validate_fmu(str(fmu)) == []


def _without_stamp(xml):
    """The packaged description less its build stamp (the commit in generationTool and
    generationDateAndTime): what the committed golden copy holds."""
    xml = re.sub(r' generationDateAndTime="[^"]*"', "", xml, count=1)
    return re.sub(r'(generationTool="[^"(]*) \(commit [0-9a-f]+(-dirty)?\)"', r'\1"', xml, count=1)


def test_archive_layout_and_committed_description(fmu):
    ident = fmu.stem
    with zipfile.ZipFile(fmu) as z:
        names = z.namelist()
        xml = z.read("modelDescription.xml").decode()
        license_text = z.read("documentation/licenses/license.txt").decode()
    binaries = [n for n in names if n.startswith("binaries/")]
    third_party = [n for n in names if n.startswith("documentation/licenses/third-party")]
    assert names == [
        "modelDescription.xml",
        *binaries,
        "documentation/index.html",
        "documentation/licenses/license.txt",
        *third_party,
    ]
    platforms = sorted({b.split("/")[1] for b in binaries})
    assert third_party == ["documentation/licenses/third-party.txt"] or sorted(third_party) == sorted(
        f"documentation/licenses/third-party-{p}.txt" for p in platforms
    )
    assert f"binaries/linux64/{ident}.so" in binaries
    assert set(binaries) <= {
        f"binaries/linux64/{ident}.so",
        f"binaries/win64/{ident}.dll",
        f"binaries/aarch64-linux/{ident}.so",
    }
    committed = (ROOT / "modelDescription" / f"{ident}.xml").read_text()
    assert _without_stamp(xml) == committed, "the committed modelDescription is stale"
    assert license_text == (ROOT / "LICENSE").read_text()


def test_description_is_stamped_with_the_commit_and_its_date(fmu):
    with zipfile.ZipFile(fmu) as z:
        xml = z.read("modelDescription.xml").decode()
    head = subprocess.run(
        [require("git"), "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout
    date = subprocess.run(
        [require("git"), "log", "-1", "--format=%cd", "--date=format-local:%Y-%m-%dT%H:%M:%SZ"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
        env={"TZ": "UTC", "PATH": "/usr/bin:/bin"},
    ).stdout
    m = re.search(r'generationTool="ims-fmu fmu-build ([0-9.]+) \(commit ([0-9a-f]{40})(-dirty)?\)"', xml)
    assert m, "generationTool lacks the version or the commit"
    assert m.group(2) == head.strip(), "packaged from another commit: rebuild with `cargo run --release -p fmu-build`"
    assert f'generationDateAndTime="{date.strip()}"' in xml
    for attr in ("author=", "copyright=", 'license="MIT"'):
        assert attr in xml


def test_fmpy_simulate_with_no_options_runs_without_a_warning(fmu, tmp_path):
    """`fmpy simulate X.fmu`, as an integrator first tries it: exit 0, no warning nor error in its output."""
    fmpy_cli = pathlib.Path(sys.executable).with_name("fmpy")
    r = subprocess.run([str(fmpy_cli), "simulate", str(fmu)], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    text = (r.stdout + r.stderr).lower()
    assert "warning" not in text and "error" not in text, r.stdout + r.stderr


def test_sha256sums_match_the_released_files():
    r = subprocess.run([require("sha256sum"), "-c", "SHA256SUMS"], cwd=FMU_DIR, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    listed = {line.split()[1] for line in (FMU_DIR / "SHA256SUMS").read_text().splitlines()}
    assert {f"{f}.fmu" for f in FMUS} | {"ImsClosedLoop.ssp"} <= listed


def _library(fmu, tmp_path):
    with zipfile.ZipFile(fmu) as z:
        z.extractall(tmp_path)
    return tmp_path / "binaries" / "linux64" / f"{fmu.stem}.so"


def test_every_fmi2_function_is_exported(fmu, tmp_path):
    so = _library(fmu, tmp_path)
    out = subprocess.run(
        [require("nm"), "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True
    ).stdout
    exported = {line.split()[-1] for line in out.splitlines() if " T " in line}
    missing = [f"fmi2{n}" for n in COMMON + COSIM + MODEL_EXCHANGE if f"fmi2{n}" not in exported]
    assert missing == []


def test_ldd_finds_every_dependency(fmu, tmp_path):
    so = _library(fmu, tmp_path)
    out = subprocess.run([require("ldd"), str(so)], capture_output=True, text=True, check=True).stdout
    assert "not found" not in out
    libs = {line.split()[0] for line in out.splitlines() if line.strip()}
    allowed = (
        "linux-vdso",
        "libc.so",
        "libm.so",
        "libgcc_s.so",
        "ld-linux",
        "/lib64/ld-linux",
        "libpthread.so",
        "libdl.so",
        "librt.so",
    )
    assert all(any(lib.startswith(a) for a in allowed) for lib in libs), libs


def test_wrong_guid_is_refused(fmu):
    from fmpy import read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(fmu))
    d = extract(str(fmu))
    slave = FMU2Slave(
        guid="{00000000-0000-0000-0000-000000000000}",
        unzipDirectory=d,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="x",
    )
    with pytest.raises(Exception):
        slave.instantiate()


def test_capability_flags_are_honest(fmu):
    from fmpy import read_model_description

    cs = read_model_description(str(fmu)).coSimulation
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    assert not cs.needsExecutionTool
    assert not cs.providesDirectionalDerivative


def _outputs(slave):
    return [v.name for v in slave.md.modelVariables if v.causality == "output"]


def _drive(slave, n, t0, h, inputs):
    """Steps n times, setting inputs(k) first; returns the outputs after each step, as bit patterns."""
    outs = _outputs(slave)
    rows = []
    t = t0
    for k in range(n):
        for name, value in inputs(k).items():
            slave.set(**{name: value})
        slave.fmu.doStep(t, h)
        t += h
        rows.append(
            [float(x).hex() for x in slave.fmu.getReal([slave.vr(o) for o in outs if slave.vars[o].type == "Real"])]
        )
    return rows, t


def _inputs_for(ident):
    import math

    if ident == "ImsPlant":
        return lambda k: {"u_v1": 0.3 * math.sin(0.05 * k), "u_v2": -0.3 * math.sin(0.05 * k), "F_ext": -5e3}
    if ident == "ImsController":
        return lambda k: {"x": 0.1 + 1e-4 * k, "x_dot": 0.02, "P1": 5e6, "P2": 3e6, "x_d": 0.1 + 2e-4 * k}
    return lambda k: {}


def _params_for(ident):
    return {"case": 1} if ident == "ImsScenario" else {}


def test_state_replay_is_bit_identical(fmu):
    ident = fmu.stem
    s = Slave(fmu)
    s.init(**_params_for(ident))
    inputs = _inputs_for(ident)
    _, t = _drive(s, 300, 0.0, 0.005, inputs)
    state = s.fmu.getFMUState()
    blob = s.fmu.serializeFMUState(state)
    first, _ = _drive(s, 300, t, 0.005, lambda k: inputs(k + 300))
    s.fmu.setFMUState(state)
    again, _ = _drive(s, 300, t, 0.005, lambda k: inputs(k + 300))
    assert again == first
    other = Slave(fmu, name="other")
    other.init(**_params_for(ident))
    other.fmu.setFMUState(other.fmu.deserializeFMUState(blob))
    third, _ = _drive(other, 300, t, 0.005, lambda k: inputs(k + 300))
    assert third == first
    with pytest.raises(Exception):
        other.fmu.deserializeFMUState(blob[:-3])
    s.fmu.freeFMUState(state)
    s.close()
    other.close()


def test_reset_returns_to_the_start(fmu):
    ident = fmu.stem
    s = Slave(fmu)
    s.init(**_params_for(ident))
    first, _ = _drive(s, 200, 0.0, 0.005, _inputs_for(ident))
    s.fmu.reset()
    s.init(**_params_for(ident))
    again, _ = _drive(s, 200, 0.0, 0.005, _inputs_for(ident))
    assert again == first
    s.close()


def test_thousand_instantiate_free_cycles(fmu):
    d = extract(str(fmu))
    for i in range(1000):
        s = Slave(fmu, name=f"i{i}", unzipdir=d)
        if i % 250 == 0:
            s.init(**_params_for(fmu.stem))
            s.fmu.doStep(0.0, 0.005)
        s.fmu.freeInstance()


def test_concurrent_instances_on_threads(fmu):
    ident = fmu.stem
    ref = Slave(fmu)
    ref.init(**_params_for(ident))
    expected, _ = _drive(ref, 400, 0.0, 0.005, _inputs_for(ident))
    ref.close()
    d = extract(str(fmu))
    results = {}

    def work(i):
        s = Slave(fmu, name=f"t{i}", unzipdir=d)
        s.init(**_params_for(ident))
        results[i], _ = _drive(s, 400, 0.0, 0.005, _inputs_for(ident))
        s.fmu.freeInstance()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(results[i] == expected for i in range(4))


def test_fmpy_simulate_fmu_runs_the_default_experiment(fmu):
    """fmpy's own master loop (its simulate_fmu), with the FMU's DefaultExperiment and start values."""
    import math

    from fmpy import simulate_fmu

    ident = fmu.stem
    result = simulate_fmu(str(fmu), start_values=_params_for(ident), validate=True)
    assert len(result) > 500
    from fmpy import read_model_description

    assert float(result["time"][-1]) == pytest.approx(
        float(read_model_description(str(fmu)).defaultExperiment.stopTime)
    )
    for name in result.dtype.names:
        assert all(math.isfinite(float(x)) for x in result[name]), name
