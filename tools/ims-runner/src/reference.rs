//! What an integrator's master may do to the reference and to the communication step: x_d held by a slower
//! writer, quantized, noisy or with missed updates, and communication steps drawn at random. The recorded x_d
//! stays the scenario's own; only what the controller receives changes.

use ims_sensor::quantize;
use rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal, Uniform};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

use crate::error::RunError;

/// The reference as the controller receives it (all optional: the scenario's x_d as it is). Applied in this
/// order: hold, quantization, noise, missed updates.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceConfig {
    /// The writer refreshes x_d every `hold` seconds (at multiples of it), holding it between \[s\]; 0 = none.
    #[serde(default)]
    pub hold: f64,
    /// Resolution of x_d \[m\]; 0 = none.
    #[serde(default)]
    pub quant: f64,
    /// White noise on x_d, standard deviation \[m\].
    #[serde(default)]
    pub noise: f64,
    /// Probability that an update is missed (the previous value repeated) [-].
    #[serde(default)]
    pub miss: f64,
}

/// The reference's perturbation during one run.
pub struct Reference {
    cfg: ReferenceConfig,
    rng: Pcg64,
    held: Option<(f64, f64)>,
    sent: Option<f64>,
}

/// The random stream of the reference is not the sensor's: a fixed offset on the run's seed.
const SEED_OFFSET: u64 = 0x005e_ed0f_12ef;

impl Reference {
    pub fn new(cfg: &ReferenceConfig, seed: u64) -> Result<Reference, RunError> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if !(ok(cfg.hold) && ok(cfg.quant) && ok(cfg.noise) && ok(cfg.miss) && cfg.miss <= 1.0) {
            return Err(RunError::new(format!(
                "reference = {cfg:?}: hold, quant and noise must be finite and >= 0, miss in [0, 1]"
            )));
        }
        Ok(Reference {
            cfg: cfg.clone(),
            rng: Pcg64::seed_from_u64(seed.wrapping_add(SEED_OFFSET)),
            held: None,
            sent: None,
        })
    }

    /// What the controller receives at communication point `t` when the scenario shows `x_d`.
    pub fn receive(&mut self, t: f64, x_d: f64) -> f64 {
        let c = &self.cfg;
        let mut x = x_d;
        if c.hold > 0.0 {
            // Refreshed at the first communication point at or after each multiple of `hold`.
            let slot = (t / c.hold + 1e-9).floor();
            match self.held {
                Some((s, v)) if s == slot => x = v,
                _ => self.held = Some((slot, x)),
            }
        }
        x = quantize(x, c.quant);
        if c.noise > 0.0 {
            let n: f64 = StandardNormal.sample(&mut self.rng);
            x += c.noise * n;
        }
        if c.miss > 0.0 {
            let u: f64 = Uniform::new(0.0, 1.0).map_or(1.0, |d| d.sample(&mut self.rng));
            if let (true, Some(prev)) = (u < c.miss, self.sent) {
                x = prev;
            }
        }
        self.sent = Some(x);
        x
    }
}

/// Communication steps drawn uniformly in [min, max] \[s\], the last one ending at the stop time.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StepRange {
    pub min: f64,
    pub max: f64,
}

/// The communication steps of a run from 0 to `stop`: `step` each, or drawn from `range` with `seed`.
pub fn steps(step: f64, stop: f64, range: Option<&StepRange>, seed: u64) -> Result<Vec<f64>, RunError> {
    let Some(r) = range else {
        let n = (stop / step).round() as usize;
        return Ok(vec![step; n]);
    };
    if !(r.min.is_finite() && r.max.is_finite() && r.min > 0.0 && r.max >= r.min && stop / r.min <= 1e8) {
        return Err(RunError::new(format!(
            "step_range = [{}, {}]: must be finite, 0 < min <= max",
            r.min, r.max
        )));
    }
    let mut rng = Pcg64::seed_from_u64(seed.wrapping_add(SEED_OFFSET).wrapping_add(1));
    let d = Uniform::new_inclusive(r.min, r.max).map_err(|e| RunError::new(format!("step_range: {e}")))?;
    let (mut t, mut out) = (0.0, Vec::new());
    while stop - t > 1e-9 * stop.max(1.0) {
        let h: f64 = d.sample(&mut rng);
        let h = h.min(stop - t);
        out.push(h);
        t += h;
    }
    Ok(out)
}
