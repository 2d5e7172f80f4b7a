"""The paper's three cases written independently of the Rust code, for comparison with ImsScenario.

The formulas are those of the project's docs/cases.md: piecewise definitions, right-continuous at the
breakpoints.
"""

from ims_cosim.cases import STOP


def _quintic(t, t0, dur, x0, x1):
    tau = min(max((t - t0) / dur, 0.0), 1.0)
    s = 6 * tau**5 - 15 * tau**4 + 10 * tau**3
    ds = (30 * tau**4 - 60 * tau**3 + 30 * tau**2) / dur
    return x0 + (x1 - x0) * s, (x1 - x0) * ds


def case1(t):
    if t < 2.0:
        x, v = 0.1, 0.0
    elif t < 3.6:
        x, v = _quintic(t, 2.0, 1.6, 0.1, 0.5)
    elif t < 5.2:
        x, v = _quintic(t, 3.6, 1.6, 0.5, 0.1)
    else:
        x, v = 0.1, 0.0
    return x, v, (-32e3 if t >= 2.0 else 0.0)


def _dither(t, t0):
    if t0 <= t < t0 + 0.2:
        k = int((t - t0) / 0.05 + 1e-6)
        return 5e-3 if k % 2 == 0 else -5e-3
    return 0.0


def case2(t):
    if t < 1.8:
        x, v = 0.1, 0.0
    elif t < 3.2:
        x, v = 0.1 + 0.3 * (t - 1.8), 0.3
    elif t < 4.6:
        x, v = 0.52, 0.0
    elif t < 6.0:
        x, v = 0.52 - 0.3 * (t - 4.6), -0.3
    else:
        x, v = 0.1, 0.0
    return x + _dither(t, 1.8) + _dither(t, 4.6), v, -10e3


def case3(t):
    # 1 m/s^2 for 0.6 s to 0.6 m/s (0.18 m), cruise 0.04 m, then the mirror image.
    t1 = 1.6
    t2 = t1 + 0.04 / 0.6
    t3 = t2 + 0.6
    if t < 1.0:
        x, v = 0.1, 0.0
    elif t < t1:
        x, v = 0.1 + 0.5 * (t - 1.0) ** 2, t - 1.0
    elif t < t2:
        x, v = 0.28 + 0.6 * (t - t1), 0.6
    elif t < t3:
        x, v = 0.5 - 0.5 * (t3 - t) ** 2, t3 - t
    else:
        x, v = 0.5, 0.0
    return x, v, -10e3


# The formulas are the independent part; how long each case runs is the tools' (physics/ims-cases).
CASES = {n: (f, STOP[n]) for n, f in ((1, case1), (2, case2), (3, case3))}
