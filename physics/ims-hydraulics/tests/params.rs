//! Parameter validation names the offending parameter.

use ims_hydraulics::*;

fn name_of(p: PlantParams) -> &'static str {
    p.validate().unwrap_err().name
}

#[test]
fn defaults_are_valid_and_match_the_design() {
    let p = PlantParams::default();
    p.validate().unwrap();
    assert!((p.A1 - 6.3617e-3).abs() < 1e-7 && (p.A2 - 3.0638e-3).abs() < 1e-7);
}

#[test]
fn validate_names_the_parameter() {
    let d = PlantParams::default();
    assert_eq!(name_of(PlantParams { A2: d.A1, ..d }), "A2");
    assert_eq!(name_of(PlantParams { A1: -1.0, ..d }), "A1");
    assert_eq!(name_of(PlantParams { m: 0.0, ..d }), "m");
    assert_eq!(name_of(PlantParams { beta_e: f64::NAN, ..d }), "beta_e");
    assert_eq!(
        name_of(PlantParams {
            kv1: f64::INFINITY,
            ..d
        }),
        "kv1"
    );
    assert_eq!(name_of(PlantParams { kv2: 0.0, ..d }), "kv2");
    assert_eq!(name_of(PlantParams { V01: 0.0, ..d }), "V01");
    assert_eq!(name_of(PlantParams { V02: -1e-4, ..d }), "V02");
    assert_eq!(name_of(PlantParams { Ps: d.Pt, ..d }), "Ps");
    assert_eq!(name_of(PlantParams { x0: 0.61, ..d }), "x0");
    assert_eq!(name_of(PlantParams { x0: -0.01, ..d }), "x0");
    assert_eq!(name_of(PlantParams { tau_spool: -0.1, ..d }), "tau_spool");
    assert_eq!(name_of(PlantParams { p_cr: 0.0, ..d }), "p_cr");
    assert_eq!(
        name_of(PlantParams {
            x_max: 0.0,
            x0: 0.0,
            ..d
        }),
        "x_max"
    );
    let e = PlantParams { b: -1.0, ..d }.validate().unwrap_err();
    assert!(e.to_string().contains(" b = -1"), "{e}");
    // initial() validates too
    assert_eq!(
        PlantState::initial(&PlantParams { m: -1.0, ..d }, 0.0)
            .unwrap_err()
            .name,
        "m"
    );
}
