//! The declarations cover the physics crates' parameter structs: every field of `ControllerParams` and
//! `PlantParams` is read from a variable and written back, so none is silently left at its default.
//! Each field is changed on its own (through serde, so the test names no field by hand), written into the
//! values with the generated view and read back.

use ims_fmu::views::ViewError;
use ims_fmu::Values;
use serde::{de::DeserializeOwned, Serialize};
use serde_json::Value;

/// Values differing from `x` that a field of its JSON shape may take (x*1.5 + 0.3125 is a fixed point
/// only at -0.625).
fn changed(x: &Value) -> Vec<Value> {
    const VARIANTS: [&str; 11] = [
        "C1",
        "C2",
        "C3",
        "Baseline",
        "DelayRobust",
        "Printed",
        "Flow",
        "Input",
        "Estimated",
        "Position",
        "Velocity",
    ];
    match x {
        Value::Number(n) if n.is_u64() => vec![Value::from(n.as_u64().unwrap_or(0) + 1)],
        Value::Number(n) => vec![Value::from(n.as_f64().unwrap_or(0.0) * 1.5 + 0.3125)],
        Value::Bool(b) => vec![Value::Bool(!b)],
        Value::String(s) => VARIANTS.iter().filter(|v| *v != s).map(|v| Value::from(*v)).collect(),
        Value::Array(items) => vec![Value::Array(items.iter().map(|i| changed(i).remove(0)).collect())],
        other => panic!("a field of an unexpected shape: {other}"),
    }
}

/// The paths of the leaf fields of `x`, descending into nested structs (a law's gains).
fn leaves(x: &Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match x {
        Value::Object(fields) => {
            for (key, item) in fields {
                path.push(key.clone());
                leaves(item, path, out);
                path.pop();
            }
        }
        _ => out.push(path.clone()),
    }
}

fn at<'a>(x: &'a mut Value, path: &[String]) -> &'a mut Value {
    path.iter().fold(x, |x, key| &mut x[key.as_str()])
}

/// For each leaf field of the sub-struct `get(base)`: a parameter set with only that field changed
/// survives `write` then `read`.
fn every_field_is_declared<P: Clone + PartialEq + std::fmt::Debug, S: Serialize + DeserializeOwned>(
    values: &Values,
    read: fn(&Values) -> Result<P, ViewError>,
    write: fn(&mut Values, &P),
    get: fn(&P) -> &S,
    set: fn(&mut P, S),
) -> usize {
    let base = read(values).unwrap();
    let mut json = serde_json::to_value(get(&base)).unwrap();
    let mut paths = Vec::new();
    leaves(&json, &mut Vec::new(), &mut paths);
    for path in &paths {
        let key = path.join(".");
        let sub = changed(at(&mut json, path))
            .into_iter()
            .find_map(|c| {
                let mut j = json.clone();
                *at(&mut j, path) = c;
                serde_json::from_value::<S>(j).ok()
            })
            .unwrap_or_else(|| panic!("no other value for field '{key}'"));
        let mut p = base.clone();
        set(&mut p, sub);
        assert_ne!(p, base, "field '{key}' changed");
        let mut v = values.clone();
        write(&mut v, &p);
        assert_eq!(
            read(&v).unwrap(),
            p,
            "field '{key}' is not carried by a declared variable"
        );
    }
    paths.len()
}

#[test]
fn every_controller_parameter_field_is_declared() {
    use ims_controller_fmu::variables::{read_parameters, write_parameters, VARIABLES};
    let v = Values::from_table(&VARIABLES);
    let n = every_field_is_declared(
        &v,
        read_parameters,
        write_parameters,
        |p| &p.control,
        |p, c| p.control = c,
    );
    assert!(n >= 60, "{n} fields");
}

#[test]
fn every_plant_parameter_field_is_declared() {
    use ims_plant_fmu::variables::{read_parameters, write_parameters, VARIABLES};
    let v = Values::from_table(&VARIABLES);
    let n = every_field_is_declared(&v, read_parameters, write_parameters, |p| &p.plant, |p, c| p.plant = c);
    assert!(n >= 20, "{n} fields");
}
