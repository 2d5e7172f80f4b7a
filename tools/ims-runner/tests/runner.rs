//! The native runner on the packaged FMUs (target/fmu; `cargo run --release -p fmu-build` first).
//! Trajectory equality with the fmpy harness is checked in tests/python/test_runner.py.

use std::path::PathBuf;

use ims_runner::fmu::Value;
use ims_runner::protocol;
use ims_runner::{Master, RunConfig, Runner, SensorConfig};

fn runner() -> Runner {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu");
    Runner::load(&dir).expect("load target/fmu (build it with `cargo run --release -p fmu-build`)")
}

fn config(case: i32, master: Master, record: &[&str]) -> RunConfig {
    RunConfig {
        case,
        master,
        step: 0.005,
        stop: None,
        scenario: Default::default(),
        plant: Default::default(),
        controller: [("mode".to_owned(), Value::Number(1.0))].into(),
        sensor: None,
        events: vec![],
        seed: 0,
        record: record.iter().map(|s| s.to_string()).collect(),
    }
}

const REC: [&str; 6] = ["t", "x", "x_d", "P1", "F_hat", "fault"];

#[test]
fn runs_back_to_back_repeat_exactly_after_reset() {
    let mut r = runner();
    let a = r.run(&config(1, Master::GaussSeidel, &REC)).unwrap();
    // Another case and master in between: nothing of it may leak into the next run.
    let mut other = config(3, Master::Jacobi, &REC);
    other.plant.insert("m".into(), Value::Number(550.0));
    r.run(&other).unwrap();
    let b = r.run(&config(1, Master::GaussSeidel, &REC)).unwrap();
    assert_eq!(a, b);
    let t = a.get("t").unwrap();
    assert_eq!(t.len(), 1401);
    assert!((t[1400] - 7.0).abs() < 1e-9);
    // The load estimate converges to the -32 kN load step of Case 1 (paper: within 5 %).
    let f_hat = *a.get("F_hat").unwrap().last().unwrap();
    assert!((f_hat + 32e3).abs() < 0.05 * 32e3, "final F_hat {f_hat}");
    assert!(a.get("fault").unwrap().iter().all(|&f| f == 0.0));
}

#[test]
fn masters_differ_by_the_exchange_delay() {
    let mut r = runner();
    let gs = r.run(&config(1, Master::GaussSeidel, &["x"])).unwrap();
    let j = r.run(&config(1, Master::Jacobi, &["x"])).unwrap();
    let d = gs.data[0]
        .iter()
        .zip(&j.data[0])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(d > 1e-7 && d < 5e-3, "max |x_GS - x_J| = {d}");
}

#[test]
fn sensor_delay_and_quantization_reach_the_controller() {
    let mut r = runner();
    let mut cfg = config(1, Master::GaussSeidel, &["x", "x_meas", "x_dot_meas"]);
    cfg.sensor = Some(SensorConfig {
        x_quant: 1e-6,
        delay: 2.0,
        velocity: Some("difference".into()),
        ..Default::default()
    });
    let tr = r.run(&cfg).unwrap();
    let (x, xm, vm) = (
        tr.get("x").unwrap(),
        tr.get("x_meas").unwrap(),
        tr.get("x_dot_meas").unwrap(),
    );
    for k in 0..x.len() {
        let q = ims_sensor::quantize(x[k.saturating_sub(2)], 1e-6);
        assert_eq!(xm[k], q, "sample {k}");
    }
    for k in 3..x.len() {
        assert!((vm[k] - (xm[k] - xm[k - 1]) / 0.005).abs() < 1e-9, "sample {k}");
    }
}

#[test]
fn a_bad_run_fails_alone_with_a_message_naming_the_problem() {
    let mut r = runner();
    let mut bad = config(1, Master::GaussSeidel, &["x"]);
    bad.plant.insert("no_such".into(), Value::Number(1.0));
    let e = r.run(&bad).unwrap_err();
    assert!(e.message.contains("ImsPlant") && e.message.contains("no_such"), "{e}");
    let mut neg = config(1, Master::GaussSeidel, &["x"]);
    neg.plant.insert("m".into(), Value::Number(-5.0));
    let e = r.run(&neg).unwrap_err();
    assert!(e.message.contains("ImsPlant") && e.message.contains('m'), "{e}");
    let e = r.run(&config(1, Master::GaussSeidel, &["nonsense"])).unwrap_err();
    assert!(e.message.contains("nonsense"), "{e}");
    // The runner goes on.
    let ok = r.run(&config(1, Master::GaussSeidel, &["x"])).unwrap();
    assert_eq!(ok.data[0].len(), 1401);
}

#[test]
fn the_protocol_answers_every_run_in_order() {
    let mut r = runner();
    let line = r#"{"runs": [
        {"case": 3, "master": "jacobi", "stop": 0.5, "record": ["t", "x"]},
        {"case": 3, "master": "jacobi", "stop": 0.5, "plant": {"m": "heavy"}},
        {"case": 9, "master": "jacobi"},
        {"case": 3, "master": "gauss-seidel", "stop": 0.5, "sensor": {"velocity": "sideways"}}
    ]}"#
    .replace('\n', " ");
    let resp = protocol::handle(&mut r, &line).unwrap();
    let st: Vec<_> = resp.results.iter().map(|x| x.status).collect();
    assert_eq!(st, ["ok", "error", "error", "error"]);
    assert_eq!(resp.results[0].signals, [("t".to_owned(), 101), ("x".to_owned(), 101)]);
    let payload = resp.payload();
    assert_eq!(payload.len(), 2 * 101 * 8);
    let t_last = f64::from_le_bytes(payload[100 * 8..101 * 8].try_into().unwrap());
    assert!((t_last - 0.5).abs() < 1e-12);
    assert_eq!(
        f64::from_le_bytes(payload[101 * 8..102 * 8].try_into().unwrap()),
        resp.results[0].data[1][0]
    );
    assert!(resp.results[1].error.as_ref().unwrap().contains("run config"));
    assert!(resp.results[2].error.as_ref().unwrap().contains("case"));
    assert!(resp.results[3].error.as_ref().unwrap().contains("sensor.velocity"));
    assert!(protocol::handle(&mut r, "{not json").is_err());
}
