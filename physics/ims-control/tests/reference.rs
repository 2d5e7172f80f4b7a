//! The reference estimate (`ims_control::reference`): exact references keep the paper's backward
//! differences bit for bit; a held one is followed half a hold late; a noisy one at rest holds still; a
//! repeated timestamp brings nothing new.

use ims_control::reference::{RefParams, RefState};

const T: f64 = 0.005;
const P: RefParams = RefParams {
    t_s: T,
    w: 45.0,
    jerk: 50.0,
};

/// Case 1's rise: the quintic from 0.1 m to 0.5 m over 1.6 s starting at 0.5 s.
fn quintic(t: f64) -> f64 {
    let tau = ((t - 0.5) / 1.6).clamp(0.0, 1.0);
    0.1 + 0.4 * (10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5))
}

#[test]
fn an_exact_reference_gets_the_papers_backward_differences() {
    let mut s = RefState::new(quintic(0.0));
    let (mut prev, mut v_prev) = (quintic(0.0), 0.0);
    for k in 0..600 {
        let t = k as f64 * T;
        let x = quintic(t);
        let (n, r) = s.step(&P, t, 0.0, x);
        let v = if k == 0 { 0.0 } else { (x - prev) / T };
        let a = if k == 0 { 0.0 } else { (v - v_prev) / T };
        assert!(r.trusted, "t = {t}");
        assert_eq!((r.x, r.v, r.a), (x, v, a), "t = {t}");
        (prev, v_prev, s) = (x, v, n);
    }
}

#[test]
fn a_held_ramp_is_followed_half_a_hold_late() {
    // 0.1 m/s written every 20 ms (4 samples): the plan's reference is x(t - 10 ms). Its changes are all
    // equal, like a quantized reference's, but its values are no multiples of them.
    let ramp = |t: f64| 0.1003 + 0.1 * t;
    let mut s = RefState::new(ramp(0.0));
    for k in 0..400 {
        let t = k as f64 * T;
        let held = ramp((t / 0.02 + 1e-9).floor() * 0.02);
        let (n, r) = s.step(&P, t, 0.0, held);
        if t >= 1.0 {
            assert_eq!(n.hold(), 4, "t = {t}");
            assert!(!r.trusted);
            assert!(
                (r.x - ramp(t - 0.01)).abs() < 1e-9,
                "t = {t}: {} against {}",
                r.x,
                ramp(t - 0.01)
            );
            assert!((r.v - 0.1).abs() < 1e-6, "t = {t}: v = {}", r.v);
        }
        s = n;
    }
}

#[test]
fn a_noisy_reference_at_rest_holds_one_position() {
    // 50 um of deterministic pseudo-noise around 0.3 m.
    let mut seed = 1u64;
    let mut noise = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * 50e-6 * 3f64.sqrt()
    };
    let mut s = RefState::new(0.3);
    let (mut last, mut moves, mut moving, mut worst) = (None, 0, 0, 0.0f64);
    for k in 0..2000 {
        let t = k as f64 * T;
        let (n, r) = s.step(&P, t, 0.0, 0.3 + noise());
        if t >= 1.0 {
            worst = worst.max((r.x - 0.3).abs());
            moving += usize::from(r.v != 0.0);
            if last.is_some_and(|x| x != r.x) {
                moves += 1;
            }
            last = Some(r.x);
        }
        s = n;
    }
    println!(
        "not at rest {moving} of 1800 samples, moved {moves} times, worst {:.1} um",
        worst * 1e6
    );
    // The rest test releases the position now and then (a slope beyond 5 standard errors by chance): the
    // tracking filter's estimate then carries the noise for a few samples.
    assert!(moving <= 18, "{moving} of 1800 samples not at rest");
    assert!(moves <= 36, "the position moved at {moves} of 1800 samples");
    assert!(worst < 0.1e-3, "{:.1} um from the rest position", worst * 1e6);
}

#[test]
fn a_repeated_timestamp_brings_nothing_new() {
    // A 10 ms master step: the second update inside it sees the same input, 5 ms old.
    let ramp = |t: f64| 0.1 + 0.2 * t;
    let mut s = RefState::new(ramp(0.0));
    for k in 0..200 {
        let t = k as f64 * T;
        let set_at = (t / 0.01 + 1e-9).floor() * 0.01;
        let (n, r) = s.step(&P, t, t - set_at, ramp(set_at));
        if t >= 0.1 {
            assert!(r.trusted, "t = {t}");
            assert!((r.x - ramp(t)).abs() < 1e-12, "t = {t}: {} against {}", r.x, ramp(t));
            assert!((r.v - 0.2).abs() < 1e-9, "t = {t}");
        }
        s = n;
    }
}
