"""The controller on what an integrator feeds it, through fmpy: a joystick's velocity command
(`reference_mode = 2`), master steps that change during the run, and the warning a master step other than T_s
gives. The references set (held, quantized, noisy x_d) and the master-step set are campaign sets
(tools/ims_cosim/robustness.toml), judged in test_robustness_campaign.py on the quick subset."""

import numpy as np
import pytest
from fmu_util import Slave

from ims_cosim import MASTERS, run
from ims_cosim import metrics as M

T = 0.005
LO, HI = 0.005, 0.595  # the default usable stroke [m]
SPEED = 0.3  # [m/s]
# The joystick: (end time [s], command [m/s]); into the upper end from 3.5 s, into the lower end from 6 s.
PROFILE = ((0.5, 0.0), (1.5, SPEED), (2.0, 0.0), (3.0, -SPEED), (3.5, 0.0), (5.5, SPEED), (6.0, 0.0), (8.5, -SPEED))
STOP = 9.0
STEADY = ((0.8, 1.5, SPEED), (2.3, 3.0, -SPEED), (3.8, 4.5, SPEED), (6.3, 7.0, -SPEED))  # [t0, t1), command


def rms_error(d):
    """RMS(x - x_d) over Case 1's [2, 7] s."""
    w = M.window(d, 2.0, 7.0)
    return M.rms_of(d["x"][w] - d["x_d"][w])


def joystick(t, seed=3):
    """The command: steps through a 50 ms first-order lag, plus 1 % (of the speed) white noise."""
    raw = np.array([next((v for end, v in PROFILE if tk < end), 0.0) for tk in t])
    out, y, k = np.empty_like(raw), 0.0, 1.0 - np.exp(-T / 0.05)
    for i, r in enumerate(raw):
        y += (r - y) * k
        out[i] = y
    return out + np.random.default_rng(seed).normal(0.0, 0.01 * SPEED, raw.shape)


@pytest.fixture(scope="module", params=MASTERS)
def joystick_run(request, controller_fmu):
    t = T * np.arange(int(round(STOP / T)) + 1)
    d = run(
        case=1,
        master=request.param,
        x_d=joystick(t),
        stop=STOP,
        controller={"reference_mode": 2},
        fmu_dir=controller_fmu.parent,
    )
    return request.param, d


def test_velocity_command_is_tracked_in_the_steady_parts(joystick_run):
    master, d = joystick_run
    for t0, t1, v in STEADY:
        w = (d["t"] >= t0) & (d["t"] < t1)
        mean = d["x_dot"][w].mean()
        rms = np.sqrt(np.mean((d["x_dot"][w] - v) ** 2))
        assert abs(mean - v) <= 0.05 * abs(v), f"{master} [{t0}, {t1}) s: mean speed {mean:.4f} m/s for {v}"
        assert rms <= 0.05 * abs(v), f"{master} [{t0}, {t1}) s: RMS speed error {rms * 1e3:.2f} mm/s"


def test_velocity_command_stops_at_the_stroke_ends_never_past_them(joystick_run):
    master, d = joystick_run
    assert d["fault"].max() == 0
    # The plan never leaves the usable stroke; the piston follows it to a fraction of a millimetre.
    assert d["x_r"].max() <= HI and d["x_r"].min() >= LO, f"{master}: plan [{d['x_r'].min()}, {d['x_r'].max()}]"
    assert d["x"].max() <= HI + 0.5e-3 and d["x"].min() >= LO - 0.5e-3, f"{master}: x leaves the usable stroke"
    for t_end, end in ((5.5, HI), (8.5, LO)):
        x = d["x"][d["t"] >= t_end][0]
        assert abs(x - end) <= 5e-3, f"{master}: at {t_end} s x = {x:.5f} m, the end is {end} m"


def test_changing_the_master_step_during_the_run_makes_nothing_jump(controller_fmu):
    """Case 1 with the step changed at 1.0, 2.6, 3.3, 4.4 and 6.0 s (5, 2, 3, 7, 10 ms, back to 5 ms): the plan
    stays within its bounds across every change, and the tracking error within the 10 ms target (RMS <= 1 mm),
    below 1 mm everywhere after the load step's transient."""
    plan = ((1.0, 0.005), (2.6, 0.002), (3.3, 0.003), (4.4, 0.007), (6.0, 0.010), (7.0, 0.005))
    steps, t = [], 0.0
    for end, h in plan:
        while t < end - 1e-9:
            steps.append(min(h, end - t))
            t += steps[-1]
    for master in MASTERS:
        nominal = run(case=1, master=master, fmu_dir=controller_fmu.parent)
        d = run(case=1, master=master, h=steps, fmu_dir=controller_fmu.parent)
        assert d["fault"].max() == 0
        dt = np.diff(d["t"])
        # Between communication points the plan moves at most as its bounds allow (0.5 m/s, 1 m/s^2), plus
        # one sample of the held output.
        assert np.all(np.abs(np.diff(d["x_r"])) <= 0.5 * (dt + T) + 1e-9), master
        assert np.all(np.abs(np.diff(d["x_r_dot"])) <= 1.0 * (dt + T) + 1e-9), master
        rms, rms0 = rms_error(d), rms_error(nominal)
        assert rms <= 1.0e-3, f"{master}: RMS(x - x_d) {rms * 1e3:.3f} mm (5 ms: {rms0 * 1e3:.3f} mm)"
        # No jump at a change: after the load step's transient the error stays below a millimetre.
        late = M.max_abs_of((d["x"] - d["x_d"])[d["t"] >= 2.6])
        assert late <= 1.0e-3, f"{master}: max |x - x_d| after 2.6 s {late * 1e3:.3f} mm"


@pytest.mark.parametrize(
    ("h", "says"),
    [
        (0.010, "the loop runs at the master's rate (100 Hz instead of 200 Hz)"),
        (0.003, "their age is compensated as a known delay"),
    ],
)
def test_a_master_step_other_than_t_s_is_one_clear_warning(controller_fmu, h, says):
    c = Slave(controller_fmu, logging=True)
    c.init()
    t = 0.0
    for _ in range(50):
        c.fmu.doStep(t, h)
        t += h
    warnings = [m for s, _, m in c.messages if s == 1 and "communication step" in m]
    c.close()
    assert len(warnings) == 1, warnings
    assert says in warnings[0], warnings[0]
