//! Plant parameters (paper eqs (1)-(4), design defaults) and their validation.

use serde::{Deserialize, Serialize};
use std::fmt;

/// All plant parameters, SI units. Field names match the FMU variable names.
///
/// Areas follow the project's reading of the paper (bore 90 mm, rod 64.8 mm;
/// the paper's "cm" is a misprint).
#[allow(non_snake_case)]
#[derive(Clone, Copy, PartialEq, Debug, Serialize, Deserialize)]
pub struct PlantParams {
    /// Moving mass, eq. (1) \[kg\].
    pub m: f64,
    /// Viscous friction coefficient, eq. (1) [N*s/m].
    pub b: f64,
    /// Piston (head side) area, eqs (1)-(2) [m^2].
    pub A1: f64,
    /// Annulus (rod side) area, eqs (1)-(2) [m^2].
    pub A2: f64,
    /// Effective bulk modulus, eq. (2) \[Pa\].
    pub beta_e: f64,
    /// Flow gain of valve 1 (head side), eq. (3) [m^3/(s*sqrt(Pa))].
    pub kv1: f64,
    /// Flow gain of valve 2 (rod side), eq. (3) [m^3/(s*sqrt(Pa))].
    pub kv2: f64,
    /// Dead volume of chamber 1 at x = 0, eq. (2) [m^3].
    pub V01: f64,
    /// Dead volume of chamber 2 at x = x_max, eq. (2) [m^3].
    pub V02: f64,
    /// Stroke, eq. (2) \[m\].
    pub x_max: f64,
    /// Supply pressure, eq. (4) \[Pa\].
    pub Ps: f64,
    /// Tank pressure, eq. (4) \[Pa\].
    pub Pt: f64,
    /// Spool time constant of the first-order valve lag \[s\]; 0 = static valve as in eq. (3).
    pub tau_spool: f64,
    /// Orifice regularization pressure of eq. (3): below |dP| ~ p_cr the law turns linear \[Pa\].
    pub p_cr: f64,
    /// Cavitation floor: chamber pressures do not fall below it \[Pa\].
    pub p_min: f64,
    /// Width of the smooth barrier above `p_min` in which falling pressure rates are damped \[Pa\].
    pub p_band: f64,
    /// Lower bound of the chamber volumes of eq. (2) [m^3].
    pub V_min: f64,
    /// End-stop spring stiffness, acting beyond [0, x_max] only [N/m].
    pub k_stop: f64,
    /// End-stop damping coefficient at full engagement [N*s/m].
    pub c_stop: f64,
    /// Penetration over which the end-stop damping ramps from 0 to `c_stop` \[m\].
    pub d_stop: f64,
    /// Initial piston position \[m\], must lie in [0, x_max].
    pub x0: f64,
    /// Initial rod-side pressure \[Pa\].
    pub P2_0: f64,
    /// Start at static equilibrium with the initial load (P1 from P2_0), else P1 = P2_0.
    pub init_equilibrium: bool,
    /// Coulomb friction force \[N\], smooth: -F_c*tanh(v/v_c) in eq. (1); 0 = none.
    pub F_c: f64,
    /// Velocity over which the Coulomb friction builds up (tanh scale) [m/s].
    pub v_c: f64,
    /// Spool overlap of both valves, a fraction of the spool stroke [-]: no flow while |u| <= overlap,
    /// the full stroke still gives the rated flow (opening (|u| - overlap)/(1 - overlap)); 0 = none.
    pub overlap: f64,
    /// Internal leakage across the piston, from chamber 1 to chamber 2: C_leak*(P1 - P2) [m^3/(s*Pa)].
    pub C_leak: f64,
}

impl Default for PlantParams {
    fn default() -> Self {
        let bore = 0.090_f64;
        let rod = 0.0648_f64;
        let a1 = std::f64::consts::FRAC_PI_4 * bore * bore;
        let a2 = a1 - std::f64::consts::FRAC_PI_4 * rod * rod;
        Self {
            m: 400.0,
            b: 2000.0,
            A1: a1,
            A2: a2,
            beta_e: 1.0e9,
            kv1: 1.78e-6,
            kv2: 1.78e-6,
            V01: 5e-4,
            V02: 5e-4,
            x_max: 0.6,
            Ps: 20e6,
            Pt: 0.3e6,
            tau_spool: 0.0,
            p_cr: 1e5,
            // 0.2 bar: roughly where dissolved air leaves mineral oil; well below Pt.
            p_min: 2e4,
            p_band: 1e5,
            // 10 ml: only reached ~8 cm beyond a stop, i.e. never with the stops in place.
            V_min: 1e-5,
            // 1e9 N/m: 0.13 mm penetration under the largest hydraulic force Ps*A1.
            k_stop: 1e9,
            // close to critical damping of the mass on k_stop (2*sqrt(k*m) = 1.26e6).
            c_stop: 1e6,
            d_stop: 1e-4,
            x0: 0.1,
            P2_0: 2e6,
            init_equilibrium: true,
            F_c: 0.0,
            v_c: 1e-3,
            overlap: 0.0,
            C_leak: 0.0,
        }
    }
}

/// A parameter that failed validation, with its name, value and the violated rule.
#[derive(Clone, Copy, PartialEq, Debug)]
pub struct ParamError {
    /// Parameter name as in [`PlantParams`] / the FMU.
    pub name: &'static str,
    /// Offending value.
    pub value: f64,
    /// Rule that was violated.
    pub rule: &'static str,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid parameter {} = {}: {}", self.name, self.value, self.rule)
    }
}

impl std::error::Error for ParamError {}

fn check(ok: bool, name: &'static str, value: f64, rule: &'static str) -> Result<(), ParamError> {
    if ok && value.is_finite() {
        Ok(())
    } else if !value.is_finite() {
        Err(ParamError {
            name,
            value,
            rule: "must be finite",
        })
    } else {
        Err(ParamError { name, value, rule })
    }
}

impl PlantParams {
    /// Checks every parameter; the error names the first offending one.
    pub fn validate(&self) -> Result<(), ParamError> {
        let p = self;
        check(p.m > 0.0, "m", p.m, "must be > 0")?;
        check(p.b >= 0.0, "b", p.b, "must be >= 0")?;
        check(p.A1 > 0.0, "A1", p.A1, "must be > 0")?;
        check(p.A2 > 0.0, "A2", p.A2, "must be > 0")?;
        check(p.A2 < p.A1, "A2", p.A2, "must be < A1 (rod side is the annulus)")?;
        check(p.beta_e > 0.0, "beta_e", p.beta_e, "must be > 0")?;
        check(p.kv1 > 0.0, "kv1", p.kv1, "must be > 0")?;
        check(p.kv2 > 0.0, "kv2", p.kv2, "must be > 0")?;
        check(p.V01 > 0.0, "V01", p.V01, "must be > 0")?;
        check(p.V02 > 0.0, "V02", p.V02, "must be > 0")?;
        check(p.x_max > 0.0, "x_max", p.x_max, "must be > 0")?;
        check(p.Pt >= 0.0, "Pt", p.Pt, "must be >= 0")?;
        check(p.Ps > p.Pt, "Ps", p.Ps, "must be > Pt")?;
        check(p.tau_spool >= 0.0, "tau_spool", p.tau_spool, "must be >= 0")?;
        check(p.p_cr > 0.0, "p_cr", p.p_cr, "must be > 0")?;
        check(p.p_min >= 0.0, "p_min", p.p_min, "must be >= 0")?;
        check(p.p_min < p.Pt, "p_min", p.p_min, "must be < Pt")?;
        check(p.p_band > 0.0, "p_band", p.p_band, "must be > 0")?;
        check(p.V_min > 0.0, "V_min", p.V_min, "must be > 0")?;
        check(
            p.V_min <= p.V01.min(p.V02),
            "V_min",
            p.V_min,
            "must be <= min(V01, V02)",
        )?;
        check(p.k_stop > 0.0, "k_stop", p.k_stop, "must be > 0")?;
        check(p.c_stop >= 0.0, "c_stop", p.c_stop, "must be >= 0")?;
        check(p.d_stop > 0.0, "d_stop", p.d_stop, "must be > 0")?;
        check(p.F_c >= 0.0, "F_c", p.F_c, "must be >= 0")?;
        check(p.v_c > 0.0, "v_c", p.v_c, "must be > 0")?;
        check(
            (0.0..0.5).contains(&p.overlap),
            "overlap",
            p.overlap,
            "must be in [0, 0.5)",
        )?;
        check(p.C_leak >= 0.0, "C_leak", p.C_leak, "must be >= 0")?;
        check((0.0..=p.x_max).contains(&p.x0), "x0", p.x0, "must lie in [0, x_max]")?;
        check(p.P2_0 >= p.p_min, "P2_0", p.P2_0, "must be >= p_min")?;
        check(
            p.P2_0 <= p.Ps,
            "P2_0",
            p.P2_0,
            "must be <= Ps (a chamber cannot start above supply pressure)",
        )?;
        Ok(())
    }

    /// Hydraulic stiffness with both valves closed, k_h = beta_e*(A1^2/V1 + A2^2/V2) [N/m]
    /// (linearization of eqs (1)-(2) about rest at position `x` \[m\]).
    pub fn hydraulic_stiffness(&self, x: f64) -> f64 {
        let v1 = self.V01 + self.A1 * x;
        let v2 = self.V02 + self.A2 * (self.x_max - x);
        self.beta_e * (self.A1 * self.A1 / v1 + self.A2 * self.A2 / v2)
    }
}
