//! Nonlinear model of a hydraulic independent metering system (IMS): one differential cylinder
//! fed by two 3/3 proportional valves, after the paper's eqs (1)-(4), made numerically robust
//! (regularized orifice with reverse flow, cavitation floor, volume floor, end stops, optional
//! spool lag) and integrated by an error-controlled Dormand-Prince 5(4) method over each
//! communication step with the inputs held.
//!
//! Units: SI throughout (m, m/s, Pa, N, m^3/s).
//! Sign convention (both valves alike): u > 0 connects a chamber to supply, u < 0 to tank;
//! Q1, Q2 are flows INTO the chambers; F_ext acts in +x (a load resisting extension is negative).
//!
//! ```
//! use ims_hydraulics::{Plant, PlantInputs, PlantParams, PlantState, Tolerance, DEFAULT_TOLERANCE};
//! let p = PlantParams::default();
//! let mut plant = Plant::new(PlantState::initial(&p, 0.0).unwrap());
//! let tol = Tolerance::scaled(DEFAULT_TOLERANCE, &p);
//! let u = PlantInputs { u_v1: 0.2, u_v2: -0.2, F_ext: 0.0 };
//! plant.advance(&p, &u, 0.005, &tol).unwrap();
//! assert!(plant.state.v > 0.0);
//! ```

pub mod equations;
pub mod integrator;
pub mod jacobian;
pub mod orifice;
pub mod params;
pub mod plant;
pub mod profiles;
pub mod state;

pub use equations::derivatives;
pub use integrator::{Limits, SolverError, StepStats};
pub use jacobian::directional_derivative;
pub use params::{ParamError, PlantParams};
pub use plant::{Plant, SolverTotals, Tolerance, DEFAULT_TOLERANCE};
pub use state::{Aux, PlantInputs, PlantState, StateDerivative};
