//! Tests of the generic FMI layer through its C ABI, with a small test model: the state machine in every
//! state, instantiation checks, logging, get/set rules, FMU state round trips and corrupt states, reset,
//! panics, many instances and threads.

use std::ffi::{c_char, CStr, CString};
use std::sync::Mutex;

use ims_fmu::ffi::{self as f, types::*};
use ims_fmu::variables::Variable;
use ims_fmu::{Context, Model, ModelError, ModelInfo, Status, Values};
use serde::{Deserialize, Serialize};

// ---------------------------------------------------------------- the test model

const U: u32 = 0; // Real input
const Y: u32 = 1; // Real output: integral of gain*u
const GAIN: u32 = 2; // Real tunable parameter
const OFFSET: u32 = 3; // Real fixed parameter
const COUNT: u32 = 4; // Integer output: steps taken
const LEVEL: u32 = 5; // Integer fixed parameter in [0, 5]
const PANIC: u32 = 6; // Boolean tunable parameter: make the next step panic
const LABEL: u32 = 7; // String parameter

static VARS: [Variable; 8] = [
    Variable::real_input("u", U, 0.0).unit("m").describe("input"),
    Variable::real_output("y", Y, false)
        .unit("m")
        .describe("offset + integral of gain*u"),
    Variable::real_parameter("gain", GAIN, true, 1.0)
        .range(-10.0, 10.0)
        .describe("tunable gain"),
    Variable::real_parameter("offset", OFFSET, false, 0.0).describe("initial value of y"),
    Variable::integer_output("count", COUNT).describe("steps taken"),
    Variable::integer_parameter("level", LEVEL, false, 1).range(0.0, 5.0),
    Variable::boolean_parameter("panic", PANIC, true, false),
    Variable::string_parameter("label", LABEL, "hello").describe("a string"),
];

static INFO: ModelInfo = ModelInfo {
    identifier: "LayerTest",
    description: "test model",
    version: "1",
    variables: &VARS,
    start_time: 0.0,
    stop_time: 1.0,
    step_size: 0.01,
    tolerance: None,
    variable_step_size: true,
    documentation: "",
};

#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
struct Integrator {
    acc: f64,
    steps: i32,
}

impl Model for Integrator {
    fn info() -> &'static ModelInfo {
        &INFO
    }
    fn new() -> Self {
        Integrator { acc: 0.0, steps: 0 }
    }
    fn calculate(&mut self, v: &mut Values, _ctx: &mut Context) -> Result<(), ModelError> {
        v.set_r(Y, v.r(OFFSET) + self.acc);
        v.set_i(COUNT, self.steps);
        Ok(())
    }
    fn exit_initialization(&mut self, v: &mut Values, ctx: &mut Context) -> Result<Status, ModelError> {
        if v.r(OFFSET) < -100.0 {
            return Err(ModelError::error("parameter 'offset' must not be below -100"));
        }
        ctx.log.log(
            Status::Ok,
            ims_fmu::log::LOG_EVENTS,
            "initialized with 100% of the % signs",
        );
        self.calculate(v, ctx)?;
        Ok(Status::Ok)
    }
    fn do_step(&mut self, v: &mut Values, _ctx: &mut Context, h: f64) -> Result<Status, ModelError> {
        if v.b(PANIC) {
            panic!("requested panic");
        }
        let u = v.r(U);
        if !u.is_finite() {
            return Err(ModelError::error(format!("input 'u' = {u} is not finite")));
        }
        self.acc += v.r(GAIN) * u * h;
        self.steps += 1;
        v.set_r(Y, v.r(OFFSET) + self.acc);
        v.set_i(COUNT, self.steps);
        Ok(Status::Ok)
    }
}

type M = Integrator;

use ims_fmu::testing::{callbacks, Env};

type Fmu = ims_fmu::testing::Fmu<M>;

fn guid() -> CString {
    CString::new(ims_fmu::description::guid::<M>().unwrap()).unwrap()
}

fn s(p: *const c_char) -> String {
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

// ---------------------------------------------------------------- instantiation

#[test]
fn instantiate_rejects_wrong_guid_type_and_null_callbacks() {
    let env = Env {
        log: Mutex::new(Vec::new()),
    };
    let cb = callbacks(&env);
    let g = guid();
    unsafe {
        let c = f::instantiate::<M>(
            c"a".as_ptr(),
            FMI2_CO_SIMULATION,
            c"{not-the-guid}".as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(c.is_null());
        assert!(env
            .log
            .lock()
            .unwrap()
            .last()
            .unwrap()
            .message
            .contains("does not match"));
        let c = f::instantiate::<M>(c"a".as_ptr(), 0, g.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(c.is_null());
        assert!(env
            .log
            .lock()
            .unwrap()
            .last()
            .unwrap()
            .message
            .contains("model exchange"));
        let c = f::instantiate::<M>(
            c"a".as_ptr(),
            FMI2_CO_SIMULATION,
            std::ptr::null(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(c.is_null());
        let c = f::instantiate::<M>(
            std::ptr::null(),
            FMI2_CO_SIMULATION,
            g.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(c.is_null());
        assert!(f::instantiate::<M>(
            c"a".as_ptr(),
            FMI2_CO_SIMULATION,
            g.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0
        )
        .is_null());
        let no_logger = fmi2CallbackFunctions {
            logger: None,
            ..callbacks(&env)
        };
        assert!(f::instantiate::<M>(
            c"a".as_ptr(),
            FMI2_CO_SIMULATION,
            g.as_ptr(),
            std::ptr::null(),
            &no_logger,
            0,
            0
        )
        .is_null());
        // Any resource location form is accepted.
        for loc in [
            c"file:///tmp/x".as_ptr(),
            c"file:/tmp/x".as_ptr(),
            c"file:////tmp/x".as_ptr(),
            std::ptr::null(),
        ] {
            let c = f::instantiate::<M>(c"a".as_ptr(), FMI2_CO_SIMULATION, g.as_ptr(), loc, &cb, 0, 0);
            assert!(!c.is_null());
            f::free_instance::<M>(c);
        }
        // NULL components are errors, not crashes.
        assert_eq!(f::do_step::<M>(std::ptr::null_mut(), 0.0, 0.1, 0), FMI2_ERROR);
        f::free_instance::<M>(std::ptr::null_mut());
    }
}

#[test]
fn thousand_instantiate_free_cycles() {
    for i in 0..1000 {
        let fmu = Fmu::new(false);
        if i % 100 == 0 {
            fmu.init();
            assert_eq!(fmu.set_real(U, 1.0), FMI2_OK);
            assert_eq!(fmu.step(0.0, 0.5), FMI2_OK);
            assert_eq!(fmu.get_real(Y).1, 0.5);
            let _ = fmu.get_state(); // freed with the instance
        }
    }
}

// ---------------------------------------------------------------- state machine

/// Drives a fresh instance into `phase` (by name) and returns it.
fn in_phase(phase: &str) -> Fmu {
    let fmu = Fmu::new(false);
    match phase {
        "instantiated" => {}
        "initializationMode" => {
            fmu.setup();
            fmu.enter();
        }
        "stepComplete" => fmu.init(),
        "terminated" => {
            fmu.init();
            assert_eq!(unsafe { f::terminate::<M>(fmu.c) }, FMI2_OK);
        }
        "error" => {
            fmu.init();
            fmu.set_real(U, f64::NAN);
            assert_eq!(fmu.step(0.0, 0.1), FMI2_ERROR);
        }
        _ => unreachable!(),
    }
    fmu.clear();
    fmu
}

/// Calls FMI function `name` on `fmu` with harmless arguments.
fn call(fmu: &Fmu, name: &str) -> fmi2Status {
    let c = fmu.c;
    let vr = 0u32;
    let mut x = 0.0;
    let mut n = 0i32;
    let mut s: fmi2String = std::ptr::null();
    unsafe {
        match name {
            "SetDebugLogging" => f::set_debug_logging::<M>(c, 1, 0, std::ptr::null()),
            "SetupExperiment" => f::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0),
            "EnterInitializationMode" => f::enter_initialization_mode::<M>(c),
            "ExitInitializationMode" => f::exit_initialization_mode::<M>(c),
            "Terminate" => f::terminate::<M>(c),
            "GetReal" => f::get_real::<M>(c, &vr, 1, &mut x),
            "GetInteger" => f::get_integer::<M>(c, &COUNT, 1, &mut n),
            "GetBoolean" => f::get_boolean::<M>(c, &PANIC, 1, &mut n),
            "GetString" => f::get_string::<M>(c, &LABEL, 1, &mut s),
            "SetReal" => f::set_real::<M>(c, &vr, 1, &x),
            "SetInteger" => f::set_integer::<M>(c, &LEVEL, 1, &n),
            "SetBoolean" => f::set_boolean::<M>(c, &PANIC, 1, &n),
            "GetFMUstate" => {
                let mut st: fmi2FMUstate = std::ptr::null_mut();
                f::get_fmu_state::<M>(c, &mut st)
            }
            "DoStep" => f::do_step::<M>(c, 0.0, 0.1, 1),
            "GetRealStatus" => f::get_real_status::<M>(c, FMI2_LAST_SUCCESSFUL_TIME, &mut x),
            "GetBooleanStatus" => f::get_boolean_status::<M>(c, FMI2_TERMINATED, &mut n),
            "GetDirectionalDerivative" => f::unsupported::<M>(c, ims_fmu::machine::Call::DirectionalDerivative, "test"),
            "CancelStep" => f::unsupported::<M>(c, ims_fmu::machine::Call::CancelStep, "test"),
            "Reset" => f::reset::<M>(c),
            _ => unreachable!("{name}"),
        }
    }
}

#[test]
fn every_function_in_every_state() {
    // (function, states where the standard allows it), as the Reference-FMUs' masks say; "error" is
    // treated as "terminated" there.
    let all = [
        "instantiated",
        "initializationMode",
        "stepComplete",
        "terminated",
        "error",
    ];
    let after_init = ["initializationMode", "stepComplete", "terminated", "error"];
    let table: &[(&str, &[&str])] = &[
        ("SetDebugLogging", &all),
        ("SetupExperiment", &["instantiated"]),
        ("EnterInitializationMode", &["instantiated"]),
        ("ExitInitializationMode", &["initializationMode"]),
        ("Terminate", &["stepComplete"]),
        ("GetReal", &after_init),
        ("GetInteger", &after_init),
        ("GetBoolean", &after_init),
        ("GetString", &after_init),
        ("SetReal", &["instantiated", "initializationMode", "stepComplete"]),
        ("SetInteger", &["instantiated", "initializationMode"]),
        ("SetBoolean", &["instantiated", "initializationMode", "stepComplete"]),
        ("GetFMUstate", &all),
        ("DoStep", &["stepComplete"]),
        ("GetRealStatus", &["stepComplete", "terminated", "error"]),
        ("GetBooleanStatus", &["stepComplete", "terminated", "error"]),
        ("Reset", &all),
    ];
    for (func, allowed) in table {
        for phase in all {
            let fmu = in_phase(phase);
            let st = call(&fmu, func);
            if allowed.contains(&phase) {
                assert!(
                    st <= FMI2_WARNING,
                    "{func} in {phase} returned {st}: {}",
                    fmu.last_error()
                );
            } else {
                assert_eq!(st, FMI2_ERROR, "{func} in {phase} must be refused");
                let e = fmu.last_error();
                let sequence = e.contains("illegal call sequence");
                let argument =
                    e.contains("invalid argument") && (e.contains("cannot be set") || e.contains("fixed parameter"));
                assert!(sequence || argument, "{func} in {phase}: {e}");
            }
        }
    }
    // Unsupported functions fail with a message in every state.
    for phase in all {
        let fmu = in_phase(phase);
        for func in ["GetDirectionalDerivative", "CancelStep"] {
            assert_eq!(call(&fmu, func), FMI2_ERROR);
            assert!(!fmu.last_error().is_empty());
        }
    }
}

#[test]
fn random_call_sequences_never_crash() {
    let funcs = [
        "SetDebugLogging",
        "SetupExperiment",
        "EnterInitializationMode",
        "ExitInitializationMode",
        "Terminate",
        "GetReal",
        "GetInteger",
        "GetBoolean",
        "GetString",
        "SetReal",
        "SetInteger",
        "SetBoolean",
        "GetFMUstate",
        "DoStep",
        "GetRealStatus",
        "GetBooleanStatus",
        "Reset",
        "CancelStep",
    ];
    let mut seed = 12345u64;
    for _ in 0..200 {
        let fmu = Fmu::new(false);
        for _ in 0..30 {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let st = call(&fmu, funcs[(seed >> 33) as usize % funcs.len()]);
            assert!((FMI2_OK..=FMI2_ERROR).contains(&st));
        }
    }
}

// ---------------------------------------------------------------- logging

#[test]
fn log_messages_go_through_a_percent_s_format_with_declared_categories() {
    let fmu = Fmu::new(true);
    fmu.init();
    let log = fmu.log();
    let declared: Vec<&str> = ims_fmu::log::COMMON_LOG_CATEGORIES.iter().map(|c| c.0).collect();
    assert!(!log.is_empty());
    for e in &log {
        assert_eq!(e.format, "%s");
        assert_eq!(e.instance, "inst");
        assert!(
            declared.contains(&e.category.as_str()),
            "undeclared category {}",
            e.category
        );
        assert!(e.status != 5, "never log with fmi2Pending");
    }
    assert!(log.iter().any(|e| e.message == "initialized with 100% of the % signs"));
}

#[test]
fn debug_logging_can_be_switched_per_category() {
    let fmu = Fmu::new(false);
    fmu.init();
    assert!(fmu.log().is_empty(), "no debug output with loggingOn = false");
    let cats = [c"logEvents".as_ptr()];
    assert_eq!(
        unsafe { f::set_debug_logging::<M>(fmu.c, 1, 1, cats.as_ptr()) },
        FMI2_OK
    );
    fmu.step(0.0, 0.1);
    assert!(fmu.log().iter().all(|e| e.category != "logCalls"), "logCalls stays off");
    let bad = [c"logNoSuchThing".as_ptr()];
    assert_eq!(
        unsafe { f::set_debug_logging::<M>(fmu.c, 1, 1, bad.as_ptr()) },
        FMI2_ERROR
    );
    assert!(fmu.last_error().contains("logNoSuchThing"));
    // Errors are reported even with debug logging off.
    let fmu = Fmu::new(false);
    assert_eq!(fmu.step(0.0, 0.1), FMI2_ERROR);
    assert!(fmu.last_error().contains("illegal call sequence"));
}

#[test]
fn debug_logging_outputs_exactly_the_named_categories() {
    let categories = |fmu: &Fmu| fmu.log().iter().map(|e| e.category.clone()).collect::<Vec<_>>();
    let set = |fmu: &Fmu, on: i32, cats: &[*const c_char]| unsafe {
        let ptr = if cats.is_empty() {
            std::ptr::null()
        } else {
            cats.as_ptr()
        };
        f::set_debug_logging::<M>(fmu.c, on, cats.len(), ptr)
    };
    // Instantiated with logging on (every category), then narrowed to one: nothing else comes out.
    let fmu = Fmu::new(true);
    assert_eq!(set(&fmu, 1, &[c"logStatusWarning".as_ptr()]), FMI2_OK);
    fmu.clear();
    fmu.init();
    fmu.step(0.0, 0.1);
    let seen = categories(&fmu);
    assert!(
        seen.iter().all(|c| c == "logStatusWarning"),
        "only logStatusWarning was asked for: {seen:?}"
    );
    // On with another category: only that one.
    assert_eq!(set(&fmu, 1, &[c"logCalls".as_ptr()]), FMI2_OK);
    fmu.clear();
    fmu.step(0.1, 0.1);
    let seen = categories(&fmu);
    assert!(!seen.is_empty() && seen.iter().all(|c| c == "logCalls"), "{seen:?}");
    // Off with that category: it stops, nothing else starts.
    assert_eq!(set(&fmu, 0, &[c"logCalls".as_ptr()]), FMI2_OK);
    fmu.clear();
    fmu.step(0.2, 0.1);
    assert!(categories(&fmu).is_empty(), "{:?}", categories(&fmu));
    // On without categories: all of them; off without: none.
    assert_eq!(set(&fmu, 1, &[]), FMI2_OK);
    fmu.clear();
    fmu.step(0.3, 0.1);
    assert!(categories(&fmu).iter().any(|c| c == "logCalls"));
    assert_eq!(set(&fmu, 0, &[]), FMI2_OK);
    fmu.clear();
    fmu.step(0.4, 0.1);
    assert!(categories(&fmu).is_empty(), "{:?}", categories(&fmu));
    // Errors are reported whatever the categories.
    assert_eq!(set(&fmu, 1, &[c"logEvents".as_ptr()]), FMI2_OK);
    fmu.set_real(U, f64::NAN);
    assert_eq!(fmu.step(0.5, 0.1), FMI2_ERROR);
    assert!(fmu.last_error().contains("not finite"));
}

// ---------------------------------------------------------------- get / set rules

#[test]
fn causality_and_variability_rules_are_enforced() {
    let fmu = Fmu::new(false);
    assert_eq!(fmu.set_real(Y, 1.0), FMI2_ERROR, "outputs cannot be set");
    assert!(fmu.last_error().contains("'y' is an output"));
    assert_eq!(
        fmu.set_real(OFFSET, 2.0),
        FMI2_OK,
        "fixed parameter before initialization"
    );
    fmu.init();
    assert_eq!(fmu.get_real(Y), (FMI2_OK, 2.0));
    assert_eq!(
        fmu.set_real(OFFSET, 3.0),
        FMI2_ERROR,
        "fixed parameter after initialization"
    );
    assert!(fmu.last_error().contains("fixed parameter"));
    assert_eq!(fmu.get_real(OFFSET).1, 2.0, "a refused set changes nothing");
    assert_eq!(fmu.set_real(GAIN, 2.0), FMI2_OK, "tunable parameter while stepping");
    assert_eq!(
        fmu.set_real(GAIN, 20.0),
        FMI2_ERROR,
        "tunable parameter outside its range"
    );
    assert_eq!(fmu.get_real(GAIN).1, 2.0);
    assert_eq!(fmu.set_real(99, 1.0), FMI2_ERROR);
    assert!(fmu.last_error().contains("unknown Real value reference 99"));
    // Value references are unique across types: another type's reference is refused, naming it.
    assert_eq!(fmu.set_real(COUNT, 1.0), FMI2_ERROR);
    assert!(
        fmu.last_error()
            .contains("value reference 4 is the Integer variable 'count'"),
        "{}",
        fmu.last_error()
    );
    let mut n = 0;
    assert_eq!(unsafe { f::get_integer::<M>(fmu.c, &U, 1, &mut n) }, FMI2_ERROR);
    assert!(
        fmu.last_error()
            .contains("is the Real variable 'u', not a variable of type Integer"),
        "{}",
        fmu.last_error()
    );
    // A batch with one bad reference changes nothing.
    let vrs = [U, 42];
    let xs = [5.0, 6.0];
    assert_eq!(
        unsafe { f::set_real::<M>(fmu.c, vrs.as_ptr(), 2, xs.as_ptr()) },
        FMI2_ERROR
    );
    assert_eq!(fmu.get_real(U).1, 0.0);
    // NULL arrays are errors.
    assert_eq!(
        unsafe { f::get_real::<M>(fmu.c, std::ptr::null(), 1, std::ptr::null_mut()) },
        FMI2_ERROR
    );
    // Strings round-trip and survive until the next call.
    let mut p: fmi2String = std::ptr::null();
    assert_eq!(unsafe { f::get_string::<M>(fmu.c, &LABEL, 1, &mut p) }, FMI2_OK);
    assert_eq!(s(p), "hello");
}

#[test]
fn out_of_range_parameters_are_rejected_when_initialization_ends() {
    let fmu = Fmu::new(false);
    assert_eq!(fmu.set_int(LEVEL, 7), FMI2_OK);
    fmu.setup();
    fmu.enter();
    assert_eq!(fmu.exit(), FMI2_ERROR);
    assert!(fmu.last_error().contains("'level' = 7"), "{}", fmu.last_error());
    assert_eq!(
        fmu.set_int(LEVEL, 3),
        FMI2_OK,
        "still in initialization mode: fix and retry"
    );
    assert_eq!(fmu.exit(), FMI2_OK);
    let fmu = Fmu::new(false);
    fmu.set_real(OFFSET, -200.0);
    fmu.setup();
    fmu.enter();
    assert_eq!(fmu.exit(), FMI2_ERROR);
    assert!(fmu.last_error().contains("'offset'"));
}

// ---------------------------------------------------------------- stepping

#[test]
fn communication_points_accept_rounding_and_reject_mismatches() {
    let fmu = Fmu::new(false);
    fmu.init();
    fmu.set_real(U, 1.0);
    let mut t = 0.0;
    for _ in 0..1000 {
        assert_eq!(fmu.step(t, 0.001), FMI2_OK);
        t += 0.001; // accumulates rounding error
    }
    assert!((fmu.get_real(Y).1 - 1.0).abs() < 1e-12);
    assert_eq!(fmu.step(t + 0.01, 0.001), FMI2_ERROR);
    assert!(fmu.last_error().contains("does not match"));
    assert_eq!(fmu.step(t, -1.0), FMI2_ERROR);
    assert_eq!(fmu.step(t, f64::NAN), FMI2_ERROR);
    assert_eq!(fmu.step(t, 0.001), FMI2_OK, "a refused step changes nothing");
}

#[test]
fn a_panic_becomes_fatal_with_a_message() {
    let fmu = Fmu::new(false);
    fmu.init();
    let one = 1;
    assert_eq!(unsafe { f::set_boolean::<M>(fmu.c, &PANIC, 1, &one) }, FMI2_OK);
    assert_eq!(fmu.step(0.0, 0.1), FMI2_FATAL);
    assert!(fmu
        .log()
        .iter()
        .any(|e| e.status == FMI2_FATAL && e.message.contains("panicked")));
    assert_eq!(fmu.step(0.0, 0.1), FMI2_ERROR, "a fatal instance refuses further calls");
}

// ---------------------------------------------------------------- FMU state and reset

#[test]
fn get_set_serialize_restore_replay_is_bit_identical() {
    let fmu = Fmu::new(false);
    fmu.init();
    let input = |k: usize| ((k as f64) * 0.37).sin();
    let mut t = 0.0;
    for k in 0..50 {
        fmu.set_real(U, input(k));
        fmu.step(t, 0.01);
        t += 0.01;
    }
    let snap = fmu.get_state();
    let bytes = fmu.serialize(snap);
    let run = |fmu: &Fmu, t0: f64| -> Vec<u64> {
        let mut t = t0;
        (50..100)
            .map(|k| {
                fmu.set_real(U, input(k));
                assert_eq!(fmu.step(t, 0.01), FMI2_OK);
                t += 0.01;
                fmu.get_real(Y).1.to_bits()
            })
            .collect()
    };
    let first = run(&fmu, t);
    assert_eq!(unsafe { f::set_fmu_state::<M>(fmu.c, snap) }, FMI2_OK);
    assert_eq!(run(&fmu, t), first, "set state and replay");
    // Through the serialized bytes, into a fresh instance.
    let other = Fmu::new(false);
    let (st, restored) = other.deserialize(&bytes);
    assert_eq!(st, FMI2_OK);
    assert_eq!(unsafe { f::set_fmu_state::<M>(other.c, restored) }, FMI2_OK);
    assert_eq!(run(&other, t), first, "deserialize into another instance and replay");
    let mut s = snap;
    assert_eq!(unsafe { f::free_fmu_state::<M>(fmu.c, &mut s) }, FMI2_OK);
    assert!(s.is_null());
    assert_eq!(
        unsafe { f::set_fmu_state::<M>(fmu.c, snap) },
        FMI2_ERROR,
        "a freed state is refused"
    );
}

#[test]
fn truncated_or_corrupted_states_are_rejected() {
    let fmu = Fmu::new(false);
    fmu.init();
    fmu.set_real(U, 1.0);
    fmu.step(0.0, 0.1);
    let bytes = fmu.serialize(fmu.get_state());
    for n in [0, 1, 7, 10, bytes.len() / 2, bytes.len() - 1] {
        let (st, p) = fmu.deserialize(&bytes[..n]);
        assert_eq!(st, FMI2_ERROR, "truncated to {n}");
        assert!(p.is_null());
    }
    for i in 0..bytes.len() {
        let mut bad = bytes.clone();
        bad[i] ^= 0x5a;
        let (st, _) = fmu.deserialize(&bad);
        assert_eq!(st, FMI2_ERROR, "byte {i} altered");
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert_eq!(fmu.deserialize(&longer).0, FMI2_ERROR);
    assert!(fmu.last_error().contains("trailing"));
    assert_eq!(fmu.deserialize(&bytes).0, FMI2_OK);
}

#[test]
fn restored_states_are_validated_and_trailing_payload_bytes_refused() {
    let fmu = Fmu::new(false);
    fmu.init();
    fmu.set_real(U, 1.0);
    fmu.step(0.0, 0.1);
    let s = fmu.get_state();
    let guid = guid().into_string().unwrap();
    // SAFETY: `s` is a live state of this instance, a boxed Core.
    let core = unsafe { &mut *(s as *mut ims_fmu::Core<M>) };
    let payload = postcard::to_allocvec(&*core).unwrap();
    assert_eq!(
        fmu.deserialize(&ims_fmu::state::frame(&guid, &payload).unwrap()).0,
        FMI2_OK
    );
    let mut longer = payload.clone();
    longer.push(7);
    assert_eq!(
        fmu.deserialize(&ims_fmu::state::frame(&guid, &longer).unwrap()).0,
        FMI2_ERROR
    );
    assert!(
        fmu.last_error().contains("trailing bytes inside its payload"),
        "{}",
        fmu.last_error()
    );
    // Checksum intact, meaning broken: each is refused by fmi2DeSerializeFMUstate and fmi2SetFMUstate.
    type Spoiler = (fn(&mut ims_fmu::Core<M>), &'static str);
    let spoilers: [Spoiler; 5] = [
        (|c| c.time = f64::NAN, "not finite"),
        (|c| c.time = -1.0, "before the start time"),
        (|c| c.values.set_r(GAIN, 20.0), "'gain' = 20"),
        (|c| c.tolerance = Some(-1.0), "tolerance"),
        (|c| c.stop_time = Some(f64::NAN), "stop time"),
    ];
    for (spoil, why) in spoilers {
        let mut bad = core.clone();
        spoil(&mut bad);
        let bytes = ims_fmu::state::frame(&guid, &postcard::to_allocvec(&bad).unwrap()).unwrap();
        assert_eq!(fmu.deserialize(&bytes).0, FMI2_ERROR, "{why}");
        assert!(
            fmu.last_error().contains(why) && fmu.last_error().contains("invalid argument"),
            "{why}: {}",
            fmu.last_error()
        );
        let saved = core.clone();
        spoil(core);
        assert_eq!(unsafe { f::set_fmu_state::<M>(fmu.c, s) }, FMI2_ERROR, "{why}");
        *core = saved;
    }
    assert_eq!(unsafe { f::set_fmu_state::<M>(fmu.c, s) }, FMI2_OK);
}

#[test]
fn non_utf8_strings_are_reported_as_such() {
    let env = Env {
        log: Mutex::new(Vec::new()),
    };
    let cb = callbacks(&env);
    let g = guid();
    let name = [0x66u8, 0xff, 0xfe, 0x00];
    let bad_guid = [0x7bu8, 0xc3, 0x28, 0x00];
    unsafe {
        let c = f::instantiate::<M>(
            bad_guid.as_ptr() as *const c_char,
            FMI2_CO_SIMULATION,
            bad_guid.as_ptr() as *const c_char,
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(c.is_null());
        let last = env.log.lock().unwrap().last().unwrap().message.clone();
        assert!(last.contains("fmuGUID is not valid UTF-8"), "{last}");
        let c = f::instantiate::<M>(
            name.as_ptr() as *const c_char,
            FMI2_CO_SIMULATION,
            g.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null(), "an odd instance name is no reason to refuse");
        let last = env.log.lock().unwrap().last().unwrap().clone();
        assert!(
            last.message.contains("instanceName is not valid UTF-8"),
            "{}",
            last.message
        );
        assert_eq!(
            last.instance, "f\u{fffd}\u{fffd}",
            "the logger gets the importer's own bytes back"
        );
        let s = [name.as_ptr() as *const c_char];
        assert_eq!(f::set_string::<M>(c, &LABEL, 1, s.as_ptr()), FMI2_ERROR);
        let last = env.log.lock().unwrap().last().unwrap().message.clone();
        assert!(
            last.contains("invalid argument") && last.contains("not valid UTF-8"),
            "{last}"
        );
        assert_eq!(f::set_debug_logging::<M>(c, 1, 1, s.as_ptr()), FMI2_ERROR);
        f::free_instance::<M>(c);
    }
}

#[test]
fn numbers_in_messages_have_at_most_six_significant_digits() {
    let fmu = Fmu::new(false);
    fmu.init();
    assert_eq!(fmu.step(0.1 + 0.2, 1e300), FMI2_ERROR);
    let e = fmu.last_error();
    assert!(
        e.contains("currentCommunicationPoint 0.3 does not match the instance's time 0"),
        "{e}"
    );
    assert_eq!(fmu.step(0.0, -f64::MAX), FMI2_ERROR);
    assert!(fmu.last_error().contains("-1.79769e+308"), "{}", fmu.last_error());
    assert_eq!(fmu.set_real(GAIN, 12.345678901), FMI2_ERROR);
    assert!(fmu.last_error().contains("'gain' = 12.3457"), "{}", fmu.last_error());
}

#[test]
fn the_state_table_holds_under_a_hundred_thousand_fuzzed_calls() {
    struct Anything;
    impl ims_fmu::testing::fuzz::Stimulus for Anything {
        fn value(&mut self, rng: &mut ims_fmu::testing::fuzz::Rng, var: &Variable) -> f64 {
            // The test model's "panic" switch stays off: panics are tested on their own.
            if var.name == "panic" {
                return 0.0;
            }
            [0.0, 1.0, -3.0, 7.0, f64::NAN, 1e300][rng.below(6)]
        }
    }
    let calls = if cfg!(debug_assertions) { 20_000 } else { 100_000 };
    let rep = ims_fmu::testing::fuzz::run::<M>(7, calls, &mut Anything);
    assert!(
        rep.illegal > 0 && rep.bad_arguments > 0 && rep.steps_ok > 0 && rep.restores > 0,
        "{rep:?}"
    );
}

#[test]
fn reset_returns_to_the_state_after_instantiation() {
    let fmu = Fmu::new(false);
    fmu.set_real(OFFSET, 5.0);
    fmu.init();
    fmu.set_real(U, 1.0);
    fmu.step(0.0, 0.5);
    assert_eq!(unsafe { f::reset::<M>(fmu.c) }, FMI2_OK);
    assert_eq!(
        fmu.get_real(OFFSET).0,
        FMI2_ERROR,
        "no fmi2Get* in the instantiated state"
    );
    assert!(fmu.last_error().contains("illegal call sequence"));
    fmu.setup();
    fmu.enter();
    assert_eq!(fmu.get_real(OFFSET), (FMI2_OK, 0.0), "parameters back to start values");
    assert_eq!(fmu.get_real(U).1, 0.0);
    assert_eq!(fmu.exit(), FMI2_OK);
    assert_eq!(fmu.get_real(Y), (FMI2_OK, 0.0));
    assert_eq!(fmu.get_int(COUNT), (FMI2_OK, 0));
    fmu.set_real(U, 1.0);
    assert_eq!(fmu.step(0.0, 0.5), FMI2_OK, "time restarts at the start time");
}

#[test]
fn instances_stepped_concurrently_on_threads_are_independent() {
    let handles: Vec<_> = (0..6)
        .map(|i| {
            std::thread::spawn(move || {
                let fmu = Fmu::new(false);
                fmu.init();
                fmu.set_real(U, i as f64);
                let mut t = 0.0;
                for _ in 0..20_000 {
                    assert_eq!(fmu.step(t, 1e-4), FMI2_OK);
                    t += 1e-4;
                }
                fmu.get_real(Y).1
            })
        })
        .collect();
    for (i, h) in handles.into_iter().enumerate() {
        let y = h.join().unwrap();
        assert!((y - 2.0 * i as f64).abs() < 1e-9, "instance {i}: {y}");
    }
}

#[test]
fn description_of_the_test_model_is_consistent() {
    ims_fmu::check_table(&VARS).unwrap();
    let xml = ims_fmu::description::model_description_xml::<M>().unwrap();
    assert!(xml.contains(&format!("guid=\"{}\"", guid().to_str().unwrap())));
    assert!(
        xml.contains("<Unknown index=\"2\" dependencies=\"\"/>"),
        "y is the 2nd variable"
    );
    assert!(
        xml.contains("<Unknown index=\"5\" dependencies=\"\"/>"),
        "count is the 5th variable"
    );
}

#[test]
fn an_infinite_stop_time_is_refused_at_set_up_as_on_restore() {
    let fmu = Fmu::new(false);
    let st = unsafe { f::setup_experiment::<M>(fmu.c, 0, 0.0, 0.0, 1, f64::INFINITY) };
    assert_eq!(st, FMI2_ERROR);
    assert!(
        fmu.last_error().contains("stopTime inf is not a finite number"),
        "{}",
        fmu.last_error()
    );
}

#[test]
fn a_step_from_within_the_tolerance_before_the_start_starts_at_the_start() {
    let fmu = Fmu::new(false);
    fmu.init();
    assert_eq!(fmu.step(-5e-10, 1e-10), FMI2_OK, "{}", fmu.last_error());
    // The FMU's time is start + h, never before the start, so its own state is accepted again.
    let s = fmu.get_state();
    let core = unsafe { &*(s as *const ims_fmu::Core<M>) };
    assert_eq!(core.time, 1e-10);
    assert_eq!(fmu.deserialize(&fmu.serialize(s)).0, FMI2_OK, "{}", fmu.last_error());
    assert_eq!(fmu.step(1e-10, 0.1), FMI2_OK, "{}", fmu.last_error());
}
