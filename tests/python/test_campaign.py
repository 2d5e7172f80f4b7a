"""Campaign specs, sampling and the Dask distribution (tools/campaign.py, tools/ims_batch)."""

import subprocess
import sys

import numpy as np
import pyarrow.parquet as pq
import pytest
from conftest import ROOT

from ims_batch import campaign as C
from ims_batch import spec as S

BASE = """
[experiment]
case = 3
master = "gauss-seidel"
stop = 1.5
"""


@pytest.fixture(scope="module")
def fmu_dir(controller_fmu):
    return controller_fmu.parent


def parse(text, fmu_dir):
    return S.parse(text, fmu_dir)


# ------------------------------------------------------------------ bad specs name the key
BAD = [
    ("[experiment]\ncase = 1\n", "experiment.master"),
    ("[experiment]\nmaster = 'jacobi'\n", "experiment.case"),
    (BASE.replace("case = 3", "case = 4"), "experiment.case"),
    (BASE.replace("gauss-seidel", "gauss"), "experiment.master"),
    (BASE + "stpe = 0.01\n", "experiment.stpe"),
    (BASE + "step = -0.01\n", "experiment.step"),
    (BASE + "runs = 0\n", "experiment.runs"),
    (BASE + "runs = 2.5\n", "experiment.runs"),
    (BASE + "window = [3.0, 1.0]\n", "experiment.window"),
    (BASE + "window = [1.0, 3.0]\n", "experiment.window"),
    (BASE + "metrics = ['rms_e_mm', 'rms_error']\n", "metrics"),
    (BASE + "[plantt]\nm = 1.0\n", "plantt"),
    (BASE + "[plant]\nmass = 400.0\n", "plant.mass"),
    (BASE + "[plant]\nm = { uniform = [500.0, 300.0] }\n", "plant.m.uniform"),
    (BASE + "[plant]\nm = { uniform = [300.0] }\n", "plant.m.uniform"),
    (BASE + "[plant]\nm = { normal = [400.0, -1.0] }\n", "plant.m.normal"),
    (BASE + "[plant]\nm = { lognormal = [1.0, 1.0] }\n", "plant.m"),
    (BASE + "[plant]\nm = { values = [] }\n", "plant.m.values"),
    (BASE + "[plant]\nm = [1.0, 2.0]\n", "plant.m"),
    (BASE + "[plant]\nm = 'heavy'\n", "plant.m"),
    (BASE + "[plant]\ninit_equilibrium = 2\n", "plant.init_equilibrium"),
    (BASE + "[controller]\nmode = { uniform = [1.0, 3.0] }\n", "controller.mode"),
    (BASE + "[controller]\nmode = 1.5\n", "controller.mode"),
    (BASE + "[sensor]\nvelocity = 'sideways'\n", "sensor.velocity"),
    (BASE + "[sensor]\ndelay = -1\n", "sensor.delay"),
    (BASE + "[sensor]\ndelay = { values = [0, 1.5] }\n", "sensor.delay"),
    (BASE + "[sensor]\nx_noise = -1e-6\n", "sensor.x_noise"),
    (BASE + "[sensor]\nlag = 1\n", "sensor.lag"),
    ("[experiment\ncase = 1\n", "not valid TOML"),
]


@pytest.mark.parametrize("text, key", BAD, ids=[k for _, k in BAD])
def test_bad_spec_names_the_key(fmu_dir, text, key):
    with pytest.raises(S.SpecError, match=key.replace(".", r"\.")):
        parse(text, fmu_dir)


def test_unused_velocity_needs_the_estimating_controller(fmu_dir):
    text = BASE + "[sensor]\nvelocity = 'unused'\n"
    params = S._fmu_parameters(fmu_dir)["controller"]
    if "velocity_source" not in params:
        with pytest.raises(S.SpecError, match="sensor.velocity"):
            parse(text, fmu_dir)
    else:
        with pytest.raises(S.SpecError, match="controller.velocity_source"):
            parse(text + "[controller]\nvelocity_source = 1\n", fmu_dir)
        ((_, cfg),) = S.expand(parse(text, fmu_dir))
        assert cfg["controller"]["velocity_source"] == 2


# ------------------------------------------------------------------ sampling
GRID = (
    BASE
    + """
runs = 4
seed = 11
[plant]
m = { uniform = [300.0, 500.0] }
b = { normal = [2000.0, 100.0] }
tolerance = 1e-8
[controller]
k1 = { values = [20.0, 30.0] }
[sensor]
delay = { values = [0, 1, 2] }
x_noise = 1e-6
"""
)


def test_grid_times_draws_sampled_up_front(fmu_dir):
    spec = parse(GRID, fmu_dir)
    runs = S.expand(spec)
    assert len(runs) == spec.total_runs == 4 * 2 * 3
    grid = [(v["controller.k1"], v["sensor.delay"]) for v, _ in runs]
    # Run i is grid point i // runs (every combination, in order), draw i % runs.
    assert grid == [(k1, d) for k1 in (20.0, 30.0) for d in (0, 1, 2) for _ in range(4)]
    m = np.array([v["plant.m"] for v, _ in runs])
    assert np.all((m >= 300.0) & (m <= 500.0)) and len(set(m)) == len(m)
    assert all(v["plant.tolerance"] == 1e-8 for v, _ in runs)
    seeds = [cfg["seed"] for _, cfg in runs]
    assert len(set(seeds)) == len(seeds)
    # The same spec and seed, the same runs; another seed, other draws.
    assert S.expand(parse(GRID, fmu_dir)) == runs
    other = S.expand(parse(GRID.replace("seed = 11", "seed = 12"), fmu_dir))
    assert [v["plant.m"] for v, _ in other] != list(m)
    _, cfg = runs[5]
    assert cfg["plant"] == {"m": runs[5][0]["plant.m"], "b": runs[5][0]["plant.b"], "tolerance": 1e-8}
    assert cfg["sensor"] == {"delay": 1, "x_noise": 1e-6} and cfg["controller"] == {"mode": 1, "k1": 20.0}


def test_campaign_default_plant_tolerance(fmu_dir):
    ((values, cfg),) = S.expand(parse(BASE, fmu_dir))
    assert values["plant.tolerance"] == cfg["plant"]["tolerance"] == S.CAMPAIGN_TOLERANCE
    ((values, cfg),) = S.expand(parse(BASE + "[plant]\ntolerance = 1e-11\n", fmu_dir))
    assert cfg["plant"]["tolerance"] == 1e-11


def test_draws_of_a_run_depend_only_on_seed_and_index(fmu_dir):
    few = S.expand(parse(GRID.replace("runs = 4", "runs = 2"), fmu_dir))
    many = S.expand(parse(GRID.replace("runs = 4", "runs = 5"), fmu_dir))
    assert few[0] == many[0] and few[1] == many[1]


# ------------------------------------------------------------------ Dask: deterministic whatever the workers
CAMPAIGN = (
    BASE
    + """
runs = 6
seed = 3
metrics = ["rms_e_mm", "max_abs_e_mm", "P_max_MPa", "P_min_MPa", "fault_samples", "F_hat_final_N", "x_pp_um"]
[plant]
m = { uniform = [350.0, 450.0] }
beta_e = { values = [0.8e9, -1.0] }
tolerance = 1e-8
[sensor]
x_quant = 1e-6
x_noise = 2e-6
p_noise = 2e4
velocity = "difference"
"""
)


def _table(path):
    t = pq.read_table(path)
    return {c: t.column(c).to_pylist() for c in t.column_names}, t.schema.metadata


def test_local_cluster_of_two_workers_gives_the_table_of_one(fmu_dir, tmp_path):
    spec = parse(CAMPAIGN, fmu_dir)
    C.execute(spec, tmp_path / "w2", workers=2, fmu_dir=fmu_dir, batch_size=2, progress=False, log=lambda *_: None)
    C.execute(spec, tmp_path / "w1", workers=1, fmu_dir=fmu_dir, batch_size=5, progress=False, log=lambda *_: None)
    two, meta = _table(tmp_path / "w2" / "runs.parquet")
    one, _ = _table(tmp_path / "w1" / "runs.parquet")
    assert two == one
    assert two["run"] == list(range(12))
    assert meta[b"spec"].decode() == CAMPAIGN
    ok = [s == "ok" for s in two["status"]]
    # beta_e = -1 is refused by the plant: those six runs fail with the plant's message, the rest run.
    assert ok == [True] * 6 + [False] * 6
    assert all("beta_e" in e for e in two["error"][6:])
    assert all(v is None for v in two["rms_e_mm"][6:])
    rms = np.array(two["rms_e_mm"][:6])
    assert np.all(np.isfinite(rms)) and np.all(rms > 0) and len(set(rms)) == 6  # noise differs per run
    assert all(f == 0 for f in two["fault_samples"][:6])
    for col in ("plant.m", "plant.beta_e", "plant.tolerance", "sensor.x_noise", "seed", "status", "error"):
        assert col in two


def test_native_and_fmpy_campaigns_agree_without_noise(fmu_dir, tmp_path):
    text = (
        BASE
        + """
runs = 2
seed = 5
window = [0.5, 1.5]
[plant]
m = { uniform = [350.0, 450.0] }
[controller]
k1 = { values = [20.0, 30.0] }
"""
    )
    spec = parse(text, fmu_dir)
    quiet = dict(workers=1, fmu_dir=fmu_dir, progress=False, log=lambda *_: None)
    C.execute(spec, tmp_path / "n", runner="native", **quiet)
    C.execute(spec, tmp_path / "f", runner="fmpy", **quiet)
    n, _ = _table(tmp_path / "n" / "runs.parquet")
    f, _ = _table(tmp_path / "f" / "runs.parquet")
    assert n["status"] == ["ok"] * 4
    for col in spec.metrics:
        np.testing.assert_allclose(n[col], f[col], rtol=1e-12, err_msg=col)


def test_cli_refuses_a_bad_spec_with_the_key(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(BASE + "[plant]\nmass = 1.0\n")
    r = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "campaign.py"), str(bad), "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2
    assert "plant.mass" in r.stderr and "no parameter 'mass'" in r.stderr
