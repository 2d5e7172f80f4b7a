"""tools/robustness.py on the native runner gives the fmpy harness's results to rounding where the sensors
add no noise (the two sensor implementations draw different noise streams).

A sample of the campaign's own configurations: nominal, the noise-free sensing case S3 (quantized,
differentiated, delayed position), valve dynamics, a stability margin and Monte Carlo plants, under both
masters where the campaign uses them."""

import math

import numpy as np
import pytest

from ims_batch import robustness as R


def _noise_free(cfg):
    s = cfg["sensor"]
    return all(s.get(k, 0.0) == 0.0 for k in ("x_noise", "p_noise", "v_noise"))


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
    assert {c["set"] for c in SAMPLE} == {"nominal", "sensing", "sens_d0", "valve", "mc", "margins"}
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
