//! The reference estimate (`ims_control::reference`): exact references keep the paper's backward
//! differences bit for bit; a held one is followed half a hold late; a noisy one at rest holds still; a
//! repeated timestamp brings nothing new.

use ims_control::planner;
use ims_control::reference::{RefParams, RefState};
use nalgebra::Vector2;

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

/// `x` rounded to whole millimetres, as a set-point in mm delivers it.
fn mm(x: f64) -> f64 {
    (x * 1e3).round() * 1e-3
}

#[test]
fn a_quantized_reference_leaving_a_level_moves_at_once_from_its_edge() {
    // Up 1 mm every 15 ms to 0.5 m, 150 ms there (a turn-around), then down 1 mm every 15 ms: the first new
    // value says the reference has just crossed 0.4995 m, and no later sample is taken for a rest at the
    // old level.
    let steps = |t: f64| 1e-3 * (1.0 + (t / 0.015 + 1e-9).floor());
    let x_d = |t: f64| {
        if t < 0.3 {
            (0.48 + steps(t)).min(0.5)
        } else if t < 0.45 {
            0.5
        } else {
            0.5 - steps(t - 0.45)
        }
    };
    let mut s = RefState::new(mm(x_d(0.0)));
    for k in 0..150 {
        let t = k as f64 * T;
        let (n, r) = s.step(&P, t, 0.0, mm(x_d(t)));
        if (t - 0.45).abs() < 1e-9 {
            assert!(!r.trusted);
            assert_eq!((r.x, r.v), (0.4995, 0.0), "the first new value");
        } else if t > 0.45 {
            assert!(
                r.x < 0.4996 && n.rest.is_none_or(|x| x < 0.4996),
                "t = {t}: {} {:?}",
                r.x,
                n.rest
            );
        }
        s = n;
    }
}

/// The plan on `x_d` as received (`seen`), from t = 0 to `t1` \[s\], at the default T_s: how far x_r passes
/// `target` \[m\] (moving towards it in direction `dir`) once the received value is `target`, and the
/// plan's last state.
fn plan_past(seen: impl Fn(f64) -> f64, t1: f64, target: f64, dir: f64) -> (f64, Vector2<f64>) {
    let c = ims_control::ControllerParams::default();
    let l = c.limits();
    let a_span = c.a_max - c.a_min;
    let mut s = RefState::new(seen(0.0));
    let mut xr = Vector2::new(seen(0.0), 0.0);
    let (mut arrived, mut worst) = (false, 0.0f64);
    for k in 0..(t1 / T).round() as usize {
        let t = k as f64 * T;
        let x = seen(t);
        let (n, r) = s.step(&P, t, 0.0, x);
        let st = planner::step_in_stroke(&l, &c.stroke(), xr, r.x, r.v, r.a, r.catch_up(P.w), r.band(P.w, a_span))
            .expect("finite");
        arrived |= x == target;
        if arrived {
            worst = worst.max(dir * (xr[0] - target));
        }
        xr = st.next;
        s = n;
    }
    (worst, xr)
}

/// x_d as received, a function of time.
type Seen = Box<dyn Fn(f64) -> f64>;

const SHIFTS: [f64; 5] = [0.0, 0.0013, 0.0021, 0.0036, 0.0044];

#[test]
fn a_plan_on_a_millimetre_set_point_never_passes_its_final_value() {
    // Case 1's return (0.5 m -> 0.1 m, the quintic over 1.6 s) in whole millimetres, for several phases of
    // the samples against the move: once the received value is the final one, the plan does not pass it
    // by more than 0.1 mm, and it comes to rest there.
    for shift in SHIFTS {
        let (worst, xr) = plan_past(|t| mm(0.6 - quintic(t - 0.5 - shift)), 4.0, 0.1, -1.0);
        assert!(
            worst <= 0.1e-3,
            "shift {shift}: x_r passes 0.1 m by {:.3} mm",
            worst * 1e3
        );
        assert!(
            (xr[0] - 0.1).abs() < 1e-9 && xr[1].abs() < 1e-9,
            "shift {shift}: rest at {xr:?}"
        );
    }
}

#[test]
fn a_plan_catching_up_case_3_stops_on_its_target() {
    // Case 3 cruises at 0.6 m/s, faster than v_max: the plan runs behind and must brake for the stop at
    // 0.5 m. Exact, held for 10 ms and quantized to 0.1 mm or 1 mm it does not pass 0.5 m by more than 0.1 mm.
    let x_d = |t: f64| ims_cases::Case::Three.reference(t).x_d;
    for shift in SHIFTS {
        let seen: [(&str, Seen); 4] = [
            ("exact", Box::new(move |t| x_d(t - shift))),
            (
                "held 10 ms",
                Box::new(move |t| x_d((t / 0.01 + 1e-9).floor() * 0.01 - shift)),
            ),
            ("0.1 mm", Box::new(move |t| (x_d(t - shift) * 1e4).round() * 1e-4)),
            ("1 mm", Box::new(move |t| mm(x_d(t - shift)))),
        ];
        for (name, f) in seen {
            let (worst, xr) = plan_past(f, 4.0, 0.5, 1.0);
            assert!(
                worst <= 0.1e-3,
                "{name}, shift {shift}: x_r passes 0.5 m by {:.3} mm",
                worst * 1e3
            );
            assert!((xr[0] - 0.5).abs() < 1e-6, "{name}, shift {shift}: ends at {xr:?}");
        }
    }
}
