"""Sensor model between the plant and the controller: quantization, seeded white noise, extra delay, and the
velocity measured, differentiated from the measured position, or not fed at all.

One reading per communication point t_k = k*h, k = 0, 1, ..., the first from the initial plant state; the
master feeds the controller's inputs at t_k from the reading of t_k (docs/robustness.md, "Sensor model").
From the plant's true (x, x_dot, P1, P2) at t_k:

    x_m[k]  = quantize(x + x_noise*n_x, x_quant)     round to the nearest multiple of x_quant (0 = none),
                                                      ties towards +inf
    P1_m[k] = P1 + p_noise*n_P1,  P2_m[k] = P2 + p_noise*n_P2
    v_m[k]  = x_dot + v_noise*n_v                     velocity = "measured"
            = (x_m[k] - x_m[k-1]) / h, 0 at k = 0     velocity = "difference"
            = 0.0                                     velocity = "unused" (controller velocity_source = 2)

and the controller receives the reading of sample k - delay (the first reading fills the delay line, so the
first `delay` samples all see reading 0). n_x, n_P1, n_P2, n_v are standard normal draws from
numpy.random.Generator(PCG64(seed)), four per sample in that order whichever noise levels are zero, so one
seed gives one noise realization for every setting (the same chain as the Rust crate physics/ims-sensor).
"""

from collections import deque
from dataclasses import asdict, dataclass

import numpy as np

VELOCITY = ("measured", "difference", "unused")


@dataclass(frozen=True)
class SensorSpec:
    """What the sensors do; the default is ideal sensing (identity)."""

    x_quant: float = 0.0  # position resolution (m), 0 = not quantized
    x_noise: float = 0.0  # position noise, rms (m)
    p_noise: float = 0.0  # pressure noise on P1 and P2, rms (Pa)
    velocity: str = "measured"
    v_noise: float = 0.0  # velocity noise, rms (m/s), only with velocity = "measured"
    delay: int = 0  # extra measurement delay, in samples

    def __post_init__(self):
        if self.velocity not in VELOCITY:
            raise ValueError(f"sensor velocity must be one of {VELOCITY}, not {self.velocity!r}")
        for name in ("x_quant", "x_noise", "p_noise", "v_noise"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v >= 0.0):
                raise ValueError(f"sensor {name} must be finite and >= 0, not {v!r}")
        if self.v_noise > 0.0 and self.velocity != "measured":
            raise ValueError("sensor v_noise applies only to velocity = 'measured'")
        if int(self.delay) != self.delay or self.delay < 0:
            raise ValueError(f"sensor delay must be a whole number of samples >= 0, not {self.delay!r}")

    @classmethod
    def from_dict(cls, d):
        unknown = set(d or {}) - set(cls.__dataclass_fields__)
        if unknown:
            raise KeyError(f"unknown sensor setting(s) {sorted(unknown)}; known: {sorted(cls.__dataclass_fields__)}")
        return cls(**(d or {}))

    def to_dict(self):
        return asdict(self)

    @property
    def ideal(self):
        return self == SensorSpec()


def quantize(v, q):
    """v rounded to the nearest multiple of q (ties towards +inf); q = 0 leaves v unchanged."""
    if q == 0.0:
        return v
    return float(np.floor(v / q + 0.5) * q)


class Sensor:
    """Callable `sensor(y) -> [x, x_dot, P1, P2]` as fed to the controller, one call per communication point.

    `history` keeps every reading fed, one row per call (what the controller received)."""

    def __init__(self, spec, h, seed=0):
        self.spec = spec if isinstance(spec, SensorSpec) else SensorSpec.from_dict(spec)
        if not h > 0.0:
            raise ValueError(f"sensor sample time must be > 0, not {h!r}")
        self.h = float(h)
        self.rng = np.random.Generator(np.random.PCG64(seed))
        s = self.spec
        self._scale = np.array([s.x_noise, s.p_noise, s.p_noise, s.v_noise])
        self._line = deque(maxlen=s.delay + 1)
        self._x_prev = None
        self.history = []

    def _read(self, x, x_dot, p1, p2):
        s = self.spec
        n = self.rng.standard_normal(4) * self._scale
        x_m = quantize(x + n[0], s.x_quant)
        p1_m, p2_m = p1 + n[1], p2 + n[2]
        if s.velocity == "measured":
            v = x_dot + n[3]
        elif s.velocity == "difference":
            v = 0.0 if self._x_prev is None else (x_m - self._x_prev) / self.h
        else:
            v = 0.0
        self._x_prev = x_m
        return [float(x_m), float(v), float(p1_m), float(p2_m)]

    def __call__(self, y):
        x, x_dot, p1, p2 = y
        r = self._read(x, x_dot, p1, p2)
        if not self._line:
            self._line.extend([r] * (self.spec.delay + 1))
        else:
            self._line.append(r)
        fed = self._line[0]
        self.history.append(fed)
        return list(fed)
