//! The call-sequence fuzzer's second oracle: the FMI 2.0 model-exchange state table (spec section 3.2.3,
//! as the Reference-FMUs' call masks encode it), written here independently of the layer's
//! `Call::allowed_in`, for an instance created with fmuType fmi2ModelExchange.
//!
//! The same rules as the co-simulation oracle ([`super::fuzz`]): an illegal call returns fmi2Error with
//! "illegal call sequence" and changes nothing (co-simulation functions such as fmi2DoStep are illegal
//! in every state); a legal call with a deliberately bad argument returns fmi2Error with "invalid
//! argument" and changes nothing; a legal call with good arguments does not fail for the layer's reasons
//! and moves the state as the table says. Nothing returns fmi2Fatal, and every derivative and Real
//! output read after initialization is finite.

use super::fuzz::{Report, Rng, Stimulus};
use super::Fmu;
use crate::ffi::{self, types::*};
use crate::model::Model;
use crate::variables::{continuous_states, Causality, VarType, Variability, Variable};

/// States of the model-exchange state machine the oracle tracks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum S {
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
    Error,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum F {
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    SetReal,
    SetInteger,
    GetFMUstate,
    SetFMUstate,
    DoStep,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStates,
    GetDerivatives,
    GetNominals,
    GetEventIndicators,
    GetDirectionalDerivative,
}

const ALL: [F; 22] = [
    F::SetupExperiment,
    F::EnterInitializationMode,
    F::ExitInitializationMode,
    F::Terminate,
    F::Reset,
    F::GetReal,
    F::SetReal,
    F::SetInteger,
    F::GetFMUstate,
    F::SetFMUstate,
    F::DoStep,
    F::EnterEventMode,
    F::NewDiscreteStates,
    F::EnterContinuousTimeMode,
    F::CompletedIntegratorStep,
    F::SetTime,
    F::SetContinuousStates,
    F::GetContinuousStates,
    F::GetDerivatives,
    F::GetNominals,
    F::GetEventIndicators,
    F::GetDirectionalDerivative,
];

/// The FMI 2.0 model-exchange table: in which states each call is legal (`Error` allows what
/// `Terminated` allows, as in the Reference-FMUs).
fn legal(f: F, s: S) -> bool {
    use S::*;
    let s = if s == Error { Terminated } else { s };
    match f {
        F::Reset | F::GetFMUstate | F::SetFMUstate => true,
        F::SetupExperiment | F::EnterInitializationMode => s == Instantiated,
        F::ExitInitializationMode => s == InitializationMode,
        F::Terminate | F::EnterEventMode | F::SetTime => matches!(s, EventMode | ContinuousTimeMode),
        F::GetReal => s != Instantiated,
        F::SetReal => matches!(s, Instantiated | InitializationMode | EventMode | ContinuousTimeMode),
        F::SetInteger => matches!(s, Instantiated | InitializationMode | EventMode),
        F::DoStep => false,
        F::NewDiscreteStates | F::EnterContinuousTimeMode => s == EventMode,
        F::CompletedIntegratorStep | F::SetContinuousStates => s == ContinuousTimeMode,
        F::GetContinuousStates | F::GetEventIndicators => {
            matches!(s, InitializationMode | EventMode | ContinuousTimeMode | Terminated)
        }
        F::GetDerivatives => matches!(s, EventMode | ContinuousTimeMode | Terminated),
        F::GetNominals => matches!(s, Instantiated | EventMode | ContinuousTimeMode | Terminated),
        F::GetDirectionalDerivative => s != Instantiated,
    }
}

/// Whether setting `var` in `s` must be refused (model exchange's causality and variability rules).
fn set_forbidden(var: &Variable, s: S) -> bool {
    let ct = s == S::ContinuousTimeMode;
    let running = matches!(s, S::EventMode | S::ContinuousTimeMode);
    match (var.causality, var.variability) {
        (_, Variability::Constant) => true,
        (Causality::Input, Variability::Continuous) => false,
        (Causality::Input, _) => ct,
        (Causality::Parameter, Variability::Tunable) => ct,
        (Causality::Parameter, _) => running,
        _ => true,
    }
}

/// What a saved FMU state holds for the oracle: state, start time, time, the window of the time.
type Saved = (S, f64, f64, (f64, f64));

#[derive(Debug)]
enum Expect {
    Illegal,
    BadArgument,
    Fine,
}

fn text(fmu: &Fmu<impl Model>) -> String {
    fmu.log().last().map(|e| e.message.clone()).unwrap_or_default()
}

fn check(st: fmi2Status, expect: &Expect, fmu: &Fmu<impl Model>) -> Result<(), String> {
    let t = text(fmu);
    match expect {
        Expect::Illegal if st != FMI2_ERROR || !t.contains("illegal call sequence") => {
            Err(format!("illegal call returned {st} with message '{t}'"))
        }
        Expect::BadArgument if st != FMI2_ERROR || !t.contains("invalid argument") => {
            Err(format!("bad argument returned {st} with message '{t}'"))
        }
        Expect::Fine if st == FMI2_FATAL => Err(format!("fmi2Fatal: {t}")),
        _ => Ok(()),
    }
}

/// Runs `calls` fuzzed calls on model-exchange instances of `M` from `seed`; panics with the tail of the
/// call history on the first deviation from the oracle.
pub fn run<M: Model>(seed: u64, calls: u64, stim: &mut dyn Stimulus) -> Report {
    assert!(M::MODEL_EXCHANGE, "{} offers no model exchange", M::info().identifier);
    let mut rng = Rng::new(seed);
    let mut rep = Report::default();
    let vars: &'static [Variable] = M::info().variables;
    let nx = continuous_states(vars).len();
    let mut history: Vec<String> = Vec::new();
    while rep.calls < calls {
        let fmu = Fmu::<M>::new_for(rng.chance(0.1), FMI2_MODEL_EXCHANGE);
        rep.instances += 1;
        let mut s = S::Instantiated;
        let mut start = 0.0;
        let mut time = 0.0;
        // The window a solver moves the time in: from the last event to the next time event the FMUs
        // announced (a time past it would mean the importer skipped an event).
        let mut window = (0.0, 0.0);
        let mut states: Vec<(fmi2FMUstate, Saved)> = Vec::new();
        let life = 50 + rng.below(2000) as u64;
        for _ in 0..life {
            if rep.calls >= calls {
                break;
            }
            rep.calls += 1;
            // The calls that drive an importer's loop come more often than the rest.
            let f = match rng.below(10) {
                0 => F::SetTime,
                1 => F::SetContinuousStates,
                2 => F::GetDerivatives,
                3 => match s {
                    S::Instantiated => [F::SetupExperiment, F::EnterInitializationMode][rng.below(2)],
                    S::InitializationMode => F::ExitInitializationMode,
                    S::EventMode => [F::NewDiscreteStates, F::EnterContinuousTimeMode][rng.below(2)],
                    S::ContinuousTimeMode => F::EnterEventMode,
                    _ => F::GetReal,
                },
                _ => ALL[rng.below(ALL.len())],
            };
            fmu.clear();
            let before = s;
            let c = fmu.c;
            let ok = legal(f, s);
            // Calls for which the fuzzer knows a bad argument to pass.
            let has_arguments = !matches!(
                f,
                F::EnterInitializationMode
                    | F::ExitInitializationMode
                    | F::Terminate
                    | F::Reset
                    | F::EnterEventMode
                    | F::EnterContinuousTimeMode
                    | F::GetFMUstate
                    | F::DoStep
            ) && (f != F::GetDirectionalDerivative || M::DIRECTIONAL_DERIVATIVES);
            let bad = ok && has_arguments && rng.chance(0.1);
            let mut expect = if !ok {
                rep.illegal += 1;
                Expect::Illegal
            } else if bad {
                rep.bad_arguments += 1;
                Expect::BadArgument
            } else {
                Expect::Fine
            };
            // One call, run in a closure so that a deviation can return early.
            let mut one = || -> Result<fmi2Status, String> {
                unsafe {
                    match f {
                        F::SetupExperiment => {
                            let t0 = if bad {
                                f64::INFINITY
                            } else {
                                [0.0, 1.5, -2.0][rng.below(3)]
                            };
                            let st = ffi::setup_experiment::<M>(c, 0, 0.0, t0, 0, 0.0);
                            if st == FMI2_OK {
                                start = t0;
                                time = t0;
                                window = (t0, t0);
                            }
                            Ok(st)
                        }
                        F::EnterInitializationMode => {
                            expect = if ok { Expect::Fine } else { Expect::Illegal };
                            let st = ffi::enter_initialization_mode::<M>(c);
                            if st == FMI2_OK {
                                s = S::InitializationMode;
                            }
                            Ok(st)
                        }
                        F::ExitInitializationMode => {
                            expect = if ok { Expect::Fine } else { Expect::Illegal };
                            let st = ffi::exit_initialization_mode::<M>(c);
                            if ok && st <= FMI2_WARNING {
                                s = S::EventMode;
                                window = (time, time);
                            }
                            Ok(st)
                        }
                        F::Terminate | F::Reset | F::EnterEventMode | F::EnterContinuousTimeMode => {
                            expect = if ok { Expect::Fine } else { Expect::Illegal };
                            let st = match f {
                                F::Terminate => ffi::terminate::<M>(c),
                                F::Reset => ffi::reset::<M>(c),
                                F::EnterEventMode => ffi::enter_event_mode::<M>(c),
                                _ => ffi::enter_continuous_time_mode::<M>(c),
                            };
                            if ok && st != FMI2_OK {
                                return Err(format!("{f:?} returned {st}: {}", text(&fmu)));
                            }
                            if ok {
                                s = match f {
                                    F::Terminate => S::Terminated,
                                    F::Reset => {
                                        start = 0.0;
                                        time = 0.0;
                                        window = (0.0, 0.0);
                                        S::Instantiated
                                    }
                                    F::EnterEventMode => S::EventMode,
                                    _ => S::ContinuousTimeMode,
                                };
                            }
                            Ok(st)
                        }
                        F::GetReal => {
                            let vrs: Vec<u32> = vars
                                .iter()
                                .filter(|v| v.var_type() == VarType::Real)
                                .map(|v| v.vr)
                                .chain(bad.then_some(vars.len() as u32 + 3))
                                .collect();
                            let mut out = vec![0.0; vrs.len()];
                            let st = ffi::get_real::<M>(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr());
                            if ok && !bad && matches!(s, S::EventMode | S::ContinuousTimeMode) {
                                let reals = vars.iter().filter(|v| v.var_type() == VarType::Real);
                                for (v, x) in reals.zip(&out).filter(|(v, _)| v.causality == Causality::Output) {
                                    if st <= FMI2_WARNING && !x.is_finite() {
                                        return Err(format!("output '{}' = {x}", v.name));
                                    }
                                }
                            }
                            Ok(st)
                        }
                        F::SetReal | F::SetInteger => {
                            let vt = if f == F::SetReal {
                                VarType::Real
                            } else {
                                VarType::Integer
                            };
                            let of_type: Vec<&Variable> = vars.iter().filter(|v| v.var_type() == vt).collect();
                            if of_type.is_empty() {
                                return Ok(FMI2_OK);
                            }
                            let var = of_type[rng.below(of_type.len())];
                            let vr = if bad { 10_000 + var.vr } else { var.vr };
                            if ok && !bad && set_forbidden(var, s) {
                                expect = Expect::BadArgument;
                            }
                            let x = stim.value(&mut rng, var);
                            let st = if vt == VarType::Real {
                                ffi::set_real::<M>(c, &vr, 1, &x)
                            } else {
                                ffi::set_integer::<M>(c, &vr, 1, &(x as i32))
                            };
                            if let Expect::Fine = expect {
                                let t = text(&fmu);
                                let fine = st <= FMI2_WARNING
                                    || (st == FMI2_DISCARD && t.contains("value refused"))
                                    || (st == FMI2_ERROR && t.contains("invalid argument"));
                                if !fine {
                                    return Err(format!("setting '{}' = {x} returned {st}: {t}", var.name));
                                }
                            }
                            Ok(st)
                        }
                        F::GetFMUstate => {
                            let mut p: fmi2FMUstate = std::ptr::null_mut();
                            let st = ffi::get_fmu_state::<M>(c, &mut p);
                            if st == FMI2_OK {
                                states.push((p, (s, start, time, window)));
                            }
                            Ok(st)
                        }
                        F::SetFMUstate => {
                            if states.is_empty() || bad {
                                expect = if ok { Expect::BadArgument } else { Expect::Illegal };
                                let mut dummy = 0u8;
                                Ok(ffi::set_fmu_state::<M>(c, &mut dummy as *mut u8 as fmi2FMUstate))
                            } else {
                                let (p, (s0, st0, t0, w0)) = states[rng.below(states.len())];
                                let st = ffi::set_fmu_state::<M>(c, p);
                                if ok && st != FMI2_OK {
                                    return Err(format!("restoring a state returned {st}: {}", text(&fmu)));
                                }
                                if ok {
                                    rep.restores += 1;
                                    (s, start, time, window) = (s0, st0, t0, w0);
                                }
                                Ok(st)
                            }
                        }
                        F::DoStep => Ok(ffi::do_step::<M>(c, time, 0.005, 1)),
                        F::NewDiscreteStates => {
                            let mut info = fmi2EventInfo::default();
                            let p: *mut fmi2EventInfo = if bad { std::ptr::null_mut() } else { &mut info };
                            let st = ffi::new_discrete_states::<M>(c, p);
                            if ok && !bad {
                                match st {
                                    FMI2_OK | FMI2_WARNING => {
                                        rep.steps_ok += 1;
                                        if info.nextEventTimeDefined != 0
                                            && (info.nextEventTime.is_nan() || info.nextEventTime < time - 1e-9)
                                        {
                                            return Err(format!(
                                                "the next time event {} lies before the time {time}",
                                                info.nextEventTime
                                            ));
                                        }
                                        let next = if info.nextEventTimeDefined != 0 {
                                            info.nextEventTime
                                        } else {
                                            f64::INFINITY
                                        };
                                        window = (time, next);
                                    }
                                    FMI2_DISCARD => rep.steps_refused += 1,
                                    FMI2_ERROR => {
                                        rep.steps_refused += 1;
                                        s = S::Error;
                                    }
                                    _ => return Err(format!("fmi2NewDiscreteStates returned {st}: {}", text(&fmu))),
                                }
                            }
                            Ok(st)
                        }
                        F::CompletedIntegratorStep => {
                            let (mut enter, mut term) = (1, 1);
                            let p: *mut fmi2Boolean = if bad { std::ptr::null_mut() } else { &mut enter };
                            let st = ffi::completed_integrator_step::<M>(c, 1, p, &mut term);
                            if ok && !bad && (st != FMI2_OK || enter != 0) {
                                return Err(format!(
                                    "fmi2CompletedIntegratorStep returned {st}, enterEventMode {enter}"
                                ));
                            }
                            Ok(st)
                        }
                        F::SetTime => {
                            // Forward mostly (as a solver moves), back sometimes (a rejected step), inside the
                            // window from the last event to the next; before the start time or not a number
                            // when bad.
                            let t = if bad {
                                [f64::NAN, f64::INFINITY, start - 1.0][rng.below(3)]
                            } else if rng.chance(0.2) {
                                (time - rng.range(0.0, 0.003)).max(window.0)
                            } else {
                                (time + [0.0, 1e-7, 0.001, 0.005, 0.02][rng.below(5)]).min(window.1)
                            };
                            let st = ffi::set_time::<M>(c, t);
                            if ok && !bad && st == FMI2_OK {
                                time = t;
                            }
                            Ok(st)
                        }
                        F::SetContinuousStates | F::GetContinuousStates | F::GetDerivatives | F::GetNominals => {
                            // A wrong nx is the bad argument of all four.
                            let n = if bad { nx + 1 } else { nx };
                            let mut x = vec![0.0; n];
                            let st = match f {
                                F::SetContinuousStates => {
                                    // What the FMU holds, nudged as a solver's trial step would.
                                    let mut now = vec![0.0; nx];
                                    let _ = ffi::get_continuous_states::<M>(c, now.as_mut_ptr(), nx);
                                    for (xi, ni) in x.iter_mut().zip(&now) {
                                        *xi = ni * (1.0 + rng.range(-1e-3, 1e-3));
                                    }
                                    if !bad && nx > 0 && rng.chance(0.05) {
                                        // NaN is an argument error too.
                                        x[rng.below(nx)] = f64::NAN;
                                        if ok {
                                            expect = Expect::BadArgument;
                                        }
                                    }
                                    ffi::set_continuous_states::<M>(c, x.as_ptr(), n)
                                }
                                F::GetContinuousStates => ffi::get_continuous_states::<M>(c, x.as_mut_ptr(), n),
                                F::GetDerivatives => ffi::get_derivatives::<M>(c, x.as_mut_ptr(), n),
                                _ => ffi::get_nominals_of_continuous_states::<M>(c, x.as_mut_ptr(), n),
                            };
                            if ok && !bad && f != F::SetContinuousStates && st <= FMI2_WARNING {
                                if let Some(v) = x.iter().find(|v| !v.is_finite()) {
                                    return Err(format!("{f:?} gave {v}"));
                                }
                                if f == F::GetNominals && x.iter().any(|&v| v <= 0.0) {
                                    return Err(format!("a nominal value <= 0: {x:?}"));
                                }
                            }
                            Ok(st)
                        }
                        F::GetDirectionalDerivative => {
                            // The Jacobian column of the derivatives for one state (a model without them:
                            // the refusal names the capability flag); a value reference past the table
                            // when bad.
                            let pairs = continuous_states(vars);
                            let unknowns: Vec<u32> = pairs.iter().map(|&(_, d)| d).collect();
                            let known = if bad {
                                vars.len() as u32 + 7
                            } else {
                                pairs.get(rng.below(pairs.len())).map_or(0, |&(x, _)| x)
                            };
                            let mut out = vec![0.0; unknowns.len()];
                            let st = ffi::get_directional_derivative::<M>(
                                c,
                                unknowns.as_ptr(),
                                unknowns.len(),
                                &known,
                                1,
                                &1.0,
                                out.as_mut_ptr(),
                            );
                            if ok && !bad {
                                let t = text(&fmu);
                                if !M::DIRECTIONAL_DERIVATIVES {
                                    if st != FMI2_ERROR || !t.contains("providesDirectionalDerivative is false") {
                                        return Err(format!("fmi2GetDirectionalDerivative returned {st}: {t}"));
                                    }
                                    return Ok(FMI2_OK);
                                }
                                if st > FMI2_WARNING {
                                    return Err(format!("fmi2GetDirectionalDerivative returned {st}: {t}"));
                                }
                                if let Some(v) = out.iter().find(|v| !v.is_finite()) {
                                    return Err(format!("a directional derivative {v}"));
                                }
                            }
                            Ok(st)
                        }
                        F::GetEventIndicators => {
                            let mut z = [0.0; 1];
                            Ok(ffi::get_event_indicators::<M>(
                                c,
                                z.as_mut_ptr(),
                                if bad { 1 } else { 0 },
                            ))
                        }
                    }
                }
            };
            let outcome = one();
            let st = match outcome {
                Ok(st) => st,
                Err(why) => panic!(
                    "seed {seed}, call {} ({f:?} in {before:?}): {why}\nlast calls:\n{}",
                    rep.calls,
                    history.join("\n")
                ),
            };
            if let Err(why) = check(st, &expect, &fmu) {
                panic!(
                    "seed {seed}, call {} ({f:?} in {before:?}): {why}\nlast calls:\n{}",
                    rep.calls,
                    history.join("\n")
                );
            }
            if !matches!(expect, Expect::Fine) && s != before {
                panic!("seed {seed}, call {}: the oracle moved on a refused call", rep.calls);
            }
            history.push(format!("{f:?} in {before:?} -> {st}"));
            if history.len() > 40 {
                history.remove(0);
            }
        }
    }
    rep
}
