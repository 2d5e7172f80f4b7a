//! Values of all variables of one instance, indexed by value reference.

use serde::{Deserialize, Serialize};

use crate::variables::{Start, Variable};

/// The value store: one vector per FMI type, index = value reference.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values {
    pub real: Vec<f64>,
    pub integer: Vec<i32>,
    pub boolean: Vec<bool>,
    pub string: Vec<String>,
}

impl Values {
    /// Start values of a table (0 / false / "" where a variable has none).
    pub fn from_table(vars: &[Variable]) -> Self {
        let mut v = Values { real: Vec::new(), integer: Vec::new(), boolean: Vec::new(), string: Vec::new() };
        for var in vars {
            match var.start {
                Start::Real(x) => v.real.push(x),
                Start::NoneReal => v.real.push(0.0),
                Start::Integer(n) => v.integer.push(n),
                Start::NoneInteger => v.integer.push(0),
                Start::Boolean(b) => v.boolean.push(b),
                Start::NoneBoolean => v.boolean.push(false),
                Start::String(s) => v.string.push(s.to_owned()),
            }
        }
        v
    }

    /// Real value by value reference (NaN for an unknown one, which the model's checks then catch).
    pub fn r(&self, vr: u32) -> f64 {
        self.real.get(vr as usize).copied().unwrap_or(f64::NAN)
    }

    /// Sets a Real value by value reference; an unknown one is ignored (tables are checked by tests).
    pub fn set_r(&mut self, vr: u32, x: f64) {
        if let Some(slot) = self.real.get_mut(vr as usize) {
            *slot = x;
        }
    }

    pub fn i(&self, vr: u32) -> i32 {
        self.integer.get(vr as usize).copied().unwrap_or(0)
    }

    pub fn set_i(&mut self, vr: u32, n: i32) {
        if let Some(slot) = self.integer.get_mut(vr as usize) {
            *slot = n;
        }
    }

    pub fn b(&self, vr: u32) -> bool {
        self.boolean.get(vr as usize).copied().unwrap_or(false)
    }

    pub fn set_b(&mut self, vr: u32, b: bool) {
        if let Some(slot) = self.boolean.get_mut(vr as usize) {
            *slot = b;
        }
    }

    /// `true` when the vectors have the lengths the table demands (used to validate restored states).
    pub fn matches_table(&self, vars: &[Variable]) -> bool {
        let t = Values::from_table(vars);
        t.real.len() == self.real.len()
            && t.integer.len() == self.integer.len()
            && t.boolean.len() == self.boolean.len()
            && t.string.len() == self.string.len()
    }
}
