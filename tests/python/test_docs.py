"""Documents that state facts about the packaged FMUs agree with them."""

import re
import xml.etree.ElementTree as ET
import zipfile

import pytest
from conftest import FMU_DIR, ROOT
from fmpy import read_model_description


def _default_experiments_table():
    text = (ROOT / "docs" / "cases.md").read_text()
    section = text.split("## Default experiments", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for line in section.splitlines():
        m = re.match(r"\| (Ims\w+(?:\.ssp)?) \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|", line)
        if m:
            rows[m.group(1)] = tuple(float(x) for x in m.groups()[1:])
    return rows


@pytest.mark.parametrize("ident", ["ImsScenario", "ImsPlant", "ImsController"])
def test_cases_doc_states_each_fmus_default_experiment(ident):
    exp = read_model_description(str(FMU_DIR / f"{ident}.fmu")).defaultExperiment
    assert _default_experiments_table()[ident] == tuple(float(x) for x in (exp.startTime, exp.stopTime, exp.stepSize))


def test_cases_doc_states_the_ssps_default_experiment():
    with zipfile.ZipFile(FMU_DIR / "ImsClosedLoop.ssp") as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    exp = root.find("{http://ssp-standard.org/SSP1/SystemStructureDescription}DefaultExperiment")
    step = next(e for e in exp.iter() if e.tag.endswith("FixedStepAlgorithm"))
    assert _default_experiments_table()["ImsClosedLoop.ssp"] == (
        float(exp.get("startTime")),
        float(exp.get("stopTime")),
        float(step.get("baseStepSize")),
    )


@pytest.mark.parametrize("ident", ["ImsScenario", "ImsPlant", "ImsController"])
def test_every_input_and_output_has_a_unit_and_every_pressure_says_absolute_or_difference(ident):
    md = read_model_description(str(FMU_DIR / f"{ident}.fmu"))
    for v in md.modelVariables:
        if v.type == "Real" and v.causality in ("input", "output"):
            assert v.unit, f"{ident}.{v.name} has no unit"
        if v.type == "Real" and v.unit == "Pa" and not v.name.startswith("theta"):
            d = v.description or ""
            assert "absolute" in d or "difference" in d or "modulus" in d, f"{ident}.{v.name}: {d}"


IDS = ["ImsScenario", "ImsPlant", "ImsController"]
SCALE = {None: 1.0, "": 1.0, "s": 1.0, "ms": 1e-3, "m": 1.0, "mm": 1e-3, "bar": 1e5, "MPa": 1e6, "kN": 1e3, "N": 1.0}


def _starts():
    """{variable name: start value} over the three packaged FMUs (names that differ in value are dropped)."""
    out, clash = {}, set()
    for ident in IDS:
        for v in read_model_description(str(FMU_DIR / f"{ident}.fmu")).modelVariables:
            if v.start is None:
                continue
            value = float(v.start) if v.type in ("Real", "Integer") else v.start
            if v.name in out and out[v.name] != value:
                clash.add(v.name)
            out[v.name] = value
    return {k: v for k, v in out.items() if k not in clash}


def _index_html(ident):
    with zipfile.ZipFile(FMU_DIR / f"{ident}.fmu") as z:
        return z.read("documentation/index.html").decode()


def _doc_texts():
    texts = {p.name: p.read_text() for p in (ROOT / "docs").glob("*.md") if p.name != "parameters.md"}
    for ident in IDS:
        texts[f"{ident} index.html"] = re.sub(r"<[^>]+>", "", _index_html(ident))
    return texts


# `structure = 3` (the default) | `T_s` = 5 ms by default | `case` = 1 (default)
QUOTED_DEFAULT = re.compile(
    r"`(\w+)(?:`\s*=\s*|\s*=\s*)([-+]?[\d.]+(?:e[-+]?\d+)?)\s*(ms|s|mm|m|bar|MPa|kN|N)?`?\s*"
    r"(?:\((?:the )?default\)|by default)"
)


def test_defaults_quoted_in_the_docs_are_the_fmus_defaults():
    starts = _starts()
    found = []
    for doc, text in _doc_texts().items():
        for m in QUOTED_DEFAULT.finditer(text):
            name, value, unit = m.group(1), float(m.group(2)), m.group(3)
            if name in starts:
                found.append((doc, name))
                assert value * SCALE[unit] == pytest.approx(starts[name], rel=1e-12), (doc, m.group(0), starts[name])
    assert any(n == "structure" for _, n in found), found


@pytest.mark.parametrize("ident", IDS)
def test_index_html_lists_every_variable_with_its_modeldescription_start(ident):
    html = _index_html(ident)
    rows = dict(
        re.findall(r"<tr><td><code>(\w+)</code></td><td>\w+</td><td>\w+</td><td>[^<]*</td><td>([^<]*)</td>", html)
    )
    md = read_model_description(str(FMU_DIR / f"{ident}.fmu"))
    for v in md.modelVariables:
        assert v.name in rows, f"{ident}: {v.name} missing from index.html"
        if v.start is not None and v.type in ("Real", "Integer"):
            assert float(rows[v.name]) == pytest.approx(float(v.start), rel=1e-15), (ident, v.name)


def _fault_codes_of_the_description():
    md = read_model_description(str(FMU_DIR / "ImsController.fmu"))
    (fault,) = [v for v in md.modelVariables if v.name == "fault"]
    return {int(c) for c in re.findall(r"(?:^|[;,] )(\d+) = ", fault.description)} - {0}


def test_index_html_documents_every_fault_code_with_detection_and_recovery():
    codes = _fault_codes_of_the_description()
    assert codes == set(range(1, 9)), codes
    html = _index_html("ImsController")
    rows = re.findall(r"<tr><td>(\d+)</td><td>([^<]+)</td><td>([^<]+)</td><td>([^<]+)</td></tr>", html)
    assert {int(r[0]) for r in rows} == codes
    assert all(r[2].strip() and r[3].strip() for r in rows)


def test_fault_codes_quoted_in_the_docs_exist():
    codes = _fault_codes_of_the_description()
    for doc, text in _doc_texts().items():
        for m in re.finditer(r"\bfaults? (\d+)\b", text):
            assert int(m.group(1)) in codes, (doc, m.group(0))


@pytest.mark.parametrize("ident", IDS)
def test_index_html_covers_wiring_units_and_sample_time(ident):
    html = _index_html(ident)
    for heading in ("Wiring", "Units", "Sample time", "Third-party licences"):
        assert f"<h2>{heading}</h2>" in html, (ident, heading)
    assert "absolute" in html and "101325 Pa" in html
    if ident == "ImsController":
        for wire in (
            "ImsPlant.P1</code></td><td><code>ImsController.P1",
            "ImsController.u_v1</code></td><td><code>ImsPlant.u_v1",
        ):
            assert wire in html
