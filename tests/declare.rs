//! `variables!` end to end: the table it generates (value references, expanded vectors, per-component
//! descriptions and units), and the views it reads and writes, on a small model of its own.

use ims_fmu::variables::{Causality, Dependencies, Start, Variability};
use ims_fmu::views::ViewError;
use ims_fmu::{check_table, Values};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Gear {
    #[default]
    Low,
    High,
}

impl TryFrom<i32> for Gear {
    type Error = i32;
    fn try_from(n: i32) -> Result<Self, i32> {
        match n {
            1 => Ok(Gear::Low),
            2 => Ok(Gear::High),
            _ => Err(n),
        }
    }
}

impl From<Gear> for i32 {
    fn from(g: Gear) -> i32 {
        match g {
            Gear::Low => 1,
            Gear::High => 2,
        }
    }
}

/// Stands for a physics crate's parameter struct.
#[derive(Clone, Debug, Default, PartialEq)]
struct Physics {
    gain: f64,
    w: [f64; 3],
    gear: Gear,
}

#[derive(Clone, Debug, Default, PartialEq)]
struct Params {
    physics: Physics,
    label: String,
    on: bool,
    count: u32,
}

ims_fmu::variables! {
    /// The test model's inputs.
    inputs: struct Inputs;
    outputs: struct Outputs;
    parameters: Params;
    let AXIS = ["x axis", "y axis", "z axis"];

    /// Input u
    input u: Real = 0.5, unit "m";
    /// Output y, the
    /// second line joined
    output y: Real discrete, unit "m", depends inputs;
    /// Weight of the {AXIS} ({i})
    parameter w => physics.w: Real[3] = [1.0, 2.0, 3.0], unit ["m", "s", "kg"], range 0.0..=10.0;
    /// Gear: 1 = low, 2 = high
    parameter gear => physics.gear: Integer = 1, range 1..=2;
    parameter gain => physics.gain: Real tunable = 2.0, min -1.0;
    parameter label: String = "hi";
    parameter on: Boolean = true;
    /// Steps
    output n: Integer;
    parameter count: Integer = 3;
    /// Input v, appended
    input v: Real continuous = 0.0;
}

#[test]
fn value_references_follow_the_declarations_across_types() {
    let names: Vec<&str> = VARIABLES.iter().map(|v| v.name).collect();
    assert_eq!(
        names,
        ["u", "y", "w_1", "w_2", "w_3", "gear", "gain", "label", "on", "n", "count", "v"]
    );
    for (i, v) in VARIABLES.iter().enumerate() {
        assert_eq!(v.vr as usize, i, "{}", v.name);
    }
    assert_eq!(
        (
            vr::U,
            vr::Y,
            vr::W,
            vr::GEAR,
            vr::GAIN,
            vr::LABEL,
            vr::ON,
            vr::N,
            vr::COUNT,
            vr::V
        ),
        (0, 1, 2, 5, 6, 7, 8, 9, 10, 11)
    );
    check_table(&VARIABLES).unwrap();
}

#[test]
fn vectors_expand_with_their_components_descriptions_and_units() {
    let w: Vec<_> = VARIABLES[2..5]
        .iter()
        .map(|v| (v.name, v.description, v.unit, v.start, v.min, v.max))
        .collect();
    assert_eq!(
        w,
        [
            (
                "w_1",
                "Weight of the x axis (1)",
                Some("m"),
                Start::Real(1.0),
                Some(0.0),
                Some(10.0)
            ),
            (
                "w_2",
                "Weight of the y axis (2)",
                Some("s"),
                Start::Real(2.0),
                Some(0.0),
                Some(10.0)
            ),
            (
                "w_3",
                "Weight of the z axis (3)",
                Some("kg"),
                Start::Real(3.0),
                Some(0.0),
                Some(10.0)
            ),
        ]
    );
}

#[test]
fn attributes_are_as_declared() {
    let y = &VARIABLES[vr::Y as usize];
    assert_eq!(
        (y.causality, y.variability, y.start),
        (Causality::Output, Variability::Discrete, Start::NoneReal)
    );
    assert_eq!(y.description, "Output y, the second line joined");
    assert_eq!(y.dependencies, Dependencies::On(&["u", "v"]));
    let gain = &VARIABLES[vr::GAIN as usize];
    assert_eq!(
        (gain.variability, gain.min, gain.max, gain.description),
        (Variability::Tunable, Some(-1.0), None, "")
    );
    assert_eq!(VARIABLES[vr::GEAR as usize].start, Start::Integer(1));
    assert_eq!(
        (VARIABLES[vr::GEAR as usize].min, VARIABLES[vr::GEAR as usize].max),
        (Some(1.0), Some(2.0))
    );
    assert_eq!(VARIABLES[vr::LABEL as usize].start, Start::String("hi"));
    assert_eq!(VARIABLES[vr::ON as usize].variability, Variability::Fixed);
    let n = &VARIABLES[vr::N as usize];
    assert_eq!(
        (n.variability, n.start, n.dependencies),
        (Variability::Discrete, Start::NoneInteger, Dependencies::None)
    );
    assert_eq!(VARIABLES[vr::V as usize].causality, Causality::Input);
}

#[test]
fn views_read_the_start_values_and_round_trip() {
    let mut v = Values::from_table(&VARIABLES);
    let p = read_parameters(&v).unwrap();
    assert_eq!(
        p,
        Params {
            physics: Physics {
                gain: 2.0,
                w: [1.0, 2.0, 3.0],
                gear: Gear::Low
            },
            label: "hi".into(),
            on: true,
            count: 3
        }
    );
    assert_eq!(read_inputs(&v).unwrap(), Inputs { u: 0.5, v: 0.0 });

    let changed = Params {
        physics: Physics {
            gain: -0.5,
            w: [4.0, 5.0, 6.0],
            gear: Gear::High,
        },
        label: "ok".into(),
        on: false,
        count: 9,
    };
    write_parameters(&mut v, &changed);
    assert_eq!(read_parameters(&v).unwrap(), changed);
    assert_eq!(
        (v.r(vr::W + 1), v.i(vr::GEAR), v.s(vr::LABEL), v.b(vr::ON)),
        (5.0, 2, "ok", false)
    );

    write_outputs(&mut v, &Outputs { y: 7.5, n: 4 });
    assert_eq!((v.r(vr::Y), v.i(vr::N)), (7.5, 4));
    assert_eq!(read_outputs(&v).unwrap(), Outputs { y: 7.5, n: 4 });
    // The other variables are untouched.
    assert_eq!(read_parameters(&v).unwrap(), changed);
}

#[test]
fn integers_the_field_cannot_hold_are_errors_naming_the_variable() {
    let mut v = Values::from_table(&VARIABLES);
    v.set_i(vr::GEAR, 7);
    assert_eq!(
        read_parameters(&v),
        Err(ViewError {
            variable: "gear",
            value: 7
        })
    );
    v.set_i(vr::GEAR, 2);
    v.set_i(vr::COUNT, -1);
    let e = read_parameters(&v).unwrap_err();
    assert_eq!(e.to_string(), "variable 'count' = -1 is not a value the model knows");
    // Writing a count beyond i32 saturates.
    let mut p = Params {
        count: u32::MAX,
        ..Params::default()
    };
    p.physics.gear = Gear::High;
    write_parameters(&mut v, &p);
    assert_eq!(v.i(vr::COUNT), i32::MAX);
}
