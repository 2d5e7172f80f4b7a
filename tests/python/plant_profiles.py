"""Open-loop input profiles for the plant tests (same definitions as the Rust crate's
`ims_hydraulics::profiles`, written again here so the FMU test does not depend on Rust code).

Each profile: (duration [s], x0 [m], function t -> (u_v1, u_v2, F_ext)), sampled at the start
of every 5 ms communication step and held over it.
"""

import math

import numpy as np

from ims_cosim.cases import STOP

H = 0.005


def _bump(t, t0, d):
    return math.sin(math.pi * (t - t0) / d) ** 2 if t0 <= t <= t0 + d else 0.0


def case1(t):
    f = -32e3 if t >= 2.0 else 0.0
    u = 0.5 * _bump(t, 2.0, 1.6) - 0.5 * _bump(t, 3.6, 1.6)
    return u, -u, f


_STEPS = [
    (0.0, 0.0, 0.0),
    (0.3, -0.3, -10e3),
    (0.0, 0.0, -10e3),
    (-0.4, 0.4, 5e3),
    (0.5, 0.5, -20e3),
    (-0.2, -0.2, -20e3),
    (0.05, -1.0, 0.0),
    (-1.0, 0.05, -30e3),
]


def steps(t):
    return _STEPS[min(int(t / 0.5), len(_STEPS) - 1)]


def sines(t):
    w = 2 * math.pi
    return (
        0.35 * math.sin(w * 0.7 * t),
        -0.3 * math.sin(w * 0.7 * t + 0.3) + 0.05 * math.sin(w * 5.0 * t),
        -15e3 + 12e3 * math.sin(w * 1.3 * t),
    )


def ramps(t):
    def r(t0, t1, a, b):
        return a if t <= t0 else b if t >= t1 else a + (b - a) * (t - t0) / (t1 - t0)

    return (
        r(0.2, 1.2, -0.3, 0.4) + r(1.6, 2.6, 0.0, -0.6),
        r(0.2, 1.2, 0.3, -0.4) + r(1.6, 2.6, 0.0, 0.6),
        r(0.0, 3.0, 3e3, -40e3),
    )


def reverse(t):
    if t < 0.2:
        return 0.0, 0.0, -10e3
    if t < 0.5:
        return 0.3, -0.05, -160e3
    return 0.0, 0.0, -10e3


def cavitation(t):
    if t < 0.1:
        return 0.0, 0.0, -40e3
    if t < 0.4:
        return -0.6, 0.02, -40e3
    return 0.0, 0.3, -40e3


def endstop(t):
    if t < 0.8:
        return 0.6, -0.6, -5e3
    if t < 1.0:
        return 0.0, 0.0, -5e3
    return -0.8, 0.8, -5e3


PROFILES = {
    "case1": (STOP[1], 0.1, case1),
    "steps": (4.0, 0.3, steps),
    "sines": (4.0, 0.3, sines),
    "ramps": (3.0, 0.3, ramps),
    "reverse": (1.0, 0.4, reverse),
    "cavitation": (1.0, 0.4, cavitation),
    "endstop": (2.0, 0.45, endstop),
}


def sampled(name):
    """(x0, inputs array (n, 3)) of a named profile."""
    duration, x0, fn = PROFILES[name]
    n = int(round(duration / H))
    return x0, np.array([fn(k * H) for k in range(n)])
