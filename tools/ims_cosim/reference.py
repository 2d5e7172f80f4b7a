"""What an integrator's master may do to the reference and to the communication step, as the native runner
(tools/ims-runner/src/reference.rs) does it: x_d held by a slower writer, quantized, noisy or with missed
updates, and communication steps drawn at random. The hold and the quantization are the same in both runners;
the noise, the missed updates and the random steps are seeded streams of each runner's own generator (numpy's
PCG64 here), so they agree in their statistics, not sample by sample."""

import numpy as np

from .sensor import quantize

SEED_OFFSET = 0x5EED0F12EF  # the reference's streams are not the sensor's


class Reference:
    """Callable (t, x_d) -> the x_d the controller receives, called once per communication point in order.
    spec: {"hold": s, "quant": m, "noise": m, "miss": probability}, all optional (0 = none); applied in that
    order."""

    def __init__(self, spec, seed=0):
        spec = dict(spec or {})
        unknown = set(spec) - {"hold", "quant", "noise", "miss"}
        if unknown:
            raise KeyError(f"reference: unknown fields {sorted(unknown)}")
        self.hold = float(spec.get("hold", 0.0))
        self.quant = float(spec.get("quant", 0.0))
        self.noise = float(spec.get("noise", 0.0))
        self.miss = float(spec.get("miss", 0.0))
        if min(self.hold, self.quant, self.noise, self.miss) < 0.0 or self.miss > 1.0:
            raise ValueError(f"reference = {spec}: hold, quant and noise must be >= 0, miss in [0, 1]")
        self.rng = np.random.Generator(np.random.PCG64(seed + SEED_OFFSET))
        self.held = None
        self.sent = None

    def __call__(self, t, x_d):
        x = float(x_d)
        if self.hold > 0.0:
            slot = np.floor(t / self.hold + 1e-9)
            if self.held is not None and self.held[0] == slot:
                x = self.held[1]
            else:
                self.held = (slot, x)
        x = quantize(x, self.quant)
        if self.noise > 0.0:
            x += self.noise * self.rng.standard_normal()
        if self.miss > 0.0:
            u = self.rng.uniform()
            if u < self.miss and self.sent is not None:
                x = self.sent
        self.sent = x
        return x


def random_steps(lo, hi, stop, seed=0):
    """Communication steps drawn uniformly in [lo, hi] [s], the last one ending at `stop`."""
    if not (0.0 < lo <= hi):
        raise ValueError(f"step_range = [{lo}, {hi}]: must be 0 < min <= max")
    rng = np.random.Generator(np.random.PCG64(seed + SEED_OFFSET + 1))
    out, t = [], 0.0
    while stop - t > 1e-9 * max(stop, 1.0):
        h = min(float(rng.uniform(lo, hi)), stop - t)
        out.append(h)
        t += h
    return out
