//! Adaptation bounds from physical quantities: theta1 = 1/m and theta3 = F_n/m (eq. (19)) from a
//! moving-mass range in kg and a load range in N, so an integrator never converts to 1/kg and m/s2 by
//! hand. Used by ImsController (parameter `bounds_from_mass_and_load`) and by fmu-build's parameter-set
//! writer.

use crate::ControllerParams;

/// A moving-mass range \[kg\] and an external-load range \[N\] (load in +x; a load resisting extension is
/// negative).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MassAndLoad {
    pub m_min: f64,
    pub m_max: f64,
    pub f_min: f64,
    pub f_max: f64,
}

/// Bounds of theta1 and theta3: (theta_min_1, theta_max_1, theta_min_3, theta_max_3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThetaBounds {
    pub theta_min_1: f64,
    pub theta_max_1: f64,
    pub theta_min_3: f64,
    pub theta_max_3: f64,
}

impl MassAndLoad {
    /// theta1 in [1/m_max, 1/m_min]; theta3 = F/m over the whole rectangle of masses and loads (its
    /// extremes lie at the corners). Refuses what has no physical meaning, naming the FMU variable.
    pub fn theta_bounds(&self) -> Result<ThetaBounds, (&'static str, f64, &'static str)> {
        let MassAndLoad {
            m_min,
            m_max,
            f_min,
            f_max,
        } = *self;
        if !(m_min.is_finite() && m_min > 0.0) {
            return Err(("m_min", m_min, "must be a finite mass > 0 kg"));
        }
        if !(m_max.is_finite() && m_max >= m_min) {
            return Err(("m_max", m_max, "must be finite and >= m_min"));
        }
        if !f_min.is_finite() {
            return Err(("F_min", f_min, "must be finite"));
        }
        if !(f_max.is_finite() && f_max >= f_min) {
            return Err(("F_max", f_max, "must be finite and >= F_min"));
        }
        let corners = [f_min / m_min, f_min / m_max, f_max / m_min, f_max / m_max];
        Ok(ThetaBounds {
            theta_min_1: 1.0 / m_max,
            theta_max_1: 1.0 / m_min,
            theta_min_3: corners.iter().copied().fold(f64::INFINITY, f64::min),
            theta_max_3: corners.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        })
    }
}

impl ThetaBounds {
    /// `p` with these bounds of theta1 and theta3.
    pub fn applied_to(&self, p: &ControllerParams) -> ControllerParams {
        let mut out = *p;
        out.theta_min[0] = self.theta_min_1;
        out.theta_max[0] = self.theta_max_1;
        out.theta_min[2] = self.theta_min_3;
        out.theta_max[2] = self.theta_max_3;
        out
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn the_default_ranges_give_the_default_theta_bounds() {
        let b = MassAndLoad {
            m_min: 250.0,
            m_max: 600.0,
            f_min: -62.5e3,
            f_max: 62.5e3,
        }
        .theta_bounds()
        .unwrap();
        let d = ControllerParams::default();
        assert_eq!(b.theta_min_1, d.theta_min[0]);
        assert_eq!(b.theta_max_1, d.theta_max[0]);
        assert_eq!(b.theta_min_3, d.theta_min[2]);
        assert_eq!(b.theta_max_3, d.theta_max[2]);
    }

    #[test]
    fn one_sided_loads_keep_their_sign() {
        let b = MassAndLoad {
            m_min: 100.0,
            m_max: 400.0,
            f_min: -40e3,
            f_max: -10e3,
        }
        .theta_bounds()
        .unwrap();
        assert_eq!((b.theta_min_3, b.theta_max_3), (-400.0, -25.0));
        assert_eq!((b.theta_min_1, b.theta_max_1), (1.0 / 400.0, 1.0 / 100.0));
    }

    #[test]
    fn impossible_ranges_name_the_variable() {
        let e = MassAndLoad {
            m_min: 0.0,
            m_max: 1.0,
            f_min: 0.0,
            f_max: 0.0,
        }
        .theta_bounds()
        .unwrap_err();
        assert_eq!(e.0, "m_min");
        let e = MassAndLoad {
            m_min: 2.0,
            m_max: 1.0,
            f_min: 0.0,
            f_max: 0.0,
        }
        .theta_bounds()
        .unwrap_err();
        assert_eq!(e.0, "m_max");
        let e = MassAndLoad {
            m_min: 1.0,
            m_max: 1.0,
            f_min: 1.0,
            f_max: f64::NAN,
        }
        .theta_bounds()
        .unwrap_err();
        assert_eq!(e.0, "F_max");
    }
}
