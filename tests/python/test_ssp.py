"""The closed loop as an SSP package (target/fmu/ImsClosedLoop.ssp) and the datasheet command.

- SystemStructure.ssd and every SSV validate against the Modelica Association's SSP 1.0 XML schemas
  (tests/ssp/schema, BSD-2-licensed copies of the v1.0.1 release).
- libcosim (libcosimpy's CosimExecution.from_ssp_file) runs the package with the step of its default
  experiment and reproduces Case 1: the same trajectory as fmpy's Jacobi master with the same parameters
  (libcosim's fixed-step algorithm is a Jacobi master), and the paper's load-estimate claim.
- `fmu-build parameter-set` turns a datasheet into parameter sets that give both FMUs the same cylinder.
"""

import math
import subprocess
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from conftest import FMU_DIR, ROOT

SCHEMA = ROOT / "tests" / "ssp" / "schema"
SSP = FMU_DIR / "ImsClosedLoop.ssp"
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
SHARED = ["A1", "A2", "V01", "V02", "x_max", "Ps", "Pt"]


@pytest.fixture(scope="module")
def package():
    if not SSP.exists():
        pytest.fail(f"{SSP} is missing: `cargo run --release -p fmu-build` writes it")
    with zipfile.ZipFile(SSP) as z:
        return {name: z.read(name) for name in z.namelist()}


def _schema(name):
    xmlschema = pytest.importorskip("xmlschema")
    return xmlschema.XMLSchema(str(SCHEMA / name))


def _parameters(ssv_bytes):
    root = ET.fromstring(ssv_bytes)
    out = {}
    for p in root.iterfind("ssv:Parameters/ssv:Parameter", NS):
        (typed,) = list(p)
        tag = typed.tag.split("}")[1]
        out[p.get("name")] = int(typed.get("value")) if tag == "Integer" else float(typed.get("value"))
    return out


def test_package_layout(package):
    assert sorted(package) == sorted(
        ["SystemStructure.ssd"]
        + [f"resources/{i}.{e}" for i in ("ImsScenario", "ImsController", "ImsPlant") for e in ("fmu", "ssv")]
    )
    for ident in ("ImsScenario", "ImsController", "ImsPlant"):
        assert package[f"resources/{ident}.fmu"] == (FMU_DIR / f"{ident}.fmu").read_bytes()


def test_ssd_and_ssvs_validate_against_the_ssp_1_0_schemas(package):
    ssd = _schema("SystemStructureDescription.xsd")
    ssv = _schema("SystemStructureParameterValues.xsd")
    ssd.validate(package["SystemStructure.ssd"].decode())
    for name, data in package.items():
        if name.endswith(".ssv"):
            ssv.validate(data.decode())


def test_schema_validation_catches_a_broken_ssd(package):
    """The validation is real: an SSD with a connector of an unknown kind is refused."""
    import xmlschema

    broken = package["SystemStructure.ssd"].decode().replace('kind="input"', 'kind="sideways"', 1)
    with pytest.raises(xmlschema.XMLSchemaValidationError):
        _schema("SystemStructureDescription.xsd").validate(broken)


def test_ssd_wires_the_loop_and_steps_at_5_ms(package):
    root = ET.fromstring(package["SystemStructure.ssd"])
    pairs = {
        (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for c in root.iterfind(".//ssd:Connection", NS)
    }
    assert pairs == {
        ("ImsScenario", "x_d", "ImsController", "x_d"),
        ("ImsScenario", "F_ext", "ImsPlant", "F_ext"),
        ("ImsPlant", "x", "ImsController", "x"),
        ("ImsPlant", "x_dot", "ImsController", "x_dot"),
        ("ImsPlant", "P1", "ImsController", "P1"),
        ("ImsPlant", "P2", "ImsController", "P2"),
        ("ImsController", "u_v1", "ImsPlant", "u_v1"),
        ("ImsController", "u_v2", "ImsPlant", "u_v2"),
    }
    exp = root.find("ssd:DefaultExperiment", NS)
    assert float(exp.get("startTime")) == 0.0 and float(exp.get("stopTime")) == 7.0
    step = [e for e in exp.iter() if e.tag.endswith("FixedStepAlgorithm")]
    assert len(step) == 1 and float(step[0].get("baseStepSize")) == 0.005


def test_both_fmus_get_the_same_cylinder_and_valves(package):
    ctrl = _parameters(package["resources/ImsController.ssv"])
    plant = _parameters(package["resources/ImsPlant.ssv"])
    for name in SHARED + ["kv1", "kv2"]:
        assert ctrl[name] == plant[name], name
    # The plant's mass lies inside the controller's adaptation bounds of theta1 = 1/m.
    assert ctrl["theta_min_1"] <= 1.0 / plant["m"] <= ctrl["theta_max_1"]


def _libcosim_case1(tmp_path):
    cosim = pytest.importorskip("libcosimpy.CosimExecution")
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)

    ex = cosim.CosimExecution.from_ssp_file(str(SSP))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    infos = {s.name.decode(): s.index for s in ex.slave_infos()}
    vrs = {}
    for name, idx in infos.items():
        vrs[name] = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
    want = [
        ("ImsPlant", "x"),
        ("ImsPlant", "P1"),
        ("ImsPlant", "P2"),
        ("ImsController", "u_v1"),
        ("ImsController", "u_v2"),
        ("ImsController", "F_hat"),
        ("ImsScenario", "F_ext"),
    ]
    n = int(round(7.0 / 0.005))
    rows = []
    for k in range(n):
        assert ex.step(), f"libcosim step {k} failed"
        rows.append([obs.last_real_values(infos[s], [vrs[s][v]])[0] for s, v in want])
    return {f"{s}.{v}": np.array([r[i] for r in rows]) for i, (s, v) in enumerate(want)}


def test_libcosim_runs_the_package_and_reproduces_case_1(package, tmp_path):
    from ims_cosim import run

    ours = _libcosim_case1(tmp_path)
    f_hat = ours["ImsController.F_hat"]
    t = 0.005 * np.arange(1, len(f_hat) + 1)
    # The paper's claim on Case 1: F_hat settles on the -32 kN load within 1.5 s of the step at 2 s.
    settled = t >= 3.5
    assert np.all(np.abs(f_hat[settled] + 32e3) <= 0.1 * 32e3), float(np.max(np.abs(f_hat[settled] + 32e3)))
    # The same loop under fmpy's Jacobi master with the SSV's parameters. libcosim keeps time in integer
    # nanoseconds, so its communication points differ from fmpy's in the last bits: measured up to 2.4e-11
    # relative (u_v1); the tolerance is 1e-9.
    ref = run(
        case=1,
        mode=1,
        master="jacobi",
        controller=_parameters(package["resources/ImsController.ssv"]),
        plant=_parameters(package["resources/ImsPlant.ssv"]),
    )
    for key, col in [
        ("ImsPlant.x", "x"),
        ("ImsPlant.P1", "P1"),
        ("ImsController.u_v1", "u_v1"),
        ("ImsController.F_hat", "F_hat"),
    ]:
        a, b = ours[key], ref[col][1:]
        scale = float(np.max(np.abs(b)))
        assert float(np.max(np.abs(a - b))) <= 1e-9 * scale, (key, float(np.max(np.abs(a - b))) / scale)


def _fmu_build(*args):
    return subprocess.run(
        ["cargo", "run", "--release", "--locked", "-q", "-p", "fmu-build", "--", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )


DATASHEET = [
    "--bore-mm",
    "63",
    "--rod-mm",
    "36",
    "--stroke-mm",
    "500",
    "--dead-volume-head-l",
    "0.4",
    "--dead-volume-rod-l",
    "0.3",
    "--supply-bar-abs",
    "161",
    "--tank-bar-abs",
    "3",
    "--valve1-flow-lpm",
    "60",
    "--valve1-dp-bar",
    "35",
    "--valve2-flow-lpm",
    "40",
    "--valve2-dp-bar",
    "35",
    "--mass-kg",
    "150",
    "--mass-min-kg",
    "100",
    "--mass-max-kg",
    "300",
    "--load-min-n",
    "-15000",
    "--load-max-n",
    "5000",
]


def test_datasheet_command_writes_one_cylinder_for_both(tmp_path):
    r = _fmu_build("parameter-set", *DATASHEET, "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    ctrl = _parameters((tmp_path / "ImsController.ssv").read_bytes())
    plant = _parameters((tmp_path / "ImsPlant.ssv").read_bytes())
    _schema("SystemStructureParameterValues.xsd").validate(str(tmp_path / "ImsPlant.ssv"))
    assert ctrl["A1"] == plant["A1"] == pytest.approx(math.pi / 4 * 0.063**2, rel=1e-15)
    assert ctrl["A2"] == plant["A2"] == pytest.approx(math.pi / 4 * (0.063**2 - 0.036**2), rel=1e-15)
    assert ctrl["Ps"] == plant["Ps"] == 161e5 and ctrl["Pt"] == plant["Pt"] == 3e5
    assert ctrl["kv1"] == plant["kv1"] == pytest.approx(60 / 6e4 / math.sqrt(35e5), rel=1e-15)
    assert ctrl["kv2"] == plant["kv2"] == pytest.approx(40 / 6e4 / math.sqrt(35e5), rel=1e-15)
    assert plant["m"] == 150.0
    # Bounds derived from the mass and load ranges (kg, N), not typed in as 1/kg and m/s2.
    assert ctrl["theta_min_1"] == pytest.approx(1 / 300) and ctrl["theta_max_1"] == pytest.approx(1 / 100)
    assert ctrl["theta_min_3"] == pytest.approx(-150.0) and ctrl["theta_max_3"] == pytest.approx(50.0)


def test_datasheet_command_refuses_nonsense_with_the_reason(tmp_path):
    bad = list(DATASHEET)
    bad[bad.index("--rod-mm") + 1] = "70"
    r = _fmu_build("parameter-set", *bad, "--out", str(tmp_path))
    assert r.returncode != 0 and "rod" in r.stderr and "bore" in r.stderr, r.stderr
    assert not (tmp_path / "ImsPlant.ssv").exists()


SMALL = [
    "--bore-mm",
    "50",
    "--rod-mm",
    "28",
    "--stroke-mm",
    "400",
    "--dead-volume-head-l",
    "0.2",
    "--dead-volume-rod-l",
    "0.2",
    "--supply-bar-abs",
    "161",
    "--tank-bar-abs",
    "1",
    "--valve1-kv",
    "3.5e-7",
    "--valve2-kv",
    "3.5e-7",
    "--mass-kg",
    "100",
    "--mass-min-kg",
    "80",
    "--mass-max-kg",
    "150",
    "--load-min-n",
    "-10000",
    "--load-max-n",
    "10000",
    "--sample-time-ms",
    "2",
]


def test_ssp_refuses_a_paper_case_the_cylinder_cannot_run(tmp_path):
    r = _fmu_build("parameter-set", *SMALL, "--case", "1", "--out", str(tmp_path), "--ssp", str(tmp_path / "x.ssp"))
    assert r.returncode != 0
    assert "-32000 N" in r.stderr and "A1*(Ps - Pt) = 31416 N" in r.stderr, r.stderr
    assert "usable stroke [0.005, 0.395] m" in r.stderr, r.stderr
    assert not (tmp_path / "x.ssp").exists() and not (tmp_path / "ImsPlant.ssv").exists()


def test_ssp_of_your_own_move_steps_at_t_s_and_runs_case_4(tmp_path):
    ssp = tmp_path / "own.ssp"
    r = _fmu_build(
        "parameter-set",
        *SMALL,
        "--move-from-mm",
        "50",
        "--move-to-mm",
        "350",
        "--load-n",
        "-5000",
        "--out",
        str(tmp_path),
        "--ssp",
        str(ssp),
    )
    assert r.returncode == 0, r.stderr
    with zipfile.ZipFile(ssp) as z:
        ssd = ET.fromstring(z.read("SystemStructure.ssd"))
        scen = _parameters(z.read("resources/ImsScenario.ssv"))
        plant = _parameters(z.read("resources/ImsPlant.ssv"))
    step = next(e for e in ssd.iter() if e.tag.endswith("FixedStepAlgorithm"))
    assert float(step.get("baseStepSize")) == 0.002
    assert scen["case"] == 4 and scen["x_start"] == 0.05 and scen["x_end"] == 0.35 and scen["F_load"] == -5000
    assert plant["x0"] == 0.05 and plant["P2_0"] == 31e5


def test_kv_and_rated_flow_are_alternatives(tmp_path):
    both = SMALL + ["--valve1-flow-lpm", "40", "--valve1-dp-bar", "35"]
    r = _fmu_build("parameter-set", *both, "--out", str(tmp_path))
    assert r.returncode != 0 and "valve1" in r.stderr, r.stderr
