"""The robustness campaign's quick subset (tools/robustness.py --quick) through the packaged FMUs, and its
targets for C1 (docs/robustness.md).

The quick subset runs every set of the full campaign (nominal, sensing S1-S3, valve dynamics, stability
margins, under both masters) with the first 20 of the 100 Monte Carlo plants. Asserted here, each as its own
test (`test_target[<key>]`), for C1 under every master the set uses:
  - every per-run target of the nominal, sensing, valve-dynamics and stability-margin sets, unchanged;
  - the Monte Carlo targets on 20 plants: those about every plant (pressure, faults, limit cycles) as they
    are, the "95 of 100 plants" ones at the same share (19 of 20), p95 and worst of the RMS on the 20.
C2 and mode 4 are reported in the table, not asserted. A run that cannot run (a parameter or mode the
packaged FMUs lack) fails its targets and `test_every_run_runs`.
"""

import os
import sys

import pytest

from ims_batch import robustness as R
from ims_cosim import robust_metrics as RM


def _target_keys():
    """Every target row of the quick subset, known from its configurations alone."""
    fake = [{"config": c, "status": "error", "error": "", "metrics": None} for c in R.campaign(quick=True)]
    return [r.key for r in RM.evaluate(fake) if r.passed]


KEYS = _target_keys()


@pytest.fixture(scope="session")
def quick(controller_fmu, tmp_path_factory):
    out = tmp_path_factory.mktemp("robustness")
    return R.execute(
        quick=True, out=out, workers=os.cpu_count(), progress=False, log=lambda m: print(m, file=sys.stderr)
    ), out


def test_every_run_runs(quick):
    o, _ = quick
    errors = {R.label(r["config"]): r["error"] for r in o.errors}
    assert not errors, f"{len(errors)} runs failed:\n" + "\n".join(f"{k}: {v}" for k, v in list(errors.items())[:20])


def _param(key):
    """A target; one the sets document as not met (not_met) is an expected failure, strict: the test
    fails once the target is met, so that the documentation is brought up to date."""
    if key in RM.NOT_MET:
        return pytest.param(key, marks=pytest.mark.xfail(reason=RM.NOT_MET[key], strict=True))
    return key


def test_every_documented_exception_is_a_target():
    assert set(RM.NOT_MET) <= set(KEYS), set(RM.NOT_MET) - set(KEYS)


@pytest.mark.parametrize("key", [_param(k) for k in KEYS])
def test_target(quick, key):
    o, _ = quick
    (r,) = [r for r in o.rows if r.key == key]
    cells = ", ".join(
        f"{RM.MASTER_TAG[ma]} {dict(RM.CTRLS)[mo]} {RM.fmt(v, r.unit)}" for (mo, ma), v in sorted(r.values.items())
    )
    assert not r.failed, f"{r.metric} ({r.unit}) target {r.target}: {cells}"


def test_outputs_written(quick):
    o, out = quick
    assert (out / "runs.csv").read_text().count("\n") == len(o.records) + 1
    assert (out / "mc_plants.csv").read_text().count("\n") == R.MC_PLANTS_QUICK + 1
    names = {p.name for p in o.figures}
    assert {
        "nominal_case1.png",
        "sensing_S1.png",
        "sensing_S2.png",
        "sensing_S3.png",
        "mc_histograms.png",
        "mc_worst_case1.png",
        "mc_worst_case3.png",
        "valve_tau20ms.png",
        "margins_soft400.png",
        "margins_soft600.png",
    } <= names
    for p in o.figures:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", p
    lines = (out / "table.txt").read_text().splitlines()
    assert len(lines) == len(o.rows) + 2
    assert max(len(line) for line in lines) <= 120
    assert (out / "table.md").read_text().count("\n") == len(o.rows) + 2
    assert len(list((out / "signals").glob("*.csv"))) >= 6 * 3 * 2


def test_campaign_covers_the_sets():
    full, quick = R.campaign(), R.campaign(quick=True)
    assert sum(c["set"] == "mc" for c in full) == 100 * 2 * 3
    assert sum(c["set"] == "mc" for c in quick) == 20 * 2 * 3
    # the quick subset is the full campaign with fewer plants, and its plants are the first of the full draw
    assert [c for c in full if c["set"] != "mc"] == [c for c in quick if c["set"] != "mc"]
    qp = [c["plant"] for c in quick if c["set"] == "mc"]
    fp = [c["plant"] for c in full if c["set"] == "mc"]
    assert qp == fp[: len(qp)]
    modes = {}
    for c in full:  # every robustness figure for C1, C2 and mode 4 side by side
        modes.setdefault((c["set"], c["group"], c["case"], c["master"]), set()).add(c["mode"])
    switching = {k for k in modes if k[:2] == ("interface", "mode")}  # C1 switched to mode 4 and back
    assert switching and all(modes[k] == {1} for k in switching)
    assert all(m == {1, 2, 4} for k, m in modes.items() if k not in switching)
    assert {c["master"] for c in full if c["set"] != "mc"} == {"gauss-seidel", "jacobi"}
    assert {c["master"] for c in full if c["set"] == "mc"} == {"gauss-seidel"}


def test_monte_carlo_draws_around_the_controllers_assumed_plant():
    plants = R.mc_plants(100, seed=1)
    for name, lo, hi in R.MC_FACTORS:
        f = [p[name] / R.ASSUMED[name] for p in plants]
        assert lo <= min(f) and max(f) <= hi, name
        assert max(f) - min(f) > 0.8 * (hi - lo), name  # the whole range is used
    assert all(0.0 <= p["tau_spool"] <= R.MC_TAU_MAX for p in plants)
    assert R.mc_plants(100, seed=1) == plants and R.mc_plants(100, seed=2) != plants


def test_simulate_refuses_what_the_fmus_lack(controller_fmu):
    cfg = R.config("nominal", "x", 1, 1, "gauss-seidel", plant={"no_such_parameter": 1.0})
    with pytest.raises(KeyError, match="no_such_parameter"):
        R.simulate(cfg)
    cfg = R.config("nominal", "x", 1, 9, "gauss-seidel")
    with pytest.raises(ValueError, match="mode 9"):
        R.simulate(cfg)
    i, rec = R.job((0, cfg))
    assert rec["status"] == "error" and "mode 9" in rec["error"]


def test_runs_are_reproducible_and_independent_of_the_pool(controller_fmu):
    s2 = R.SENSING["S2"]
    cfgs = [
        R.config("sensing", "S2", 1, 1, "jacobi", controller=s2["controller"], sensor=s2["sensor"], seed=s)
        for s in (5, 5, 6)
    ]
    serial = R.run_all(cfgs, workers=1, progress=False)
    pooled = R.run_all(cfgs, workers=2, progress=False)
    for a, b in zip(serial, pooled):
        assert a["status"] == b["status"] == "ok", (a["error"], b["error"])
        assert a["metrics"] == b["metrics"]
        for k in a["signals"]:
            assert R.np.array_equal(a["signals"][k], b["signals"][k], equal_nan=True), k
    assert serial[0]["metrics"] == serial[1]["metrics"]  # same seed, same run
    assert serial[0]["metrics"]["rms_e"] != serial[2]["metrics"]["rms_e"]  # another noise realization
    fed = serial[0]["signals"]["x_dot_meas"]
    true = serial[0]["signals"]["x_dot"]
    noise = fed[3:-1] - true[1:-3]  # two samples late, 2 mm/s rms
    assert R.np.std(noise) == pytest.approx(2e-3, rel=0.1)
