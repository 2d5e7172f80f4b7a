"""Independent reference model of the IMS plant (numpy/scipy), for checking the Rust physics.

Written from the model description (paper eqs (1)-(4) with the project's sign convention and
robustness terms), not translated from the Rust code:

  m*a = P1*A1 - P2*A2 - b*v + F_ext + F_stop(x, v)                     eq. (1)
  V1/beta*dP1/dt = -A1*v + Q1,  V2/beta*dP2/dt = +A2*v + Q2            eq. (2), Q = flow INTO chamber
  Q_i = kv_i*s_i*dP/(dP^2 + p_cr^2)^(1/4), dP = Ps - P_i if s_i > 0 else P_i - Pt   eqs (3)-(4)
  V1 = max(V01 + A1*x, V_min), V2 = max(V02 + A2*(x_max - x), V_min)
  falling pressure rates scaled by smoothstep((P - p_min)/p_band)  (cavitation floor)
  F_stop = spring k_stop plus damper c_stop*min(depth/d_stop, 1) beyond [0, x_max]
  spool lag ds/dt = (u - s)/tau_spool when tau_spool > 0, else s = u (saturated to [-1, 1])

Units SI. The state is y = [x, v, P1, P2, s1, s2].
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

import numpy as np
from scipy.integrate import solve_ivp


@dataclass
class Params:
    m: float = 400.0
    b: float = 2000.0
    A1: float = math.pi / 4 * 0.090**2
    A2: float = math.pi / 4 * (0.090**2 - 0.0648**2)
    beta_e: float = 1.0e9
    kv1: float = 1.78e-6
    kv2: float = 1.78e-6
    V01: float = 5e-4
    V02: float = 5e-4
    x_max: float = 0.6
    Ps: float = 20e6
    Pt: float = 0.3e6
    tau_spool: float = 0.0
    p_cr: float = 1e5
    p_min: float = 2e4
    p_band: float = 1e5
    V_min: float = 1e-5
    k_stop: float = 1e9
    c_stop: float = 1e6
    d_stop: float = 1e-4
    x0: float = 0.1
    P2_0: float = 2e6
    init_equilibrium: bool = True

    @classmethod
    def from_dict(cls, d: dict) -> "Params":
        names = {f.name for f in fields(cls)}
        return cls(**{k: v for k, v in d.items() if k in names})

    def as_dict(self) -> dict:
        return asdict(self)


def initial_state(p: Params, f_ext0: float) -> np.ndarray:
    """Rest at x0; P2 = P2_0; P1 balances the load (P1*A1 = P2*A2 - F) if init_equilibrium."""
    p2 = p.P2_0
    p1 = (p2 * p.A2 - f_ext0) / p.A1 if p.init_equilibrium else p2
    return np.array([p.x0, 0.0, p1, p2, 0.0, 0.0])


def _flow_in(kv: float, p: Params, s: float, pc: float) -> float:
    if s > 0.0:
        dp = p.Ps - pc  # to supply
    else:
        dp = pc - p.Pt  # to tank (s <= 0; s = 0 gives zero flow either way)
    return kv * s * dp / (dp * dp + p.p_cr * p.p_cr) ** 0.25


def _barrier(p: Params, pc: float, rate: float) -> float:
    if rate >= 0.0:
        return rate
    xi = min(max((pc - p.p_min) / p.p_band, 0.0), 1.0)
    return rate * xi * xi * (3.0 - 2.0 * xi)


def _stop(p: Params, x: float, v: float) -> float:
    if x > p.x_max:
        depth = x - p.x_max
        return -p.k_stop * depth - p.c_stop * min(depth / p.d_stop, 1.0) * v
    if x < 0.0:
        depth = -x
        return p.k_stop * depth - p.c_stop * min(depth / p.d_stop, 1.0) * v
    return 0.0


def rhs(p: Params, y, u1: float, u2: float, f_ext: float):
    """State derivative and (x_ddot, Q1, Q2); u1, u2 already saturated."""
    x, v, p1, p2, s1, s2 = (float(c) for c in y)
    if p.tau_spool > 0.0:
        ds1, ds2 = (u1 - s1) / p.tau_spool, (u2 - s2) / p.tau_spool
    else:
        s1, s2, ds1, ds2 = u1, u2, 0.0, 0.0
    a = (p1 * p.A1 - p2 * p.A2 - p.b * v + f_ext + _stop(p, x, v)) / p.m
    q1 = _flow_in(p.kv1, p, s1, p1)
    q2 = _flow_in(p.kv2, p, s2, p2)
    vol1 = max(p.V01 + p.A1 * x, p.V_min)
    vol2 = max(p.V02 + p.A2 * (p.x_max - x), p.V_min)
    dp1 = _barrier(p, p1, p.beta_e * (q1 - p.A1 * v) / vol1)
    dp2 = _barrier(p, p2, p.beta_e * (q2 + p.A2 * v) / vol2)
    return [v, a, dp1, dp2, ds1, ds2], (a, q1, q2)


def reference_atol(p: Params, scale: float = 1e-12) -> np.ndarray:
    """Tight absolute tolerances per component [m, m/s, Pa, Pa, -, -]."""
    return np.array([scale, scale, scale * p.Ps, scale * p.Ps, scale, scale])


def simulate(
    p: Params,
    inputs: np.ndarray,
    h: float,
    y0=None,
    method: str = "DOP853",
    rtol: float = 1e-10,
    atol=None,
    first_step_carry: bool = False,
):
    """Simulates a piecewise-constant input profile.

    inputs: array (n, 3) of [u_v1, u_v2, F_ext] held over [k*h, (k+1)*h].
    Returns (states (n+1, 6), aux (n, 3) at the end of each step with that step's inputs,
    nfev total). Integration restarts at every communication point, as a co-simulation does.
    """
    inputs = np.asarray(inputs, dtype=float)
    y = initial_state(p, inputs[0, 2]) if y0 is None else np.asarray(y0, dtype=float).copy()
    if atol is None:
        atol = reference_atol(p)
    out = np.empty((len(inputs) + 1, 6))
    aux = np.empty((len(inputs), 3))
    out[0] = y
    nfev = 0
    for k, (u1, u2, f) in enumerate(inputs):
        u1 = min(max(u1, -1.0), 1.0)
        u2 = min(max(u2, -1.0), 1.0)
        sol = solve_ivp(
            lambda t, yy: rhs(p, yy, u1, u2, f)[0],
            (0.0, h),
            y,
            method=method,
            rtol=rtol,
            atol=atol,
            t_eval=None,
            dense_output=False,
        )
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed at step {k}: {sol.message}")
        nfev += sol.nfev
        y = sol.y[:, -1].copy()
        if p.tau_spool <= 0.0:
            y[4], y[5] = u1, u2
        out[k + 1] = y
        aux[k] = rhs(p, y, u1, u2, f)[1]
    return out, aux, nfev


def relative_errors(test: np.ndarray, ref: np.ndarray, floors=(1e-2, 1e-2, 1e5, 1e5)) -> dict:
    """max |test - ref| / max(|ref|, floor) for x, v, P1, P2 (floors in m, m/s, Pa, Pa)."""
    names = ("x", "v", "P1", "P2")
    res = {}
    for i, (n, fl) in enumerate(zip(names, floors)):
        res[n] = float(np.max(np.abs(test[:, i] - ref[:, i]) / np.maximum(np.abs(ref[:, i]), fl)))
    return res
