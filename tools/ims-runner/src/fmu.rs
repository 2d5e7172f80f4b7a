//! One packaged FMU: imported (unzipped, parsed, loaded) once, one co-simulation instance reused run after
//! run through fmi2Reset, variables addressed by name through the model description.

use std::collections::HashMap;
use std::path::Path;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::{Causality, ScalarVariableElement};
use fmi::fmi2::Fmi2Error;
use fmi::traits::FmiImport;

use crate::error::RunError;

/// FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    Other,
}

/// What the runner needs to know about one variable.
#[derive(Clone, Copy, Debug)]
pub struct Var {
    pub vr: u32,
    pub kind: Kind,
    pub parameter: bool,
    pub input: bool,
}

/// A parameter value from a run config: numbers for Real and Integer, numbers or booleans for Boolean.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(untagged)]
pub enum Value {
    Bool(bool),
    Number(f64),
}

pub struct Fmu {
    /// Model name from the description (for messages).
    pub model: String,
    import: Fmi2Import,
    instance_name: String,
    inst: InstanceCS,
    vars: HashMap<String, Var>,
}

fn instantiate(import: &Fmi2Import, model: &str, name: &str) -> Result<InstanceCS, RunError> {
    import
        .instantiate_cs(name, false, false)
        .map_err(|e| RunError::new(format!("{model}: fmi2Instantiate failed: {e}")))
}

impl Fmu {
    /// Imports `path` and instantiates it for co-simulation.
    pub fn load(path: &Path, instance_name: &str) -> Result<Fmu, RunError> {
        if !path.exists() {
            return Err(RunError::new(format!(
                "{} is missing: build the FMUs with `cargo run --release -p fmu-build`",
                path.display()
            )));
        }
        let import: Fmi2Import = fmi::import::from_path(path)
            .map_err(|e| RunError::new(format!("cannot import {}: {e}", path.display())))?;
        let md = import.model_description();
        let vars = md
            .model_variables
            .variables
            .iter()
            .map(|v| {
                let kind = match v.elem {
                    ScalarVariableElement::Real(_) => Kind::Real,
                    ScalarVariableElement::Integer(_) => Kind::Integer,
                    ScalarVariableElement::Boolean(_) => Kind::Boolean,
                    _ => Kind::Other,
                };
                (
                    v.name.clone(),
                    Var {
                        vr: v.value_reference,
                        kind,
                        parameter: v.causality == Causality::Parameter,
                        input: v.causality == Causality::Input,
                    },
                )
            })
            .collect();
        let model = md.model_name.clone();
        let inst = instantiate(&import, &model, instance_name)?;
        Ok(Fmu {
            model,
            import,
            instance_name: instance_name.to_owned(),
            inst,
            vars,
        })
    }

    /// The variable `name`, or an error naming the model.
    pub fn var(&self, name: &str) -> Result<Var, RunError> {
        self.vars
            .get(name)
            .copied()
            .ok_or_else(|| RunError::new(format!("{} has no variable '{name}'", self.model)))
    }

    pub fn has(&self, name: &str) -> bool {
        self.vars.contains_key(name)
    }

    /// Value references of Real variables, in the order given.
    pub fn real_vrs(&self, names: &[&str]) -> Result<Vec<u32>, RunError> {
        names
            .iter()
            .map(|n| {
                let v = self.var(n)?;
                if v.kind != Kind::Real {
                    return Err(RunError::new(format!("{}: '{n}' is not a Real variable", self.model)));
                }
                Ok(v.vr)
            })
            .collect()
    }

    /// Names of the variables of one causality and kind, in description order.
    pub fn names(&self, causality: Causality, kind: Kind) -> Vec<String> {
        let md = self.import.model_description();
        md.model_variables
            .variables
            .iter()
            .filter(|v| self.vars[&v.name].kind == kind && v.causality == causality)
            .map(|v| v.name.clone())
            .collect()
    }

    #[inline]
    fn inst(&mut self) -> &mut InstanceCS {
        &mut self.inst
    }

    /// Sets one parameter by name, converting the value to the variable's type.
    pub fn set_parameter(&mut self, name: &str, value: Value) -> Result<(), RunError> {
        self.set(name, value, false)
    }

    /// Sets a parameter, or an input too when `inputs` (a run's events: `enable`, say), by name.
    pub fn set(&mut self, name: &str, value: Value, inputs: bool) -> Result<(), RunError> {
        let v = self.var(name)?;
        if !(v.parameter || (inputs && v.input)) {
            let what = if inputs {
                "a parameter or an input"
            } else {
                "a parameter"
            };
            return Err(RunError::new(format!("{}: '{name}' is not {what}", self.model)));
        }
        let model = self.model.clone();
        let bad = |what: &str| RunError::new(format!("{model}: parameter '{name}' = {value:?}: {what}"));
        let status = match (v.kind, value) {
            (Kind::Real, Value::Number(x)) => self.inst().set_real(&[v.vr], &[x]),
            (Kind::Integer, Value::Number(x)) => {
                if x.fract() != 0.0 || !(i32::MIN as f64..=i32::MAX as f64).contains(&x) {
                    return Err(bad("must be an integer"));
                }
                self.inst().set_integer(&[v.vr], &[x as i32])
            }
            (Kind::Boolean, Value::Bool(b)) => self.inst().set_boolean(&[v.vr], &[b as i32]),
            (Kind::Boolean, Value::Number(x)) if x == 0.0 || x == 1.0 => self.inst().set_boolean(&[v.vr], &[x as i32]),
            (Kind::Boolean, _) => return Err(bad("must be true/false (or 0/1)")),
            (_, Value::Bool(_)) => return Err(bad("must be a number")),
            (Kind::Other, _) => return Err(bad("String/Enumeration parameters are not supported")),
        };
        self.check(status, &format!("setting '{name}'"))
    }

    /// Turns an FMI status into an error naming the model and the call.
    pub fn check<T>(&self, r: Result<T, Fmi2Error>, what: &str) -> Result<(), RunError> {
        r.map(|_| ()).map_err(|e| RunError::fmi(&self.model, what, e))
    }

    /// Back to the state right after instantiation: fmi2Reset, or a new instance if the reset fails.
    pub fn reset(&mut self) -> Result<(), RunError> {
        if self.inst.reset().is_err() {
            self.inst = instantiate(&self.import, &self.model, &self.instance_name)?;
        }
        Ok(())
    }

    pub fn setup_and_enter_init(&mut self) -> Result<(), RunError> {
        let r = self.inst().setup_experiment(None, 0.0, None);
        self.check(r, "fmi2SetupExperiment")?;
        let r = self.inst().enter_initialization_mode();
        self.check(r, "fmi2EnterInitializationMode")
    }

    pub fn exit_init(&mut self) -> Result<(), RunError> {
        let r = self.inst().exit_initialization_mode();
        self.check(r, "fmi2ExitInitializationMode")
    }

    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), RunError> {
        let r = self.inst().get_real(vrs, out);
        self.check(r, "fmi2GetReal")
    }

    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), RunError> {
        let r = self.inst().set_real(vrs, values);
        self.check(r, "fmi2SetReal")
    }

    #[inline]
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), RunError> {
        let r = self.inst().get_integer(vrs, out);
        self.check(r, "fmi2GetInteger")
    }

    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), RunError> {
        match self.inst().do_step(t, h, true) {
            Ok(_) => Ok(()),
            Err(e) => Err(RunError::fmi(&self.model, &format!("fmi2DoStep at t = {t}"), e)),
        }
    }

    pub fn terminate(&mut self) -> Result<(), RunError> {
        let r = self.inst().terminate();
        self.check(r, "fmi2Terminate")
    }
}
