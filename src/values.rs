//! Values of all variables of one instance, indexed by value reference.

use serde::{Deserialize, Serialize};

use crate::fmt::G;
use crate::variables::{Causality, Start, VarType, Variable};

/// The value of one variable.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    pub fn var_type(&self) -> VarType {
        match self {
            Value::Real(_) => VarType::Real,
            Value::Integer(_) => VarType::Integer,
            Value::Boolean(_) => VarType::Boolean,
            Value::String(_) => VarType::String,
        }
    }
}

/// The value store: slot = value reference (value references are unique across types and dense in
/// table order, see [`crate::check_table`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values {
    slots: Vec<Value>,
}

impl Values {
    /// Start values of a table (0 / false where a variable has none).
    pub fn from_table(vars: &[Variable]) -> Self {
        let slots = vars
            .iter()
            .map(|var| match var.start {
                Start::Real(x) => Value::Real(x),
                Start::NoneReal => Value::Real(0.0),
                Start::Integer(n) => Value::Integer(n),
                Start::NoneInteger => Value::Integer(0),
                Start::Boolean(b) => Value::Boolean(b),
                Start::NoneBoolean => Value::Boolean(false),
                Start::String(s) => Value::String(s.to_owned()),
            })
            .collect();
        Values { slots }
    }

    /// Real value by value reference (NaN for an unknown one or another type, which the model's checks
    /// then catch).
    pub fn r(&self, vr: u32) -> f64 {
        match self.slots.get(vr as usize) {
            Some(Value::Real(x)) => *x,
            _ => f64::NAN,
        }
    }

    /// Sets a Real value; an unknown value reference or another type is ignored (tables are checked by
    /// tests, and the FMI layer checks references before it sets).
    pub fn set_r(&mut self, vr: u32, x: f64) {
        if let Some(Value::Real(slot)) = self.slots.get_mut(vr as usize) {
            *slot = x;
        }
    }

    pub fn i(&self, vr: u32) -> i32 {
        match self.slots.get(vr as usize) {
            Some(Value::Integer(n)) => *n,
            _ => 0,
        }
    }

    pub fn set_i(&mut self, vr: u32, n: i32) {
        if let Some(Value::Integer(slot)) = self.slots.get_mut(vr as usize) {
            *slot = n;
        }
    }

    pub fn b(&self, vr: u32) -> bool {
        matches!(self.slots.get(vr as usize), Some(Value::Boolean(true)))
    }

    pub fn set_b(&mut self, vr: u32, b: bool) {
        if let Some(Value::Boolean(slot)) = self.slots.get_mut(vr as usize) {
            *slot = b;
        }
    }

    pub fn s(&self, vr: u32) -> &str {
        match self.slots.get(vr as usize) {
            Some(Value::String(s)) => s,
            _ => "",
        }
    }

    pub fn set_s(&mut self, vr: u32, s: &str) {
        if let Some(Value::String(slot)) = self.slots.get_mut(vr as usize) {
            s.clone_into(slot);
        }
    }

    /// `true` when there is one slot of the right type per variable (used to validate restored states).
    pub fn matches_table(&self, vars: &[Variable]) -> bool {
        self.slots.len() == vars.len() && self.slots.iter().zip(vars).all(|(s, v)| s.var_type() == v.var_type())
    }
}

/// A value set through one of the typed setters.
#[derive(Clone, Copy, Debug)]
pub enum Incoming<'a> {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'a str),
}

/// Every parameter selected by `which` is finite and within its [min, max]; the message names the first
/// one that is not.
pub fn check_parameter_ranges(
    vars: &[Variable],
    values: &Values,
    which: impl Fn(&Variable) -> bool,
) -> Result<(), String> {
    for var in vars.iter().filter(|v| v.causality == Causality::Parameter && which(v)) {
        let x = match var.start {
            Start::Real(_) => values.r(var.vr),
            Start::Integer(_) => values.i(var.vr) as f64,
            _ => continue,
        };
        let unit = var.unit.map(|u| format!(" {u}")).unwrap_or_default();
        if !x.is_finite() {
            return Err(format!("parameter '{}' = {} is not a finite number", var.name, G(x)));
        }
        let lo = var.min.unwrap_or(f64::NEG_INFINITY);
        let hi = var.max.unwrap_or(f64::INFINITY);
        if x < lo || x > hi {
            return Err(format!(
                "parameter '{}' = {}{unit} lies outside its range [{}, {}]",
                var.name,
                G(x),
                fmt_bound(var.min),
                fmt_bound(var.max)
            ));
        }
    }
    Ok(())
}

fn fmt_bound(b: Option<f64>) -> String {
    b.map(|x| G(x).to_string()).unwrap_or_else(|| "-".into())
}
