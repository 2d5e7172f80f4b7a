"""SSP parameter sets (.ssv, SSP 1.0 SystemStructureParameterValues) as {name: value} dicts, e.g. the
ImsScenario.ssv, ImsController.ssv and ImsPlant.ssv that `fmu-build parameter-set` writes."""

import pathlib
import xml.etree.ElementTree as ET

NS = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"


def read_ssv(path):
    """{parameter name: float, int or bool} of the .ssv file at `path`."""
    root = ET.parse(str(path)).getroot()
    if root.tag != f"{NS}ParameterSet":
        raise ValueError(f"{path}: not an SSP 1.0 parameter set (root element {root.tag})")
    out = {}
    for p in root.iter(f"{NS}Parameter"):
        typed = [e for e in p if e.tag.startswith(NS)]
        if len(typed) != 1:
            raise ValueError(f"{path}: parameter {p.get('name')!r} has no single typed value")
        kind, value = typed[0].tag[len(NS) :], typed[0].get("value")
        if kind == "Real":
            out[p.get("name")] = float(value)
        elif kind == "Integer":
            out[p.get("name")] = int(value)
        elif kind == "Boolean":
            out[p.get("name")] = value in ("true", "1")
        else:
            raise ValueError(f"{path}: parameter {p.get('name')!r} has type {kind}, which the FMUs do not use")
    return out


def parameters(spec):
    """Parameter values from None, a dict, a path to an .ssv file, or a list of those (later ones win)."""
    if spec is None:
        return {}
    if isinstance(spec, dict):
        return dict(spec)
    if isinstance(spec, (str, pathlib.Path)):
        return read_ssv(spec)
    out = {}
    for s in spec:
        out.update(parameters(s))
    return out
