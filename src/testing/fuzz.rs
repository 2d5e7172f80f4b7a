//! A seeded call-sequence fuzzer for an FMU through this layer's C ABI, with the FMI 2.0
//! co-simulation state table as its oracle.
//!
//! The oracle is written here from the standard's table (as the Reference-FMUs' call masks encode
//! it), independently of the layer's own `Call::allowed_in`. For every call it predicts whether the call
//! is legal in the current state; an illegal call must return fmi2Error with "illegal call sequence"
//! and change nothing. A legal call with a deliberately bad argument must return fmi2Error with
//! "invalid argument" and change nothing. A legal call with good arguments must not fail for the
//! layer's reasons, and the state then follows the table (fmi2DoStep: OK/Warning -> stepComplete,
//! Discard -> stepFailed, Error -> error). Nothing may ever return fmi2Fatal (a panic), and every Real
//! output read after initialization must be finite.

use std::ffi::{c_char, CString};

use super::Fmu;
use crate::ffi::{self, types::*};
use crate::model::Model;
use crate::variables::{Causality, Start, VarType, Variability, Variable};

/// SplitMix64: a small, well-mixed, seeded generator (reproducible failures need nothing more).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

/// States of the FMI 2.0 co-simulation state machine the oracle tracks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum S {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

/// The calls the fuzzer makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum F {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializeFMUstate,
    DeSerializeFMUstate,
    DoStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    CancelStep,
}

const ALL: [F; 29] = [
    F::SetDebugLogging,
    F::SetupExperiment,
    F::EnterInitializationMode,
    F::ExitInitializationMode,
    F::Terminate,
    F::Reset,
    F::GetReal,
    F::GetInteger,
    F::GetBoolean,
    F::GetString,
    F::SetReal,
    F::SetInteger,
    F::SetBoolean,
    F::SetString,
    F::GetFMUstate,
    F::SetFMUstate,
    F::FreeFMUstate,
    F::SerializeFMUstate,
    F::DeSerializeFMUstate,
    F::DoStep,
    F::GetStatus,
    F::GetRealStatus,
    F::GetIntegerStatus,
    F::GetBooleanStatus,
    F::GetStringStatus,
    F::GetDirectionalDerivative,
    F::SetRealInputDerivatives,
    F::GetRealOutputDerivatives,
    F::CancelStep,
];

/// The FMI 2.0 table for co-simulation: in which states each call is legal (Reference-FMUs' masks;
/// they move an instance to Terminated on an error, so `Error` allows what `Terminated` allows).
fn legal(f: F, s: S) -> bool {
    use S::*;
    let s = if s == Error { Terminated } else { s };
    let any = true;
    match f {
        F::SetDebugLogging | F::Reset => any,
        F::GetFMUstate | F::SetFMUstate | F::FreeFMUstate | F::SerializeFMUstate | F::DeSerializeFMUstate => any,
        F::SetupExperiment | F::EnterInitializationMode => s == Instantiated,
        F::ExitInitializationMode => s == InitializationMode,
        F::Terminate => matches!(s, StepComplete | StepFailed),
        F::GetReal | F::GetInteger | F::GetBoolean | F::GetString | F::GetDirectionalDerivative => s != Instantiated,
        F::SetReal | F::SetInteger | F::SetBoolean | F::SetString | F::SetRealInputDerivatives => {
            matches!(s, Instantiated | InitializationMode | StepComplete)
        }
        F::DoStep => s == StepComplete,
        F::GetStatus | F::GetRealStatus | F::GetIntegerStatus | F::GetBooleanStatus | F::GetStringStatus => {
            matches!(s, StepComplete | StepFailed | Terminated)
        }
        F::GetRealOutputDerivatives => matches!(s, StepComplete | StepFailed | Terminated),
        F::CancelStep => false,
    }
}

/// What an FMU's fuzz test supplies: values to set, step sizes, and model-specific checks.
pub trait Stimulus {
    /// A value for variable `var` (Real, or Integer/Boolean as f64); may be NaN or absurd on purpose.
    fn value(&mut self, rng: &mut Rng, var: &Variable) -> f64;
    /// A communication step size.
    fn step_size(&mut self, rng: &mut Rng) -> f64 {
        *[0.005, 0.005, 0.005, 0.001, 0.003, 0.02, 1e-16, 0.5]
            .get(rng.below(8))
            .unwrap_or(&0.005)
    }
    /// Called after every successful fmi2DoStep with the instance (e.g. "no plausibility fault").
    fn after_step(&mut self, _read: &dyn Fn(VarType, &str) -> f64) -> Result<(), String> {
        Ok(())
    }
}

/// Counts of what the fuzzer did.
#[derive(Debug, Default, Clone)]
pub struct Report {
    pub calls: u64,
    pub illegal: u64,
    pub bad_arguments: u64,
    pub steps_ok: u64,
    pub steps_refused: u64,
    pub instances: u64,
    pub restores: u64,
}

/// The fuzzer's view of one instance.
struct Oracle {
    s: S,
    time: f64,
    start: f64,
    stop: Option<f64>,
    /// FMU states handed out: pointer, and what they hold.
    states: Vec<(fmi2FMUstate, Saved)>,
    /// Serialized states with what they hold.
    blobs: Vec<(Vec<u8>, Saved)>,
}

/// What a saved FMU state holds, as far as the oracle is concerned.
#[derive(Clone, Copy, Debug)]
struct Saved {
    s: S,
    time: f64,
    start: f64,
    stop: Option<f64>,
}

impl Oracle {
    fn saved(&self) -> Saved {
        Saved {
            s: self.s,
            time: self.time,
            start: self.start,
            stop: self.stop,
        }
    }
    fn restore(&mut self, v: Saved) {
        self.s = v.s;
        self.time = v.time;
        self.start = v.start;
        self.stop = v.stop;
    }
}

fn entry_text(fmu: &Fmu<impl Model>) -> String {
    fmu.log().last().map(|e| e.message.clone()).unwrap_or_default()
}

/// Runs `calls` fuzzed calls on instances of `M` from `seed`; panics with the call history's tail and the
/// violated expectation on the first deviation from the oracle.
pub fn run<M: Model>(seed: u64, calls: u64, stim: &mut dyn Stimulus) -> Report {
    let mut rng = Rng::new(seed);
    let mut rep = Report::default();
    let vars: &'static [Variable] = M::info().variables;
    let mut history: Vec<String> = Vec::new();
    while rep.calls < calls {
        let fmu = Fmu::<M>::new(rng.chance(0.1));
        rep.instances += 1;
        let mut o = Oracle {
            s: S::Instantiated,
            time: 0.0,
            start: 0.0,
            stop: None,
            states: Vec::new(),
            blobs: Vec::new(),
        };
        let life = 50 + rng.below(2000) as u64;
        for _ in 0..life {
            if rep.calls >= calls {
                break;
            }
            rep.calls += 1;
            // Calls that drive the life cycle forward come more often than the rest.
            let f = match rng.below(10) {
                0 => F::DoStep,
                1 => F::SetReal,
                2 => match o.s {
                    S::Instantiated => [F::SetupExperiment, F::EnterInitializationMode][rng.below(2)],
                    S::InitializationMode => F::ExitInitializationMode,
                    _ => F::GetReal,
                },
                _ => ALL[rng.below(ALL.len())],
            };
            fmu.clear();
            let before = o.s;
            let outcome = call(&fmu, &mut o, f, &mut rng, stim, vars, &mut rep);
            history.push(format!("{f:?} in {before:?} -> {outcome:?}"));
            if history.len() > 40 {
                history.remove(0);
            }
            if let Err(why) = outcome {
                panic!(
                    "seed {seed}, call {}: {why}\nlast calls:\n{}",
                    rep.calls,
                    history.join("\n")
                );
            }
        }
    }
    rep
}

/// Status expected for one call: `Illegal` and `BadArgument` are checked by the caller.
#[derive(Debug)]
enum Expect {
    Illegal,
    BadArgument,
    Fine,
}

fn pick_var<'a>(rng: &mut Rng, vars: &'a [Variable], vt: VarType) -> Option<&'a Variable> {
    let v: Vec<&Variable> = vars.iter().filter(|v| v.var_type() == vt).collect();
    if v.is_empty() {
        None
    } else {
        Some(v[rng.below(v.len())])
    }
}

/// Whether the layer must refuse setting `var` in state `s` (causality and variability rules).
fn set_forbidden(var: &Variable, s: S) -> bool {
    match (var.causality, var.variability) {
        (_, Variability::Constant) => true,
        (Causality::Input, _) => false,
        (Causality::Parameter, Variability::Tunable) => false,
        (Causality::Parameter, _) => s == S::StepComplete,
        _ => true,
    }
}

fn check_status(st: fmi2Status, expect: &Expect, fmu: &Fmu<impl Model>) -> Result<(), String> {
    let text = entry_text(fmu);
    match expect {
        Expect::Illegal => {
            if st != FMI2_ERROR || !text.contains("illegal call sequence") {
                return Err(format!("illegal call returned {st} with message '{text}'"));
            }
        }
        Expect::BadArgument => {
            if st != FMI2_ERROR || !text.contains("invalid argument") {
                return Err(format!("bad argument returned {st} with message '{text}'"));
            }
        }
        Expect::Fine => {
            if st == FMI2_FATAL {
                return Err(format!("fmi2Fatal: {text}"));
            }
        }
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn call<M: Model>(
    fmu: &Fmu<M>,
    o: &mut Oracle,
    f: F,
    rng: &mut Rng,
    stim: &mut dyn Stimulus,
    vars: &'static [Variable],
    rep: &mut Report,
) -> Result<fmi2Status, String> {
    let c = fmu.c;
    let ok = legal(f, o.s);
    // Calls for which the fuzzer knows a bad argument to pass.
    let has_arguments = !matches!(
        f,
        F::EnterInitializationMode
            | F::ExitInitializationMode
            | F::Terminate
            | F::Reset
            | F::GetFMUstate
            | F::GetIntegerStatus
            | F::GetDirectionalDerivative
            | F::SetRealInputDerivatives
            | F::GetRealOutputDerivatives
            | F::CancelStep
    );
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
    let s_before = o.s;
    let time_before = o.time;
    let st = unsafe {
        match f {
            F::SetDebugLogging => {
                let cats = [if bad {
                    c"noSuchCategory".as_ptr()
                } else {
                    c"logEvents".as_ptr()
                }];
                ffi::set_debug_logging::<M>(c, rng.below(2) as i32, 1, cats.as_ptr())
            }
            F::SetupExperiment => {
                let start = if bad {
                    f64::NAN
                } else {
                    [0.0, 0.0, 1.5, -2.0, 1e4][rng.below(5)]
                };
                let stop = start + rng.range(0.1, 100.0);
                let has_stop = rng.chance(0.3);
                let st = ffi::setup_experiment::<M>(c, 0, 0.0, start, has_stop as i32, stop);
                if st == FMI2_OK {
                    o.start = start;
                    o.time = start;
                    o.stop = has_stop.then_some(stop);
                }
                st
            }
            F::EnterInitializationMode => {
                let st = ffi::enter_initialization_mode::<M>(c);
                if st == FMI2_OK {
                    o.s = S::InitializationMode;
                }
                st
            }
            F::ExitInitializationMode => {
                expect = if ok { Expect::Fine } else { Expect::Illegal };
                let st = ffi::exit_initialization_mode::<M>(c);
                if ok && st <= FMI2_WARNING {
                    o.s = S::StepComplete;
                } else if ok && st != FMI2_ERROR {
                    return Err(format!("fmi2ExitInitializationMode returned {st}"));
                }
                st
            }
            F::Terminate => {
                let st = ffi::terminate::<M>(c);
                if st == FMI2_OK {
                    o.s = S::Terminated;
                }
                st
            }
            F::Reset => {
                let st = ffi::reset::<M>(c);
                if st == FMI2_OK {
                    *o = Oracle {
                        s: S::Instantiated,
                        time: 0.0,
                        start: 0.0,
                        stop: None,
                        states: std::mem::take(&mut o.states),
                        blobs: std::mem::take(&mut o.blobs),
                    };
                }
                st
            }
            F::GetReal | F::GetInteger | F::GetBoolean | F::GetString => {
                let vt = match f {
                    F::GetReal => VarType::Real,
                    F::GetInteger => VarType::Integer,
                    F::GetBoolean => VarType::Boolean,
                    _ => VarType::String,
                };
                let mut vrs: Vec<u32> = vars.iter().filter(|v| v.var_type() == vt).map(|v| v.vr).collect();
                let n = vrs.len();
                if bad || n == 0 {
                    expect = if ok { Expect::BadArgument } else { Expect::Illegal };
                    // Past the table, or a variable of another type.
                    let other = vars
                        .iter()
                        .filter(|v| v.var_type() != vt)
                        .map(|v| v.vr)
                        .nth(rng.below(3));
                    vrs.push(match other {
                        Some(vr) if rng.below(2) == 0 => vr,
                        _ => vars.len() as u32 + rng.below(5) as u32,
                    });
                }
                let len = vrs.len();
                let mut reals = vec![0.0; len];
                let mut ints = vec![0i32; len];
                let mut strs: Vec<fmi2String> = vec![std::ptr::null(); len];
                let st = match vt {
                    VarType::Real => ffi::get_real::<M>(c, vrs.as_ptr(), len, reals.as_mut_ptr()),
                    VarType::Integer => ffi::get_integer::<M>(c, vrs.as_ptr(), len, ints.as_mut_ptr()),
                    VarType::Boolean => ffi::get_boolean::<M>(c, vrs.as_ptr(), len, ints.as_mut_ptr()),
                    VarType::String => ffi::get_string::<M>(c, vrs.as_ptr(), len, strs.as_mut_ptr()),
                };
                if ok && !bad && n > 0 {
                    if st > FMI2_WARNING {
                        return Err(format!("{f:?} of every variable returned {st}: {}", entry_text(fmu)));
                    }
                    if vt == VarType::Real && matches!(o.s, S::StepComplete | S::StepFailed | S::Terminated) {
                        let of_type = vars.iter().filter(|v| v.var_type() == vt);
                        for (v, &x) in of_type.zip(&reals).filter(|(v, _)| v.causality == Causality::Output) {
                            if !x.is_finite() {
                                return Err(format!("output '{}' = {x}", v.name));
                            }
                        }
                    }
                }
                st
            }
            F::SetReal | F::SetInteger | F::SetBoolean | F::SetString => {
                let vt = match f {
                    F::SetReal => VarType::Real,
                    F::SetInteger => VarType::Integer,
                    F::SetBoolean => VarType::Boolean,
                    _ => VarType::String,
                };
                let Some(var) = pick_var(rng, vars, vt) else {
                    expect = if ok { Expect::BadArgument } else { Expect::Illegal };
                    let vr = 0u32;
                    let x = 0.0;
                    let n = 0i32;
                    let s: fmi2String = c"".as_ptr();
                    let st = match vt {
                        VarType::Real => ffi::set_real::<M>(c, &vr, 1, &x),
                        VarType::Integer => ffi::set_integer::<M>(c, &vr, 1, &n),
                        VarType::Boolean => ffi::set_boolean::<M>(c, &vr, 1, &n),
                        VarType::String => ffi::set_string::<M>(c, &vr, 1, &s),
                    };
                    return check_status(st, &expect, fmu).map(|_| st);
                };
                let vr = if bad { 10_000 + var.vr } else { var.vr };
                if ok && !bad && set_forbidden(var, o.s) {
                    expect = Expect::BadArgument;
                }
                let x = stim.value(rng, var);
                let st = match vt {
                    VarType::Real => ffi::set_real::<M>(c, &vr, 1, &x),
                    VarType::Integer => ffi::set_integer::<M>(c, &vr, 1, &(x as i32)),
                    VarType::Boolean => ffi::set_boolean::<M>(c, &vr, 1, &((x != 0.0) as i32)),
                    VarType::String => {
                        let s = CString::new(format!("s{}", rng.below(100))).unwrap_or_default();
                        ffi::set_string::<M>(c, &vr, 1, &(s.as_ptr() as *const c_char))
                    }
                };
                if let Expect::Fine = expect {
                    // A parameter out of its range may be refused at once (tunable, while stepping); a
                    // refused input gives fmi2Discard: both leave the state alone.
                    let text = entry_text(fmu);
                    let fine = st <= FMI2_WARNING
                        || (st == FMI2_DISCARD && text.contains("value refused"))
                        || (st == FMI2_ERROR && text.contains("invalid argument"));
                    if !fine {
                        return Err(format!("setting '{}' = {x} returned {st}: {text}", var.name));
                    }
                }
                st
            }
            F::GetFMUstate => {
                let mut p: fmi2FMUstate = std::ptr::null_mut();
                // Sometimes overwrite a state handed out before.
                let reuse = !o.states.is_empty() && rng.chance(0.3);
                let i = rng.below(o.states.len());
                if reuse {
                    p = o.states[i].0;
                }
                let st = ffi::get_fmu_state::<M>(c, &mut p);
                if st == FMI2_OK {
                    if reuse {
                        o.states[i] = (p, o.saved());
                    } else {
                        o.states.push((p, o.saved()));
                    }
                }
                st
            }
            F::SetFMUstate => {
                if o.states.is_empty() || bad {
                    expect = if ok { Expect::BadArgument } else { Expect::Illegal };
                    let mut dummy = 0u8;
                    ffi::set_fmu_state::<M>(c, &mut dummy as *mut u8 as fmi2FMUstate)
                } else {
                    let (p, saved) = o.states[rng.below(o.states.len())];
                    let st = ffi::set_fmu_state::<M>(c, p);
                    if ok {
                        if st != FMI2_OK {
                            return Err(format!(
                                "restoring a state of this instance returned {st}: {}",
                                entry_text(fmu)
                            ));
                        }
                        rep.restores += 1;
                        o.restore(saved);
                    }
                    st
                }
            }
            F::FreeFMUstate => {
                if o.states.is_empty() || bad {
                    expect = if ok { Expect::BadArgument } else { Expect::Illegal };
                    let mut dummy = 0u8;
                    let mut p = &mut dummy as *mut u8 as fmi2FMUstate;
                    ffi::free_fmu_state::<M>(c, &mut p)
                } else {
                    let i = rng.below(o.states.len());
                    let mut p = o.states[i].0;
                    let st = ffi::free_fmu_state::<M>(c, &mut p);
                    if st == FMI2_OK {
                        o.states.swap_remove(i);
                    }
                    st
                }
            }
            F::SerializeFMUstate => {
                if o.states.is_empty() {
                    expect = if ok { Expect::BadArgument } else { Expect::Illegal };
                    let mut n = 0usize;
                    ffi::serialized_fmu_state_size::<M>(c, std::ptr::null_mut(), &mut n)
                } else {
                    let (p, saved) = o.states[rng.below(o.states.len())];
                    let mut n = 0usize;
                    let st = ffi::serialized_fmu_state_size::<M>(c, p, &mut n);
                    if st == FMI2_OK {
                        let small = bad && n > 0;
                        let mut buf = vec![0u8; n];
                        let size = if small { n - 1 } else { n };
                        let st2 = ffi::serialize_fmu_state::<M>(c, p, buf.as_mut_ptr() as *mut fmi2Byte, size);
                        if small {
                            return check_status(st2, &Expect::BadArgument, fmu).map(|_| st2);
                        }
                        if st2 != FMI2_OK {
                            return Err(format!("serializing returned {st2}: {}", entry_text(fmu)));
                        }
                        o.blobs.push((buf, saved));
                        if o.blobs.len() > 8 {
                            o.blobs.remove(0);
                        }
                    } else if ok && !bad {
                        return Err(format!("fmi2SerializedFMUstateSize returned {st}: {}", entry_text(fmu)));
                    }
                    st
                }
            }
            F::DeSerializeFMUstate => {
                let blob = if o.blobs.is_empty() {
                    None
                } else {
                    Some(o.blobs[rng.below(o.blobs.len())].clone())
                };
                match blob {
                    Some((mut bytes, saved)) => {
                        if bad {
                            // A corrupted copy: flipped byte, truncation or a trailing byte.
                            match rng.below(3) {
                                0 => {
                                    let i = rng.below(bytes.len());
                                    bytes[i] ^= 1 << rng.below(8);
                                }
                                1 => bytes.truncate(rng.below(bytes.len())),
                                _ => bytes.push(rng.below(256) as u8),
                            }
                        }
                        let mut p: fmi2FMUstate = std::ptr::null_mut();
                        let st =
                            ffi::deserialize_fmu_state::<M>(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut p);
                        if st == FMI2_OK {
                            if bad {
                                return Err("a corrupted serialized state was accepted".into());
                            }
                            o.states.push((p, saved));
                        } else if ok && !bad {
                            return Err(format!(
                                "deserializing a state of this FMU returned {st}: {}",
                                entry_text(fmu)
                            ));
                        }
                        st
                    }
                    None => {
                        expect = if ok { Expect::BadArgument } else { Expect::Illegal };
                        let bytes = [0u8; 16];
                        let mut p: fmi2FMUstate = std::ptr::null_mut();
                        ffi::deserialize_fmu_state::<M>(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut p)
                    }
                }
            }
            F::DoStep => {
                let mut h = stim.step_size(rng);
                let mut t = o.time;
                if bad {
                    match rng.below(4) {
                        0 => h = -h,
                        1 => h = f64::NAN,
                        2 => t = o.time + 1.0 + o.time.abs(),
                        _ => h = f64::INFINITY,
                    }
                }
                // A step past stopTime is an argument error too.
                if ok && !bad {
                    if let Some(stop) = o.stop {
                        if t + h > stop + 1e-9 * stop.abs().max(1.0) + 1e-6 * h {
                            expect = Expect::BadArgument;
                        }
                    }
                    if !(t + h).is_finite() {
                        expect = Expect::BadArgument;
                    }
                }
                let st = ffi::do_step::<M>(c, t, h, 1);
                if let (true, Expect::Fine) = (ok, &expect) {
                    match st {
                        FMI2_OK | FMI2_WARNING => {
                            o.time = t + h;
                            rep.steps_ok += 1;
                            let read = |vt: VarType, name: &str| read_var(fmu, vars, vt, name);
                            stim.after_step(&read)
                                .map_err(|e| format!("after a step of {h} s at t = {t} s: {e}"))?;
                        }
                        FMI2_DISCARD => {
                            rep.steps_refused += 1;
                            o.s = S::StepFailed;
                        }
                        FMI2_ERROR => {
                            rep.steps_refused += 1;
                            o.s = S::Error;
                        }
                        _ => return Err(format!("fmi2DoStep returned {st}: {}", entry_text(fmu))),
                    }
                    if st >= FMI2_DISCARD && entry_text(fmu).is_empty() {
                        return Err("a refused step logged no message".into());
                    }
                }
                st
            }
            F::GetStatus | F::GetRealStatus | F::GetIntegerStatus | F::GetBooleanStatus | F::GetStringStatus => {
                let mut st_out = 0i32;
                let mut r = 0.0;
                let mut s: fmi2String = std::ptr::null();
                let st = match f {
                    F::GetStatus => ffi::get_status::<M>(c, if bad { 3 } else { FMI2_DO_STEP_STATUS }, &mut st_out),
                    F::GetRealStatus => {
                        ffi::get_real_status::<M>(c, if bad { 0 } else { FMI2_LAST_SUCCESSFUL_TIME }, &mut r)
                    }
                    F::GetIntegerStatus => {
                        // No integer status kind exists: always an argument error when legal.
                        if ok {
                            expect = Expect::BadArgument;
                        }
                        ffi::get_integer_status::<M>(c, FMI2_DO_STEP_STATUS, &mut st_out)
                    }
                    F::GetBooleanStatus => {
                        ffi::get_boolean_status::<M>(c, if bad { 0 } else { FMI2_TERMINATED }, &mut st_out)
                    }
                    _ => ffi::get_string_status::<M>(c, if bad { 0 } else { FMI2_PENDING_STATUS }, &mut s),
                };
                if ok && !bad && f == F::GetRealStatus && (st != FMI2_OK || r != o.time) {
                    return Err(format!("last successful time {r} (status {st}), expected {}", o.time));
                }
                st
            }
            F::GetDirectionalDerivative | F::SetRealInputDerivatives | F::GetRealOutputDerivatives | F::CancelStep => {
                let vr = 0u32;
                let order = 1i32;
                let mut x = 0.0;
                let (call, name) = match f {
                    F::GetDirectionalDerivative => (crate::machine::Call::DirectionalDerivative, "d"),
                    F::SetRealInputDerivatives => (crate::machine::Call::SetRealInputDerivatives, "i"),
                    F::GetRealOutputDerivatives => (crate::machine::Call::GetRealOutputDerivatives, "o"),
                    _ => (crate::machine::Call::CancelStep, "c"),
                };
                let _ = (vr, order, &mut x, name);
                let st = ffi::unsupported::<M>(c, call, "not supported");
                if ok && (st != FMI2_ERROR || !entry_text(fmu).contains("not supported")) {
                    return Err(format!("{f:?} returned {st}: {}", entry_text(fmu)));
                }
                return if ok {
                    Ok(st)
                } else {
                    check_status(st, &Expect::Illegal, fmu).map(|_| st)
                };
            }
        }
    };
    check_status(st, &expect, fmu)?;
    if !matches!(expect, Expect::Fine) {
        // Refused calls change nothing.
        if o.s != s_before || o.time != time_before {
            return Err(format!(
                "the oracle moved on a refused call ({s_before:?} -> {:?})",
                o.s
            ));
        }
        let mut now = 0.0;
        let live = unsafe { ffi::get_real_status::<M>(c, FMI2_LAST_SUCCESSFUL_TIME, &mut now) };
        if live == FMI2_OK && now != o.time {
            return Err(format!("a refused call moved the time from {} to {now}", o.time));
        }
    }
    Ok(st)
}

/// Reads one variable by name (Real, Integer or Boolean), NaN when it cannot be read.
fn read_var<M: Model>(fmu: &Fmu<M>, vars: &[Variable], vt: VarType, name: &str) -> f64 {
    let Some(v) = vars.iter().find(|v| v.var_type() == vt && v.name == name) else {
        return f64::NAN;
    };
    match vt {
        VarType::Real => fmu.get_real(v.vr).1,
        VarType::Integer => fmu.get_int(v.vr).1 as f64,
        VarType::Boolean => {
            let mut b = 0;
            unsafe { ffi::get_boolean::<M>(fmu.c, &v.vr, 1, &mut b) };
            b as f64
        }
        VarType::String => f64::NAN,
    }
}

/// The variable's start value as f64 (for stimuli that keep a parameter at its default).
pub fn start_value(var: &Variable) -> f64 {
    match var.start {
        Start::Real(x) => x,
        Start::Integer(n) => n as f64,
        Start::Boolean(b) => b as i32 as f64,
        _ => 0.0,
    }
}

/// The number of fuzzed calls per FMU: `IMS_FUZZ_CALLS` if set, else `default`.
pub fn calls_from_env(default: u64) -> u64 {
    std::env::var("IMS_FUZZ_CALLS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}
