"""tools/robustness.py on the native runner gives the fmpy harness's results to rounding where the sensors
add no noise (the two sensor implementations draw different noise streams).

A sample of the campaign's own configurations: nominal, the noise-free sensing case S3 (quantized,
differentiated, delayed position), valve dynamics, a stability margin, Monte Carlo plants, a quantized and a
held reference and fixed master steps other than 5 ms, under both masters where the campaign uses them."""

import math

import numpy as np
import pytest

from ims_batch import robustness as R


def _noise_free(cfg):
    """No random stream: the sensor, the reference (noise, missed updates) and the steps are deterministic."""
    s, r = cfg["sensor"], cfg.get("reference") or {}
    return (
        all(s.get(k, 0.0) == 0.0 for k in ("x_noise", "p_noise", "v_noise"))
        and all(r.get(k, 0.0) == 0.0 for k in ("noise", "miss"))
        and not cfg.get("step_range")
    )


def _sample():
    picked, seen = [], set()
    for cfg in R.campaign(quick=True):
        key = (cfg["set"], cfg["group"][:5], cfg["master"], cfg["case"])
        if cfg["mode"] != 1 or not _noise_free(cfg) or key in seen:
            continue
        if cfg["set"] == "mc" and cfg["plant_index"] > 1:
            continue
        if cfg["set"] == "sensing" and cfg["group"] != "S3":
            continue
        seen.add(key)
        picked.append(cfg)
    return picked


SAMPLE = _sample()


def test_the_sample_covers_the_sets():
    assert {c["set"] for c in SAMPLE} == {
        "nominal",
        "sensing",
        "sens_d0",
        "valve",
        "mc",
        "margins",
        "quadrants",
        "realism",
        "interface",
        "references",
        "master_steps",
    }
    assert {c["master"] for c in SAMPLE} == {"gauss-seidel", "jacobi"}


@pytest.mark.parametrize("cfg", SAMPLE, ids=[R.label(c) for c in SAMPLE])
def test_native_equals_fmpy_without_noise(controller_fmu, cfg):
    fmu_dir = controller_fmu.parent
    m_n, s_n, _ = R.simulate(cfg, fmu_dir, runner="native")
    m_f, s_f, _ = R.simulate(cfg, fmu_dir, runner="fmpy")
    assert set(s_n) == set(s_f)
    for k in s_f:
        scale = max(1.0, float(np.nanmax(np.abs(s_f[k]))))
        np.testing.assert_allclose(s_n[k], s_f[k], rtol=0, atol=1e-12 * scale, equal_nan=True, err_msg=k)
    assert set(m_n) == set(m_f)
    for k, v in m_f.items():
        if isinstance(v, float) and math.isfinite(v):
            assert m_n[k] == pytest.approx(v, rel=1e-9, abs=1e-15), k
        else:
            assert m_n[k] == v or (isinstance(v, float) and math.isnan(v) and math.isnan(m_n[k])), k


@pytest.mark.parametrize("name", ["S1", "S2"])
def test_noisy_sensing_has_the_same_statistics_in_both_runners(controller_fmu, name):
    """The noisy sensing cases: the Rust sensor (native runner) and its Python twin (fmpy) draw different
    realizations, with the same statistics: the noise of each reading, and the tracking error it causes."""
    (cfg,) = [
        c
        for c in R.campaign(quick=True)
        if (c["set"], c["group"], c["case"], c["mode"], c["master"]) == ("sensing", name, 1, 1, "gauss-seidel")
    ]
    fmu_dir = controller_fmu.parent
    runs = {r: R.simulate(cfg, fmu_dir, runner=r) for r in ("native", "fmpy")}
    delay = cfg["sensor"]["delay"]
    for signal, true, key in (
        ("x_meas", "x", "x_noise"),
        ("P1_meas", "P1", "p_noise"),
        ("x_dot_meas", "x_dot", "v_noise"),
    ):
        sigma = cfg["sensor"].get(key, 0.0)
        if sigma == 0.0:
            continue
        for runner, (_, s, _) in runs.items():
            # Reading k reaches the controller at k + delay; the last point has no reading.
            noise = s[signal][delay:-1] - s[true][: len(s[true]) - delay - 1]
            assert np.std(noise) == pytest.approx(sigma, rel=0.1), (runner, signal)
            assert abs(np.mean(noise)) < 0.1 * sigma, (runner, signal)
    (m_n, _, _), (m_f, _, _) = runs["native"], runs["fmpy"]
    assert m_n["rms_e"] == pytest.approx(m_f["rms_e"], rel=0.25)
