"""The native runner (tools/ims-runner) against the fmpy harness (tools/ims_cosim): same trajectories.

Every column of `ims_cosim.run` for the paper's six runs under both masters, parameter overrides, and the
sensor model with noise off (delay, quantization, differentiated velocity) against an independent Python
reference of it written here. Needs target/release/ims-runner (scripts/test.sh builds it).
"""

import numpy as np
import pytest

from ims_batch import backends
from ims_cosim import MASTERS, run
from ims_cosim import metrics as M
from ims_cosim.cosim import COLUMNS


@pytest.fixture(scope="module")
def native(controller_fmu):
    if not backends.native_binary().exists():
        pytest.fail(
            f"{backends.native_binary()} is missing: `cargo build --release -p ims-runner` (scripts/test.sh does)"
        )
    fmu_dir = controller_fmu.parent

    def go(configs):
        return backends.run_native(configs, fmu_dir)

    return go


def _cfg(case, mode, master, **kw):
    return {
        "case": case,
        "master": master,
        "controller": {"mode": mode, **kw.pop("controller", {})},
        "record": COLUMNS,
        **kw,
    }


def assert_same(nat, ref, what):
    for col in COLUMNS:
        a, b = nat[col], ref[col]
        assert a.shape == b.shape, f"{what}: {col} has {a.shape} vs {b.shape} samples"
        scale = max(1.0, float(np.max(np.abs(b))))
        err = float(np.max(np.abs(a - b)))
        assert err <= 1e-12 * scale, f"{what}: {col} differs by {err:.3g} (scale {scale:.3g})"


@pytest.mark.parametrize("master", MASTERS)
def test_paper_runs_match_fmpy(native, controller_fmu, master):
    keys = [(case, mode) for case, modes in M.RUNS.items() for mode in modes]
    results = native([_cfg(case, mode, master) for case, mode in keys])
    for (case, mode), res in zip(keys, results):
        assert res["status"] == "ok", res["error"]
        ref = run(case, mode=mode, master=master, fmu_dir=controller_fmu.parent)
        assert_same(res["signals"], ref, f"case {case} C{mode} {master}")


def test_overrides_match_fmpy(native, controller_fmu):
    plant, ctrl = {"m": 520.0, "beta_e": 0.6e9, "tolerance": 1e-8}, {"k1": 30.0, "gamma_3": 2e7}
    (res,) = native([_cfg(1, 1, "jacobi", plant=plant, controller=ctrl)])
    assert res["status"] == "ok", res["error"]
    ref = run(1, mode=1, master="jacobi", plant=plant, controller=ctrl, fmu_dir=controller_fmu.parent)
    assert_same(res["signals"], ref, "overrides")


class ReferenceSensor:
    """Noise-free sensor, written from its definition: quantize x (halves up), differentiate, delay."""

    def __init__(self, q, delay, h):
        self.q, self.delay, self.h = q, delay, h
        self.readings = []

    def __call__(self, y):
        x, _, p1, p2 = y
        xm = self.q * np.floor(x / self.q + 0.5)
        v = 0.0 if not self.readings else (xm - self.readings[-1][0]) / self.h
        self.readings.append((xm, v, p1, p2))
        return list(self.readings[max(0, len(self.readings) - 1 - self.delay)])


@pytest.mark.parametrize("master", MASTERS)
def test_sensor_without_noise_matches_a_reference(native, controller_fmu, master):
    sensor = {"x_quant": 1e-6, "delay": 2, "velocity": "difference"}
    cfg = _cfg(1, 1, master, sensor=sensor)
    cfg["record"] = COLUMNS + ["x_meas", "x_dot_meas"]
    (res,) = native([cfg])
    assert res["status"] == "ok", res["error"]
    ref_sensor = ReferenceSensor(1e-6, 2, 0.005)
    ref = run(1, mode=1, master=master, fmu_dir=controller_fmu.parent, sensor=ref_sensor)
    assert_same(res["signals"], ref, f"sensor {master}")
    # What the controller received, sample by sample.
    fed = [ref_sensor.readings[max(0, k - 2)] for k in range(len(ref_sensor.readings))]
    got = res["signals"]["x_meas"][: len(fed)]
    assert np.array_equal(got, np.array([f[0] for f in fed]))
    # The delayed, quantized position really differs from the plant's: the sensor is in the loop.
    assert np.max(np.abs(res["signals"]["x_meas"][: len(fed)] - ref["x"][: len(fed)])) > 1e-4


def test_a_failed_run_does_not_stop_the_batch(native):
    good = _cfg(3, 1, "gauss-seidel", stop=0.5)
    bad = _cfg(3, 1, "gauss-seidel", stop=0.5, plant={"beta_e": -1.0})
    unknown = _cfg(3, 1, "gauss-seidel", stop=0.5, controller={"no_such_gain": 1.0})
    a, b, c, d = native([good, bad, unknown, good])
    assert a["status"] == d["status"] == "ok"
    assert np.array_equal(a["signals"]["x"], d["signals"]["x"])
    assert b["status"] == "error" and "beta_e" in b["error"], b
    assert c["status"] == "error" and "no_such_gain" in c["error"], c
