"""The robustness campaign's sensor model (tools/ims_cosim/sensor.py): quantization, delay, differentiation,
seeded noise, and how the co-simulation master feeds it (one reading per communication point)."""

import numpy as np
import pytest

from ims_cosim import run
from ims_cosim.sensor import Sensor, quantize

H = 0.005


def truth(k):
    return [0.1 + 1e-4 * k, 0.02, 5e6 + k, 3e6 - k]


def feed(sensor, n):
    return [sensor(truth(k)) for k in range(n)]


def test_ideal_sensor_is_the_identity():
    s = Sensor({}, H, seed=3)
    assert s.spec.ideal
    assert feed(s, 10) == [truth(k) for k in range(10)]


def test_quantize_rounds_to_the_nearest_multiple_halves_up():
    assert quantize(1.4e-6, 1e-6) == 1e-6
    assert quantize(1.6e-6, 1e-6) == pytest.approx(2e-6, abs=1e-18)
    assert quantize(2.5, 1.0) == 3.0
    assert quantize(-2.5, 1.0) == -2.0
    assert quantize(-2.6, 1.0) == -3.0
    assert quantize(0.123456789, 0.0) == 0.123456789
    xs = np.arange(-1000, 1000) * 3.7e-7
    q = np.array([quantize(x, 1e-6) for x in xs])
    assert np.all(np.abs(q - xs) <= 0.5e-6 + 1e-18)
    assert np.allclose(q / 1e-6, np.round(q / 1e-6), atol=1e-6)  # every value a multiple of 1 um


def test_quantized_position_in_the_reading():
    s = Sensor({"x_quant": 1e-3}, H)
    assert s([0.10049, 0.0, 1e6, 1e6])[0] == pytest.approx(0.100, abs=1e-15)
    assert s([0.10051, 0.0, 1e6, 1e6])[0] == pytest.approx(0.101, abs=1e-15)


@pytest.mark.parametrize("delay", [0, 1, 2, 5])
def test_delay_hands_on_the_reading_of_delay_samples_earlier(delay):
    s = Sensor({"delay": delay}, H)
    got = feed(s, 12)
    for k, g in enumerate(got):
        assert g == truth(max(k - delay, 0)), k  # the first reading fills the delay line
    assert s.history == got


def test_difference_is_the_backward_difference_of_the_quantized_position():
    s = Sensor({"x_quant": 1e-6, "velocity": "difference"}, H)
    got = feed(s, 20)
    assert got[0][1] == 0.0  # no previous sample
    for k in range(1, 20):
        xm, xm_prev = quantize(truth(k)[0], 1e-6), quantize(truth(k - 1)[0], 1e-6)
        assert got[k][0] == xm
        assert got[k][1] == (xm - xm_prev) / H
        assert got[k][1] == pytest.approx(1e-4 / H, abs=1e-6 / H)  # the true 0.02 m/s within one quantum
    assert all(g[2:] == truth(k)[2:] for k, g in enumerate(got))


def test_difference_then_delay():
    plain = feed(Sensor({"velocity": "difference"}, H), 10)
    late = feed(Sensor({"velocity": "difference", "delay": 2}, H), 10)
    assert late[:3] == [plain[0]] * 3
    assert late[3:] == plain[1:8]


def test_unused_velocity_feeds_zero():
    got = feed(Sensor({"velocity": "unused"}, H), 5)
    assert [g[1] for g in got] == [0.0] * 5
    assert [g[0] for g in got] == [truth(k)[0] for k in range(5)]


def test_noise_is_four_seeded_normals_per_sample_in_the_order_x_p1_p2_v():
    spec = {"x_noise": 5e-6, "p_noise": 0.05e6, "v_noise": 2e-3}
    got = np.array(feed(Sensor(spec, H, seed=42), 50))
    ref = np.random.Generator(np.random.PCG64(42)).standard_normal((50, 4))
    tr = np.array([truth(k) for k in range(50)])
    assert np.array_equal(got[:, 0], tr[:, 0] + 5e-6 * ref[:, 0])
    assert np.array_equal(got[:, 2], tr[:, 2] + 0.05e6 * ref[:, 1])
    assert np.array_equal(got[:, 3], tr[:, 3] + 0.05e6 * ref[:, 2])
    assert np.array_equal(got[:, 1], tr[:, 1] + 2e-3 * ref[:, 3])


def test_draws_do_not_depend_on_which_noise_levels_are_zero():
    # Four normals per sample whatever the settings: pressure noise is the same realization with or
    # without position noise.
    a = np.array(feed(Sensor({"p_noise": 1e5}, H, seed=7), 30))
    b = np.array(feed(Sensor({"p_noise": 1e5, "x_noise": 1e-5}, H, seed=7), 30))
    assert np.array_equal(a[:, 2:], b[:, 2:])
    assert not np.array_equal(a[:, 0], b[:, 0])


def test_seed_reproduces_and_distinguishes():
    spec = {"x_noise": 5e-6, "x_quant": 1e-6, "p_noise": 0.05e6, "velocity": "difference", "delay": 1}
    a, b, c = (feed(Sensor(spec, H, seed=s), 200) for s in (1, 1, 2))
    assert a == b
    assert a != c


def test_noise_statistics():
    n = 20000
    s = Sensor({"x_noise": 5e-6, "p_noise": 5e4}, H, seed=11)
    got = np.array([s([0.1, 0.0, 1e6, 2e6]) for _ in range(n)])
    for col, mean, std in ((0, 0.1, 5e-6), (2, 1e6, 5e4), (3, 2e6, 5e4)):
        assert abs(got[:, col].mean() - mean) < 4 * std / np.sqrt(n)
        assert got[:, col].std() == pytest.approx(std, rel=0.03)
    assert abs(np.corrcoef(got[:, 2], got[:, 3])[0, 1]) < 0.03  # P1 and P2 noise independent


@pytest.mark.parametrize(
    "bad",
    [
        {"x_noise": -1.0},
        {"p_noise": float("nan")},
        {"velocity": "estimated"},
        {"delay": 1.5},
        {"delay": -1},
        {"v_noise": 1e-3, "velocity": "unused"},
        {"x_resolution": 1e-6},
    ],
)
def test_nonsense_settings_are_refused(bad):
    with pytest.raises((ValueError, KeyError)):
        Sensor(bad, H)


def test_nonpositive_step_refused():
    with pytest.raises(ValueError):
        Sensor({}, 0.0)


# ------------------------------------------------------------------ in the loop (packaged FMUs)
@pytest.mark.parametrize("master", ["gauss-seidel", "jacobi"])
def test_ideal_sensor_in_the_loop_changes_nothing(controller_fmu, master):
    d0 = run(3, master=master, fmu_dir=controller_fmu.parent)
    d1 = run(3, master=master, fmu_dir=controller_fmu.parent, sensor=Sensor({}, H))
    for k in d0:
        assert np.array_equal(d0[k], d1[k]), k


@pytest.mark.parametrize("master", ["gauss-seidel", "jacobi"])
def test_one_reading_per_communication_point(controller_fmu, master):
    """Reading k is taken from the plant's outputs at t_k (k = 0 the initial state) and is what the
    controller receives at the k-th exchange; under Jacobi the last point t_n is never exchanged."""
    s = Sensor({"x_quant": 1e-6, "delay": 1}, H)
    d = run(3, master=master, fmu_dir=controller_fmu.parent, sensor=s)
    n = len(d["t"]) - 1
    assert len(s.history) == (n + 1 if master == "gauss-seidel" else n)
    fed = np.array(s.history)
    expect = np.array([quantize(x, 1e-6) for x in d["x"][: len(fed)]])
    assert np.array_equal(fed[1:, 0], expect[:-1])  # one sample late
    assert fed[0, 0] == expect[0]
    assert np.array_equal(fed[1:, 2], d["P1"][: len(fed) - 1])
