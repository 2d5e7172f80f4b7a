//! Dormand-Prince 5(4) embedded Runge-Kutta method with PI step-size control, on fixed-size
//! arrays (no heap allocation). Generic in the dimension so it can be tested on linear ODEs.
//!
//! Why this method: see README.md (benchmark). In short, the plant is only mildly stiff
//! (|lambda| <= ~1.1e4 1/s, reached only when a chamber sits at supply/tank pressure with its
//! valve open) while the accuracy target (1e-6 relative, lightly damped 240-370 rad/s
//! hydraulic ringing) dominates the step size; an explicit 5th-order pair with FSAL is then
//! cheaper per unit of accuracy than an implicit method and needs no Jacobian.

use std::fmt;

// Dormand & Prince (1980) coefficients, RK5(4)7M. The nodes c_i are not needed by the
// autonomous plant; they are kept for the order-condition test.
#[allow(dead_code)]
const C2: f64 = 1.0 / 5.0;
#[allow(dead_code)]
const C3: f64 = 3.0 / 10.0;
#[allow(dead_code)]
const C4: f64 = 4.0 / 5.0;
#[allow(dead_code)]
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// 5th-order weights (also row 7 of A: first same as last).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error weights: 5th-order minus embedded 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Step-size controller constants (Hairer-Wanner PI controller for order 5).
const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const ALPHA: f64 = 0.2 - 0.75 * BETA;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;

/// Order of the propagated solution (exposed for tests).
pub const ORDER: u32 = 5;

/// Limits guarding one `integrate` call.
#[derive(Clone, Copy, PartialEq, Debug)]
pub struct Limits {
    /// Maximum number of attempted steps in one call.
    pub max_steps: u32,
    /// Smallest step relative to the interval length before giving up.
    pub min_step_ratio: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_steps: 200_000,
            min_step_ratio: 1e-12,
        }
    }
}

/// Work done by one call.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct StepStats {
    /// Accepted internal steps.
    pub accepted: u32,
    /// Rejected internal steps.
    pub rejected: u32,
    /// Right-hand-side evaluations.
    pub rhs_evals: u32,
}

/// Why an integration failed; the state is left unchanged in every case.
#[derive(Clone, Copy, PartialEq, Debug)]
pub enum SolverError {
    /// The communication step was not finite and positive.
    BadStepSize(f64),
    /// An input was NaN or infinite.
    NonFiniteInput,
    /// The state itself was not finite on entry.
    NonFiniteState,
    /// The step size fell below the allowed minimum at local time `t` \[s\].
    StepSizeUnderflow { t: f64, h: f64 },
    /// More than `Limits::max_steps` steps were needed.
    TooManySteps { t: f64 },
}

impl fmt::Display for SolverError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BadStepSize(h) => write!(f, "communication step {h} s must be finite and > 0"),
            Self::NonFiniteInput => write!(f, "an input is NaN or infinite"),
            Self::NonFiniteState => write!(f, "the plant state is not finite"),
            Self::StepSizeUnderflow { t, h } => {
                write!(
                    f,
                    "step size underflow ({h:e} s) at {t:e} s into the communication step"
                )
            }
            Self::TooManySteps { t } => write!(f, "too many internal steps, stopped {t:e} s into the step"),
        }
    }
}

impl std::error::Error for SolverError {}

#[inline]
fn lin<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    let mut out = *y;
    for (c, k) in terms {
        let hc = h * c;
        for i in 0..N {
            out[i] += hc * k[i];
        }
    }
    out
}

/// RMS error norm with per-component scale atol_i + rtol*max(|y0_i|, |y1_i|).
#[inline]
fn error_norm<const N: usize>(err: &[f64; N], y0: &[f64; N], y1: &[f64; N], rtol: f64, atol: &[f64; N]) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let sc = atol[i] + rtol * y0[i].abs().max(y1[i].abs());
        let r = err[i] / sc;
        s += r * r;
    }
    (s / N as f64).sqrt()
}

/// Integrates dy/dt = f(y) over a time span `span` \[s\] from `y`.
///
/// `h_next` carries the proposed step size between calls (in and out); 0 (or non-finite)
/// requests an automatic initial step. `y` and `h_next` change only on success.
pub fn integrate<const N: usize, F>(
    mut f: F,
    y: &mut [f64; N],
    span: f64,
    h_next: &mut f64,
    rtol: f64,
    atol: &[f64; N],
    limits: &Limits,
) -> Result<StepStats, SolverError>
where
    F: FnMut(&[f64; N]) -> [f64; N],
{
    if !(span.is_finite() && span > 0.0) {
        return Err(SolverError::BadStepSize(span));
    }
    if !y.iter().all(|c| c.is_finite()) {
        return Err(SolverError::NonFiniteState);
    }
    let mut st = StepStats::default();
    let mut yc = *y;
    let mut k1 = f(&yc);
    st.rhs_evals += 1;

    let carried = h_next.is_finite() && *h_next > 0.0;
    let mut h = if carried {
        *h_next
    } else {
        let (h0, evals) = initial_step(&mut f, &yc, &k1, span, rtol, atol);
        st.rhs_evals += evals;
        h0
    };
    let h_min = span * limits.min_step_ratio;
    // The natural step size before it is cut to the span: a short span must not shrink the step size
    // carried to the next call (a 1e-16 s span would otherwise leave 1e-15 s for a 5 ms one). A carried
    // size far below this span's minimum starts at the minimum instead of failing at once.
    let natural = h.max(h_min);
    h = natural.min(span);
    let mut t = 0.0;
    let mut err_old: f64 = 1e-4;
    let mut last_rejected = false;
    let mut steps = 0u32;
    // Step size proposed before the final step was shortened to land on `span`.
    let mut proposed = natural;

    loop {
        let remaining = span - t;
        // Stretch by up to 1 % rather than leave a sliver of a step at the end.
        let last = t + 1.01 * h >= span;
        let hs = if last { remaining } else { h };
        if steps >= limits.max_steps {
            return Err(SolverError::TooManySteps { t });
        }
        if hs < h_min {
            return Err(SolverError::StepSizeUnderflow { t, h: hs });
        }
        steps += 1;

        let k2 = f(&lin(&yc, hs, &[(A21, &k1)]));
        let k3 = f(&lin(&yc, hs, &[(A31, &k1), (A32, &k2)]));
        let k4 = f(&lin(&yc, hs, &[(A41, &k1), (A42, &k2), (A43, &k3)]));
        let k5 = f(&lin(&yc, hs, &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]));
        let k6 = f(&lin(
            &yc,
            hs,
            &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
        ));
        let y5 = lin(&yc, hs, &[(B1, &k1), (B3, &k3), (B4, &k4), (B5, &k5), (B6, &k6)]);
        let k7 = f(&y5);
        st.rhs_evals += 6;

        let mut e = [0.0; N];
        for i in 0..N {
            e[i] = hs * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        }
        let mut err = error_norm(&e, &yc, &y5, rtol, atol);
        let y_ok = y5.iter().all(|c| c.is_finite());
        if !(err.is_finite() && y_ok) {
            err = f64::INFINITY;
        }

        if err <= 1.0 {
            // PI controller (Gustafsson), as in Hairer-Norsett-Wanner's DOPRI5.
            let fac = (err.max(1e-10).powf(ALPHA) / err_old.powf(BETA) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
            let mut h_new = hs / fac;
            if last_rejected {
                h_new = h_new.min(hs);
            }
            err_old = err.max(1e-4);
            last_rejected = false;
            st.accepted += 1;
            t += hs;
            yc = y5;
            k1 = k7;
            if last {
                // A shortened final step says little about the natural step size; a span done in one
                // step with no carried estimate says nothing, so the next call chooses afresh.
                *h_next = if !carried && st.accepted == 1 && st.rejected == 0 && hs >= span {
                    0.0
                } else if hs < proposed {
                    proposed.max(h_new)
                } else {
                    h_new
                };
                *y = yc;
                return Ok(st);
            }
            h = h_new;
            proposed = h;
        } else {
            st.rejected += 1;
            last_rejected = true;
            let fac = if err.is_finite() {
                (err.powf(ALPHA) / SAFETY).min(1.0 / FAC_MIN)
            } else {
                1.0 / FAC_MIN
            };
            h = hs / fac;
            proposed = h;
        }
    }
}

/// Initial step guess (Hairer-Norsett-Wanner, II.4): one explicit Euler probe. Returns the step
/// and the number of right-hand-side evaluations used.
fn initial_step<const N: usize, F>(
    f: &mut F,
    y: &[f64; N],
    k1: &[f64; N],
    span: f64,
    rtol: f64,
    atol: &[f64; N],
) -> (f64, u32)
where
    F: FnMut(&[f64; N]) -> [f64; N],
{
    let mut d0 = 0.0;
    let mut d1 = 0.0;
    for i in 0..N {
        let sc = atol[i] + rtol * y[i].abs();
        d0 += (y[i] / sc).powi(2);
        d1 += (k1[i] / sc).powi(2);
    }
    d0 = (d0 / N as f64).sqrt();
    d1 = (d1 / N as f64).sqrt();
    let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    let h0 = h0.min(span);
    let y1 = lin(y, h0, &[(1.0, k1)]);
    let k2 = f(&y1);
    let mut d2 = 0.0;
    for i in 0..N {
        let sc = atol[i] + rtol * y[i].abs();
        d2 += ((k2[i] - k1[i]) / sc).powi(2);
    }
    d2 = (d2 / N as f64).sqrt() / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(1.0 / (ORDER as f64))
    };
    let h = (100.0 * h0).min(h1).min(span);
    (if h.is_finite() && h > 0.0 { h } else { span * 1e-3 }, 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Order conditions of the 5th-order weights and consistency of the tableau rows.
    #[test]
    fn tableau_satisfies_order_conditions() {
        let c = [0.0, C2, C3, C4, C5, 1.0];
        let rows: [&[f64]; 6] = [
            &[],
            &[A21],
            &[A31, A32],
            &[A41, A42, A43],
            &[A51, A52, A53, A54],
            &[A61, A62, A63, A64, A65],
        ];
        for (i, r) in rows.iter().enumerate() {
            assert!((r.iter().sum::<f64>() - c[i]).abs() < 1e-14, "row {i}");
        }
        let b = [B1, 0.0, B3, B4, B5, B6];
        let sum = |k: i32| -> f64 { b.iter().zip(c.iter()).map(|(b, c)| b * c.powi(k)).sum() };
        for k in 0..5 {
            assert!((sum(k) - 1.0 / f64::from(k + 1)).abs() < 1e-14, "sum b c^{k}");
        }
        // Embedded weights differ from b by e and also sum to one.
        let e = [E1, 0.0, E3, E4, E5, E6, E7];
        assert!(e.iter().sum::<f64>().abs() < 1e-15);
    }
}
