"""The figure of what the valves can deliver against what the open quadrant rows need
(tools/evidence_figure.py) shows the bounds that docs/robustness.md states, from the plant's equations."""

import math
import re

import evidence_figure as ev
import pytest
from conftest import ROOT


def _documented_step_bounds():
    """{pulling step [kN]: (Gauss-Seidel, Jacobi) chamber-1 pressure at rest [MPa]} from docs/robustness.md."""
    text = (ROOT / "docs" / "robustness.md").read_text()
    section = text.split("### What is out of reach, and why", 1)[1]
    rows = {}
    for m in re.finditer(r"^\| \+(\d+) kN \| (?:P1 >= )?([\d.]+) MPa [^|]*\| ([\d.]+) MPa", section, re.M):
        rows[int(m.group(1))] = (float(m.group(2)), float(m.group(3)))
    return rows


def test_the_figure_shows_the_documented_bounds(tmp_path):
    rows = ev.evidence(tmp_path / "evidence.csv")
    step = {round(f): (gs, j) for f, gs, j in rows["step_p1_rest"]}
    documented = _documented_step_bounds()
    assert sorted(documented) == [8, 16, 32]
    for f, (gs, j) in documented.items():
        assert step[f] == pytest.approx((gs, j), abs=1e-9), f"+{f} kN"
    # The bound rises with the step and is always higher for the longer blind window.
    p_gs = [gs for _, gs, _ in rows["step_p1_rest"]]
    assert p_gs == sorted(p_gs) and all(j > gs for _, gs, j in rows["step_p1_rest"])
    # Retracting at the planner's 0.5 m/s against +32 kN: the closed form with the plant's defaults (bore 90
    # mm, rod 64.8 mm, Pt 0.3 MPa, kv1 1.78e-6 m^3/(s Pa^0.5), b 2000 N s/m, Ps 20 MPa) needs 18.0 MPa, 0.9 Ps.
    a1 = math.pi / 4 * 0.090**2
    a2 = a1 - math.pi / 4 * 0.0648**2
    v, p32, _ = rows["retract_p2"][-1]
    p1 = 0.3e6 + (a1 * v / 1.78e-6) ** 2
    assert v == pytest.approx(0.5)
    assert p32 == pytest.approx((p1 * a1 + 32e3 + 2000.0 * v) / a2 / 1e6, rel=1e-12)
    assert rows["p2_ceiling"] == [pytest.approx((0.5, 18.0, 18.0), rel=1e-12)]
    assert p32 == pytest.approx(18.0, abs=0.05)
    assert rows["held_at_rest"] == [pytest.approx((0.0, 1.5, 1.5), rel=1e-12)]
    assert rows["rest_ceiling"][0][1] == pytest.approx(18.0 * a2 / a1, rel=1e-12)
    assert ev.plot(rows, tmp_path / "out_of_reach.png").stat().st_size > 5_000
