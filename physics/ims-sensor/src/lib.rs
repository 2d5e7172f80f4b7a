//! The measurement chain between the plant and the controller of a closed-loop study.
//!
//! A real IMS does not hand its controller the plant's exact state: the position transducer has a finite
//! resolution and noise, pressure transducers are noisy, the loop has computation and bus delays, and many
//! machines have no velocity sensor at all. [`Sensor`] turns the plant's true signals into what the
//! controller would read, once per master step:
//!
//! 1. `x_m = q * floor((x + n_x) / q + 1/2)`: white noise `n_x ~ N(0, x_noise)`, then rounding to the
//!    nearest multiple of `x_quant` (`q`; 0 = no quantization; halves round up, on every platform and in
//!    the Python twin `tools/ims_cosim/sensor.py`).
//! 2. `P_i,m = P_i + n_P`, `n_P ~ N(0, p_noise)`, independently for P1 and P2.
//! 3. The velocity signal: the measured `x_dot + n_v` ([`Velocity::Measured`]), the backward difference of
//!    the measured position `(x_m[k] - x_m[k-1]) / h` ([`Velocity::Difference`]; 0 at the first sample), or
//!    0 ([`Velocity::Unused`]: the controller estimates velocity itself, `velocity_source = 2`).
//! 4. A delay line of `delay` samples: the controller receives the reading taken `delay` master steps
//!    earlier; the first reading fills the line.
//!
//! Every sample draws four standard normals in the order x, P1, P2, v from a PCG64 stream seeded by the
//! run's seed, whichever noise levels are zero, so one seed gives one noise realization for any setting.

#![forbid(unsafe_code)]

use std::collections::VecDeque;
use std::fmt;

use rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64;

/// Longest supported measurement delay \[samples\]: far beyond any real loop, small enough to bound memory.
pub const MAX_DELAY: usize = 10_000;

/// Where the controller's `x_dot` input comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Velocity {
    /// A velocity sensor: the true velocity plus noise `v_noise`.
    Measured,
    /// The backward difference of the measured (noisy, quantized) position over the master step.
    Difference,
    /// No velocity signal: 0 is fed (the controller runs with `velocity_source = 2`).
    Unused,
}

impl Velocity {
    /// Parses the names used in campaign specs: "measured", "difference", "unused".
    pub fn from_name(name: &str) -> Option<Velocity> {
        match name {
            "measured" => Some(Velocity::Measured),
            "difference" => Some(Velocity::Difference),
            "unused" => Some(Velocity::Unused),
            _ => None,
        }
    }
}

/// Settings of the measurement chain. `Default` is an ideal sensor: exact, undelayed, measured velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorParams {
    /// Position resolution `q` \[m\]; 0 = none.
    pub x_quant: f64,
    /// Position noise, standard deviation \[m\].
    pub x_noise: f64,
    /// Pressure noise on P1 and P2, standard deviation \[Pa\].
    pub p_noise: f64,
    /// Velocity-sensor noise, standard deviation [m/s] (used with [`Velocity::Measured`]).
    pub v_noise: f64,
    /// Extra measurement delay [samples of the master step].
    pub delay: usize,
    /// Source of the velocity signal.
    pub velocity: Velocity,
}

impl Default for SensorParams {
    fn default() -> Self {
        SensorParams {
            x_quant: 0.0,
            x_noise: 0.0,
            p_noise: 0.0,
            v_noise: 0.0,
            delay: 0,
            velocity: Velocity::Measured,
        }
    }
}

/// A setting the sensor refuses, with its name and value.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorError {
    /// The offending field of [`SensorParams`] (or `h` for a step size).
    pub name: &'static str,
    /// Its value.
    pub value: f64,
    /// What it must be.
    pub rule: &'static str,
}

impl fmt::Display for SensorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "sensor parameter '{}' = {} {}", self.name, self.value, self.rule)
    }
}

impl std::error::Error for SensorError {}

/// The plant's true signals at one communication point (SI units: m, m/s, Pa).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Signals {
    /// Position \[m\].
    pub x: f64,
    /// Velocity [m/s].
    pub x_dot: f64,
    /// Head-side pressure \[Pa\].
    pub p1: f64,
    /// Rod-side pressure \[Pa\].
    pub p2: f64,
}

/// The measurement chain's state: noise stream, last measured position, delay line.
#[derive(Clone, Debug)]
pub struct Sensor {
    params: SensorParams,
    seed: u64,
    rng: Pcg64,
    last_x: Option<f64>,
    line: VecDeque<Signals>,
}

fn check(ok: bool, name: &'static str, value: f64, rule: &'static str) -> Result<(), SensorError> {
    if ok {
        Ok(())
    } else {
        Err(SensorError { name, value, rule })
    }
}

fn nonnegative(name: &'static str, value: f64) -> Result<(), SensorError> {
    check(
        value.is_finite() && value >= 0.0,
        name,
        value,
        "must be finite and >= 0",
    )
}

impl Sensor {
    /// A sensor with the given settings and noise seed; refuses negative or non-finite settings.
    pub fn new(params: SensorParams, seed: u64) -> Result<Sensor, SensorError> {
        nonnegative("x_quant", params.x_quant)?;
        nonnegative("x_noise", params.x_noise)?;
        nonnegative("p_noise", params.p_noise)?;
        nonnegative("v_noise", params.v_noise)?;
        check(
            params.delay <= MAX_DELAY,
            "delay",
            params.delay as f64,
            "must be <= 10000 samples",
        )?;
        Ok(Sensor {
            params,
            seed,
            rng: Pcg64::seed_from_u64(seed),
            last_x: None,
            line: VecDeque::with_capacity(params.delay + 1),
        })
    }

    /// The settings.
    pub fn params(&self) -> &SensorParams {
        &self.params
    }

    /// Back to the state right after [`Sensor::new`]: same seed, empty history.
    pub fn reset(&mut self) {
        self.rng = Pcg64::seed_from_u64(self.seed);
        self.last_x = None;
        self.line.clear();
    }

    /// One reading at a communication point, `h` \[s\] after the previous one (any value at the first).
    /// Returns what the controller receives: this reading delayed by `delay` samples.
    pub fn sample(&mut self, truth: Signals, h: f64) -> Result<Signals, SensorError> {
        let p = self.params;
        let mut normal = || -> f64 { StandardNormal.sample(&mut self.rng) };
        let (n_x, n_p1, n_p2, n_v) = (normal(), normal(), normal(), normal());
        let x_m = quantize(truth.x + p.x_noise * n_x, p.x_quant);
        let x_dot = match p.velocity {
            Velocity::Measured => truth.x_dot + p.v_noise * n_v,
            Velocity::Unused => 0.0,
            Velocity::Difference => match self.last_x {
                None => 0.0,
                Some(prev) => {
                    check(h.is_finite() && h > 0.0, "h", h, "(step size) must be finite and > 0")?;
                    (x_m - prev) / h
                }
            },
        };
        self.last_x = Some(x_m);
        let reading = Signals {
            x: x_m,
            x_dot,
            p1: truth.p1 + p.p_noise * n_p1,
            p2: truth.p2 + p.p_noise * n_p2,
        };
        if self.line.is_empty() {
            self.line.extend(std::iter::repeat_n(reading, p.delay));
        }
        self.line.push_back(reading);
        Ok(self.line.pop_front().unwrap_or(reading))
    }
}

/// `x` rounded to the nearest multiple of `q` (halves up); `q = 0` leaves it as it is.
pub fn quantize(x: f64, q: f64) -> f64 {
    if q > 0.0 {
        q * (x / q + 0.5).floor()
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn truth(k: usize) -> Signals {
        Signals {
            x: 0.1 + 1e-4 * k as f64,
            x_dot: 0.02,
            p1: 5e6 + k as f64,
            p2: 3e6 - k as f64,
        }
    }

    #[test]
    fn ideal_sensor_passes_the_truth_through() {
        let mut s = Sensor::new(SensorParams::default(), 1).unwrap();
        for k in 0..10 {
            assert_eq!(s.sample(truth(k), 0.005).unwrap(), truth(k));
        }
    }

    #[test]
    fn quantization_rounds_to_the_nearest_step_halves_up() {
        assert_eq!(quantize(1.4e-6, 1e-6), 1e-6);
        assert!((quantize(1.6e-6, 1e-6) - 2e-6).abs() < 1e-18);
        assert!((quantize(2.5, 1.0) - 3.0).abs() < 1e-15);
        assert!((quantize(-2.5, 1.0) + 2.0).abs() < 1e-15);
        assert_eq!(quantize(0.123456789, 0.0), 0.123456789);
        for i in -1000..1000 {
            let x = i as f64 * 3.7e-7;
            assert!((quantize(x, 1e-6) - x).abs() <= 0.5e-6 + 1e-18);
        }
    }

    #[test]
    fn delay_hands_on_the_reading_of_delay_samples_earlier() {
        let params = SensorParams {
            delay: 3,
            ..SensorParams::default()
        };
        let mut s = Sensor::new(params, 1).unwrap();
        let got: Vec<Signals> = (0..8).map(|k| s.sample(truth(k), 0.005).unwrap()).collect();
        for (k, g) in got.iter().enumerate() {
            assert_eq!(*g, truth(k.saturating_sub(3)));
        }
    }

    #[test]
    fn difference_is_the_backward_difference_of_the_quantized_position() {
        let params = SensorParams {
            x_quant: 1e-6,
            velocity: Velocity::Difference,
            ..SensorParams::default()
        };
        let mut s = Sensor::new(params, 1).unwrap();
        let h = 0.005;
        let first = s.sample(truth(0), h).unwrap();
        assert_eq!(first.x_dot, 0.0);
        let mut prev = first.x;
        for k in 1..20 {
            let m = s.sample(truth(k), h).unwrap();
            assert_eq!(m.x, quantize(truth(k).x, 1e-6));
            assert_eq!(m.x_dot, (m.x - prev) / h);
            assert!((m.x_dot - 1e-4 / h).abs() < 2e-6 / h);
            prev = m.x;
        }
    }

    #[test]
    fn unused_velocity_feeds_zero() {
        let params = SensorParams {
            velocity: Velocity::Unused,
            v_noise: 1.0,
            ..SensorParams::default()
        };
        let mut s = Sensor::new(params, 1).unwrap();
        assert_eq!(s.sample(truth(3), 0.005).unwrap().x_dot, 0.0);
    }

    #[test]
    fn noise_has_the_requested_spread_and_is_reproducible() {
        let params = SensorParams {
            x_noise: 5e-6,
            p_noise: 5e4,
            v_noise: 2e-3,
            ..SensorParams::default()
        };
        let run = |seed| {
            let mut s = Sensor::new(params, seed).unwrap();
            (0..20_000)
                .map(|_| s.sample(truth(0), 0.005).unwrap())
                .collect::<Vec<_>>()
        };
        let a = run(7);
        assert_eq!(a, run(7));
        assert_ne!(a, run(8));
        let rms = |f: &dyn Fn(&Signals) -> f64| (a.iter().map(|m| f(m).powi(2)).sum::<f64>() / a.len() as f64).sqrt();
        let t = truth(0);
        for (got, want) in [
            (rms(&|m| m.x - t.x), 5e-6),
            (rms(&|m| m.p1 - t.p1), 5e4),
            (rms(&|m| m.p2 - t.p2), 5e4),
            (rms(&|m| m.x_dot - t.x_dot), 2e-3),
        ] {
            // 20,000 samples: the rms estimate's relative standard error is 0.5 %.
            assert!((got / want - 1.0).abs() < 0.03, "rms {got} vs {want}");
        }
    }

    #[test]
    fn reset_replays_the_same_readings() {
        let params = SensorParams {
            x_noise: 5e-6,
            delay: 2,
            velocity: Velocity::Difference,
            ..SensorParams::default()
        };
        let mut s = Sensor::new(params, 3).unwrap();
        let a: Vec<_> = (0..50).map(|k| s.sample(truth(k), 0.005).unwrap()).collect();
        s.reset();
        let b: Vec<_> = (0..50).map(|k| s.sample(truth(k), 0.005).unwrap()).collect();
        assert_eq!(a, b);
    }

    #[test]
    fn refuses_nonsense_settings_by_name() {
        let bad = |p: SensorParams| Sensor::new(p, 0).unwrap_err().name;
        let d = SensorParams::default();
        assert_eq!(bad(SensorParams { x_quant: -1e-6, ..d }), "x_quant");
        assert_eq!(bad(SensorParams { x_noise: f64::NAN, ..d }), "x_noise");
        assert_eq!(
            bad(SensorParams {
                p_noise: f64::INFINITY,
                ..d
            }),
            "p_noise"
        );
        assert_eq!(bad(SensorParams { v_noise: -1.0, ..d }), "v_noise");
        assert_eq!(
            bad(SensorParams {
                delay: MAX_DELAY + 1,
                ..d
            }),
            "delay"
        );
        let mut s = Sensor::new(
            SensorParams {
                velocity: Velocity::Difference,
                ..d
            },
            0,
        )
        .unwrap();
        s.sample(truth(0), 0.005).unwrap();
        assert_eq!(s.sample(truth(1), 0.0).unwrap_err().name, "h");
    }
}
