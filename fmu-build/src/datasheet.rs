//! From a cylinder-and-valves datasheet to the parameters of the closed loop: the same cylinder and
//! valves for controller and plant, the controller's adaptation bounds from the mass and load ranges,
//! a consistent start (plant at the controller's pressure reference, at the reference position) and the
//! sample time, and the scenario (one of the paper's cases or the user's own move), checked against what
//! the cylinder can do.

use std::f64::consts::FRAC_PI_4;

use ims_cases::{Case, Move, Reference};
use ims_control::bounds::MassAndLoad;

/// A proportional valve as its datasheet gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Valve {
    /// Flow gain kv of one metering edge, Q = kv*u*sqrt(dP) [m3/(s.Pa0.5)].
    Kv(f64),
    /// Rated flow [m3/s] at the rated pressure drop across one metering edge \[Pa\].
    Rated { flow: f64, dp: f64 },
}

impl Valve {
    /// kv [m3/(s.Pa0.5)] (eq. (3)).
    pub fn kv(self) -> f64 {
        match self {
            Valve::Kv(kv) => kv,
            Valve::Rated { flow, dp } => flow / dp.sqrt(),
        }
    }

    fn check(self, which: &str) -> Result<(), String> {
        let values: &[(&str, f64)] = match &self {
            Valve::Kv(kv) => &[("kv", *kv)][..],
            Valve::Rated { flow, dp } => &[("rated flow", *flow), ("rated pressure drop", *dp)][..],
        };
        for (what, x) in values {
            if !(x.is_finite() && *x > 0.0) {
                return Err(format!("{which} {what} = {x}: must be a finite value > 0"));
            }
        }
        Ok(())
    }

    fn text(self, which: &str) -> String {
        match self {
            Valve::Kv(kv) => format!("m3/(s.Pa0.5): {which}, kv = {kv} from the datasheet"),
            Valve::Rated { flow, dp } => format!("m3/(s.Pa0.5): {which}, {} l/min at {} bar", flow * 6e4, dp * 1e-5),
        }
    }
}

/// A cylinder-and-valves datasheet, in SI units; pressures absolute.
#[derive(Clone, Debug, PartialEq)]
pub struct Datasheet {
    /// Piston (bore) diameter \[m\].
    pub bore: f64,
    /// Rod diameter \[m\].
    pub rod: f64,
    /// Stroke \[m\].
    pub stroke: f64,
    /// Dead volume of the head side at x = 0 (hoses, valve block) \[m3\].
    pub v01: f64,
    /// Dead volume of the rod side at x = stroke \[m3\].
    pub v02: f64,
    /// Supply pressure, absolute \[Pa\].
    pub ps: f64,
    /// Tank pressure, absolute \[Pa\].
    pub pt: f64,
    /// Valve 1 (head side) and valve 2 (rod side).
    pub valve1: Valve,
    pub valve2: Valve,
    /// Nominal moving mass (plant) and the range the controller must cover \[kg\].
    pub mass: f64,
    pub mass_min: f64,
    pub mass_max: f64,
    /// Range of the external load in +x \[N\] (a load resisting extension is negative).
    pub load_min: f64,
    pub load_max: f64,
    /// Viscous friction [N.s/m].
    pub friction: f64,
    /// Sample time of the controller T_s and the communication step of the loop \[s\].
    pub t_s: f64,
    /// Rod-side pressure the controller holds (p2_hold, base_p2) and the plant starts with (P2_0),
    /// absolute \[Pa\].
    pub p2_hold: f64,
    /// Initial piston position \[m\]; None: the scenario's reference at t = 0.
    pub x0: Option<f64>,
}

/// One parameter value of an SSV file.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
}

/// A named value with the text written beside it in the SSV (unit and meaning).
pub type Parameter = (&'static str, Value, String);

/// Distance of the controller's usable stroke from each end \[m\] (its stroke_margin_lo/hi defaults).
const STROKE_MARGIN: f64 = 0.005;

/// What ImsScenario runs: one of the paper's cases, or the user's own move and load (its case 4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scenario {
    Paper(Case),
    Own(Move),
}

impl Scenario {
    pub fn reference(&self, t: f64) -> Reference {
        match self {
            Scenario::Paper(c) => c.reference(t),
            Scenario::Own(m) => m.reference(t),
        }
    }

    /// The default experiment's stop time \[s\]: the paper's, or 1 s after the move and the load.
    pub fn stop_time(&self) -> f64 {
        match self {
            Scenario::Paper(c) => c.stop_time(),
            Scenario::Own(m) => m.end_time() + 1.0,
        }
    }

    fn name(&self) -> String {
        match self {
            Scenario::Paper(c) => format!("the paper's case {}", c.number()),
            Scenario::Own(m) => format!(
                "your move {} m -> {} m with a load of {} N",
                m.x_start, m.x_end, m.f_load
            ),
        }
    }

    /// ImsScenario's parameters.
    pub fn parameters(&self) -> Vec<Parameter> {
        match self {
            Scenario::Paper(c) => vec![(
                "case",
                Value::Integer(c.number()),
                "which of the paper's cases".to_string(),
            )],
            Scenario::Own(m) => vec![
                ("case", Value::Integer(4), "your own move and load".to_string()),
                ("x_start", Value::Real(m.x_start), "m: start of the move".into()),
                ("x_end", Value::Real(m.x_end), "m: end of the move".into()),
                ("t_start", Value::Real(m.t_start), "s: the move starts".into()),
                ("v_move", Value::Real(m.v), "m/s: cruise speed".into()),
                ("a_move", Value::Real(m.a), "m/s2: acceleration and deceleration".into()),
                (
                    "F_load",
                    Value::Real(m.f_load),
                    "N: external load in +x from t_load".into(),
                ),
                ("t_load", Value::Real(m.t_load), "s: the load is applied".into()),
            ],
        }
    }

    /// Extremes of the reference and of the load over the run: (x_lo, x_hi, F_min, F_max).
    fn extremes(&self) -> (f64, f64, f64, f64) {
        let stop = self.stop_time();
        let n = (stop / 1e-3).ceil() as usize;
        let mut e = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64, 0.0f64);
        for k in 0..=n {
            let r = self.reference((k as f64 * 1e-3).min(stop));
            e = (e.0.min(r.x_d), e.1.max(r.x_d), e.2.min(r.f_ext), e.3.max(r.f_ext));
        }
        e
    }
}

impl Datasheet {
    /// The cylinder and valves the FMUs' defaults describe: bore 90 mm, rod 64.8 mm, stroke 600 mm,
    /// 0.5 l dead volumes, 200 bar supply and 3 bar tank (absolute), valves of 106.8 l/min at 10 bar
    /// (kv = 1.78e-6 m3/(s.Pa0.5)), 400 kg (250-600 kg), loads within +-62.5 kN, 2000 N.s/m, T_s = 5 ms,
    /// 31 bar held on the rod side.
    pub fn project_default() -> Self {
        Datasheet {
            bore: 0.09,
            rod: 0.0648,
            stroke: 0.6,
            v01: 5e-4,
            v02: 5e-4,
            ps: 20e6,
            pt: 0.3e6,
            valve1: Valve::Rated { flow: 1.78e-3, dp: 1e6 },
            valve2: Valve::Rated { flow: 1.78e-3, dp: 1e6 },
            mass: 400.0,
            mass_min: 250.0,
            mass_max: 600.0,
            load_min: -62.5e3,
            load_max: 62.5e3,
            friction: 2000.0,
            t_s: 0.005,
            p2_hold: 3.1e6,
            x0: None,
        }
    }

    pub fn a1(&self) -> f64 {
        FRAC_PI_4 * self.bore * self.bore
    }

    pub fn a2(&self) -> f64 {
        FRAC_PI_4 * (self.bore * self.bore - self.rod * self.rod)
    }

    fn check(&self) -> Result<(), String> {
        let positive = [
            ("bore", self.bore),
            ("rod", self.rod),
            ("stroke", self.stroke),
            ("head-side dead volume", self.v01),
            ("rod-side dead volume", self.v02),
            ("supply pressure", self.ps),
            ("mass", self.mass),
            ("minimum mass", self.mass_min),
            ("sample time", self.t_s),
            ("rod-side holding pressure", self.p2_hold),
        ];
        for (what, x) in positive {
            if !(x.is_finite() && x > 0.0) {
                return Err(format!("{what} = {x}: must be a finite value > 0"));
            }
        }
        self.valve1.check("valve 1")?;
        self.valve2.check("valve 2")?;
        let x0_ok = match self.x0 {
            None => true,
            Some(x) => x.is_finite() && (0.0..=self.stroke).contains(&x),
        };
        let rules = [
            (
                self.rod < self.bore,
                format!("rod {} m must be thinner than the bore {} m", self.rod, self.bore),
            ),
            (
                self.pt.is_finite() && self.pt >= 0.0,
                format!("tank pressure {} Pa (absolute) must be >= 0", self.pt),
            ),
            (
                self.ps > self.pt,
                format!(
                    "supply pressure {} Pa must exceed the tank pressure {} Pa",
                    self.ps, self.pt
                ),
            ),
            (
                self.p2_hold > self.pt && self.p2_hold < self.ps,
                format!(
                    "rod-side holding pressure {} Pa must lie between tank {} Pa and supply {} Pa",
                    self.p2_hold, self.pt, self.ps
                ),
            ),
            (
                (1e-4..=0.1).contains(&self.t_s),
                format!("sample time {} s must lie in [0.1, 100] ms", self.t_s),
            ),
            (
                x0_ok,
                format!(
                    "initial position {:?} m must lie in the stroke [0, {}] m",
                    self.x0, self.stroke
                ),
            ),
            (
                self.mass_max.is_finite() && self.mass_max >= self.mass_min,
                format!(
                    "maximum mass {} kg must be >= the minimum {} kg",
                    self.mass_max, self.mass_min
                ),
            ),
            (
                (self.mass_min..=self.mass_max).contains(&self.mass),
                format!(
                    "mass {} kg must lie in [{}, {}] kg",
                    self.mass, self.mass_min, self.mass_max
                ),
            ),
            (
                self.load_min.is_finite() && self.load_max.is_finite() && self.load_max >= self.load_min,
                format!(
                    "load range [{}, {}] N must be finite and ordered",
                    self.load_min, self.load_max
                ),
            ),
            (
                self.friction.is_finite() && self.friction >= 0.0,
                format!("friction {} N.s/m must be >= 0", self.friction),
            ),
        ];
        match rules.into_iter().find(|(ok, _)| !ok) {
            Some((_, e)) => Err(e),
            None => Ok(()),
        }
    }

    /// Why this cylinder cannot run `scenario`, with the numbers: a load beyond A1*(Ps - Pt) (resisting
    /// extension) or A2*(Ps - Pt) (assisting it), or a reference outside the controller's usable stroke.
    pub fn check_scenario(&self, scenario: &Scenario) -> Result<(), String> {
        self.check()?;
        if let Scenario::Own(m) = scenario {
            m.check()?;
        }
        let (x_lo, x_hi, f_min, f_max) = scenario.extremes();
        let dp = self.ps - self.pt;
        let (push, pull) = (self.a1() * dp, self.a2() * dp);
        let (lo, hi) = (STROKE_MARGIN, self.stroke - STROKE_MARGIN);
        let mut why = Vec::new();
        if -f_min > push {
            why.push(format!(
                "its load of {f_min:.0} N resists extension beyond the cylinder's capacity A1*(Ps - Pt) = {push:.0} N \
                 (bore {} mm, Ps - Pt = {} bar)",
                self.bore * 1e3,
                dp * 1e-5
            ));
        }
        if f_max > pull {
            why.push(format!(
                "its load of {f_max:.0} N pulls beyond the rod side's capacity A2*(Ps - Pt) = {pull:.0} N (rod {} mm, Ps - Pt = {} bar)",
                self.rod * 1e3,
                dp * 1e-5
            ));
        }
        if x_lo < lo - 1e-12 || x_hi > hi + 1e-12 {
            why.push(format!(
                "its reference spans [{x_lo}, {x_hi}] m, outside the usable stroke [{lo}, {hi}] m (stroke {} mm less {} mm at each end)",
                self.stroke * 1e3,
                STROKE_MARGIN * 1e3
            ));
        }
        if why.is_empty() {
            return Ok(());
        }
        Err(format!(
            "this cylinder cannot run {}: {}; choose another case or give your own move and load (--move-to-mm, --load-n, ...)",
            scenario.name(),
            why.join("; ")
        ))
    }

    /// Parameters common to controller and plant: the cylinder's geometry, the pressures and the valves.
    fn shared(&self) -> Vec<Parameter> {
        vec![
            (
                "A1",
                Value::Real(self.a1()),
                format!("m2: head-side piston area, bore {} mm", self.bore * 1e3),
            ),
            (
                "A2",
                Value::Real(self.a2()),
                format!("m2: rod-side annulus area, rod {} mm", self.rod * 1e3),
            ),
            (
                "V01",
                Value::Real(self.v01),
                "m3: head-side dead volume at x = 0".into(),
            ),
            (
                "V02",
                Value::Real(self.v02),
                "m3: rod-side dead volume at x = x_max".into(),
            ),
            ("x_max", Value::Real(self.stroke), "m: stroke".into()),
            ("Ps", Value::Real(self.ps), "Pa, absolute: supply pressure".into()),
            ("Pt", Value::Real(self.pt), "Pa, absolute: tank pressure".into()),
            ("kv1", Value::Real(self.valve1.kv()), self.valve1.text("valve 1")),
            ("kv2", Value::Real(self.valve2.kv()), self.valve2.text("valve 2")),
        ]
    }

    /// The plant's parameter set, starting at rest at `x0` (or the scenario's first reference) with the
    /// rod side at the controller's holding pressure.
    pub fn plant(&self, scenario: &Scenario) -> Result<Vec<Parameter>, String> {
        self.check()?;
        let (x0, why) = match self.x0 {
            Some(x) => (x, "m: initial position (given)".to_string()),
            None => (
                scenario.reference(0.0).x_d,
                "m: initial position = the reference at t = 0".to_string(),
            ),
        };
        let mut p = self.shared();
        p.push(("m", Value::Real(self.mass), "kg: moving mass".into()));
        p.push(("b", Value::Real(self.friction), "N.s/m: viscous friction".into()));
        p.push(("x0", Value::Real(x0), why));
        p.push((
            "P2_0",
            Value::Real(self.p2_hold),
            "Pa, absolute: initial rod-side pressure = the controller's p2_hold".into(),
        ));
        Ok(p)
    }

    /// The controller's parameter set: the same cylinder and valves, the sample time, the rod-side
    /// pressure reference, and the adaptation bounds derived from the mass and load ranges
    /// (theta1 = 1/m, theta3 = F/m, theta2 = b/m; eq. (19)).
    pub fn controller(&self) -> Result<Vec<Parameter>, String> {
        self.check()?;
        let b = MassAndLoad {
            m_min: self.mass_min,
            m_max: self.mass_max,
            f_min: self.load_min,
            f_max: self.load_max,
        }
        .theta_bounds()
        .map_err(|(name, value, rule)| format!("{name} = {value}: {rule}"))?;
        let theta2 = self.friction / self.mass;
        let theta2_max = f64::max(20.0, 2.0 * self.friction / self.mass_min);
        let mut p = self.shared();
        p.extend([
            (
                "T_s",
                Value::Real(self.t_s),
                "s: sample time (the loop's communication step)".into(),
            ),
            (
                "p2_hold",
                Value::Real(self.p2_hold),
                "Pa, absolute: rod pressure held by valve 2 (the plant starts there)".into(),
            ),
            (
                "base_p2",
                Value::Real(self.p2_hold),
                "Pa, absolute: mode 4's rod pressure reference, the same".into(),
            ),
            (
                "theta_min_1",
                Value::Real(b.theta_min_1),
                format!("1/kg: 1/m_max, m_max = {} kg", self.mass_max),
            ),
            (
                "theta_max_1",
                Value::Real(b.theta_max_1),
                format!("1/kg: 1/m_min, m_min = {} kg", self.mass_min),
            ),
            (
                "theta_hat_0_1",
                Value::Real(1.0 / self.mass),
                format!("1/kg: 1/m, m = {} kg", self.mass),
            ),
            ("theta_min_2", Value::Real(0.0), "1/s: b/m >= 0".into()),
            ("theta_max_2", Value::Real(theta2_max), "1/s: max(20, 2 b/m_min)".into()),
            (
                "theta_hat_0_2",
                Value::Real(theta2),
                format!("1/s: b/m, b = {} N.s/m", self.friction),
            ),
            (
                "theta_min_3",
                Value::Real(b.theta_min_3),
                format!(
                    "m/s2: least F/m over loads [{}, {}] N and the mass range",
                    self.load_min, self.load_max
                ),
            ),
            (
                "theta_max_3",
                Value::Real(b.theta_max_3),
                "m/s2: greatest F/m over the same ranges".into(),
            ),
            (
                "theta_hat_0_3",
                Value::Real(0.0f64.clamp(b.theta_min_3, b.theta_max_3)),
                "m/s2: no load assumed at the start (within the bounds)".into(),
            ),
            (
                "m_min",
                Value::Real(self.mass_min),
                "kg: the mass range the bounds come from".into(),
            ),
            ("m_max", Value::Real(self.mass_max), "kg".into()),
            (
                "F_min",
                Value::Real(self.load_min),
                "N: the load range the bounds come from".into(),
            ),
            ("F_max", Value::Real(self.load_max), "N".into()),
        ]);
        Ok(p)
    }
}
