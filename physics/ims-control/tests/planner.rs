//! Properties of the constrained trajectory planner (paper Section 3.1), checked against analytic
//! minimum-time solutions.

use ims_control::planner::{self, Limits};
use ims_control::{update, ControllerParams, ControllerState, Measurements, Mode};
use nalgebra::Vector2;
use proptest::prelude::*;

const T: f64 = 5e-3;

fn lim(a_min: f64, a_max: f64) -> Limits {
    Limits {
        t_s: T,
        v_min: -0.5,
        v_max: 0.5,
        a_min,
        a_max,
        ff_guard: 0.03,
    }
}

/// Analytic minimum time of a rest-to-rest move of length |d| with acceleration a1, deceleration a2
/// (both > 0) and speed limit v.
fn t_min(d: f64, v: f64, a1: f64, a2: f64) -> f64 {
    let d = d.abs();
    let d_full = v * v / 2.0 * (1.0 / a1 + 1.0 / a2);
    if d <= d_full {
        let vp = (2.0 * d * a1 * a2 / (a1 + a2)).sqrt();
        vp / a1 + vp / a2
    } else {
        d / v + v / (2.0 * a1) + v / (2.0 * a2)
    }
}

/// Runs the filter from rest at 0 towards a constant target `d` (exact zero reference derivatives).
/// Returns (arrival time, max overshoot beyond d, trajectory of (xr_ddot, next state)).
/// (arrival time, overshoot, per sample (xr_ddot, next state)).
type Response = (Option<f64>, f64, Vec<(f64, Vector2<f64>)>);

fn step_response(l: &Limits, d: f64, n: usize) -> Response {
    let mut xr = Vector2::new(0.0, 0.0);
    let mut arrive = None;
    let mut overshoot: f64 = 0.0;
    let mut traj = Vec::new();
    for j in 0..n {
        let st = planner::step(l, xr, d, 0.0, 0.0).expect("finite");
        xr = st.next;
        traj.push((st.xr_ddot, xr));
        overshoot = overshoot.max((xr[0] - d) * d.signum());
        let at = (xr[0] - d).abs() < 1e-12 && xr[1].abs() < 1e-12;
        if at && arrive.is_none() {
            arrive = Some((j + 1) as f64 * T);
        }
        if !at {
            arrive = None;
        }
    }
    (arrive, overshoot, traj)
}

#[test]
fn rest_to_rest_takes_the_minimum_time_within_one_sample() {
    for &(a_min, a_max) in &[(-1.0, 1.0), (-2.0, 1.0), (-1.0, 3.0)] {
        let l = lim(a_min, a_max);
        for &d in &[0.004, 0.05, 0.1, 0.25, 0.4, 0.55, -0.03, -0.2, -0.4] {
            let (a1, a2) = if d > 0.0 { (a_max, -a_min) } else { (-a_min, a_max) };
            let want = t_min(d, 0.5, a1, a2);
            let (arrive, overshoot, traj) = step_response(&l, d, 2000);
            let got = arrive.expect("reaches the target and stays");
            assert!(
                (got - want).abs() <= T + 1e-9,
                "a=({a_min},{a_max}) d={d}: arrival {got} s, analytic minimum {want} s"
            );
            assert!(overshoot <= 1e-12, "d={d}: overshoot {overshoot}");
            for (acc, x) in &traj {
                assert!(*acc >= a_min - 1e-12 && *acc <= a_max + 1e-12, "acc {acc}");
                assert!(x[1] >= -0.5 - 1e-12 && x[1] <= 0.5 + 1e-12, "vel {}", x[1]);
            }
        }
    }
}

#[test]
fn no_chattering_at_rest() {
    let l = lim(-1.0, 1.0);
    let (_, _, traj) = step_response(&l, 0.2, 1000);
    // After arrival (well before sample 400 = 2 s) the input and velocity are exactly zero.
    for (acc, x) in &traj[400..] {
        assert_eq!(*acc, 0.0);
        assert_eq!(x[1], 0.0);
        assert_eq!(x[0], 0.2);
    }
    // Starting exactly at the reference: nothing moves, ever.
    let mut xr = Vector2::new(0.3, 0.0);
    for _ in 0..1000 {
        let st = planner::step(&l, xr, 0.3, 0.0, 0.0).unwrap();
        assert_eq!(st.v, 0.0);
        xr = st.next;
    }
    assert_eq!(xr, Vector2::new(0.3, 0.0));
}

#[test]
fn feasible_reference_is_tracked_exactly_after_the_transient() {
    // 0.05 m sine at 2 rad/s: |v| <= 0.1 m/s, |a| <= 0.2 m/s^2, inside the bounds.
    let l = lim(-1.0, 1.0);
    let r = |t: f64| {
        (
            0.3 + 0.05 * (2.0 * t).sin(),
            0.1 * (2.0 * t).cos(),
            -0.2 * (2.0 * t).sin(),
        )
    };
    let mut xr = Vector2::new(0.25, 0.0);
    let mut max_late: f64 = 0.0;
    for j in 0..2000 {
        let t = j as f64 * T;
        let (x, xd, xdd) = r(t);
        if t > 2.0 {
            max_late = max_late.max((xr[0] - x).abs()).max((xr[1] - xd).abs());
        }
        xr = planner::step(&l, xr, x, xd, xdd).unwrap().next;
    }
    // The exact discrete tracking error is the trapezoid rule's O(T^3 * jerk) per step only.
    assert!(max_late < 1e-6, "tracking error after transient {max_late}");
}

/// Planner outputs through the controller (reference derivatives by backward differences).
fn planned(xd: impl Fn(f64) -> f64, n: usize) -> Vec<(f64, f64, f64, f64)> {
    let p = ControllerParams::default();
    let m = |t: f64| Measurements {
        x: 0.1,
        x_dot: 0.0,
        p1: 2e6,
        p2: 2e6,
        x_d: xd(t),
    };
    let mut s = ControllerState::new(&p, &m(0.0));
    let mut v = Vec::new();
    for j in 0..n {
        let t = j as f64 * T;
        let (ns, o) = update(&p, &s, &m(t));
        assert!(o.fault.is_none());
        v.push((t, o.x_r, o.x_r_dot, o.x_r_ddot));
        s = ns;
    }
    v
}

#[test]
fn step_jump_in_x_d_is_absorbed() {
    // x_d jumps from 0.1 m to 0.4 m at 0.5 s; the differenced xd_dot is 60 m/s for one sample.
    let tr = planned(|t| if t >= 0.5 - 1e-12 { 0.4 } else { 0.1 }, 800);
    let mut arrive = None;
    for &(t, x, v, a) in &tr {
        assert!((-1.0 - 1e-12..=1.0 + 1e-12).contains(&a), "t={t}: a={a}");
        assert!((-0.5 - 1e-12..=0.5 + 1e-12).contains(&v), "t={t}: v={v}");
        assert!(x <= 0.4 + 1e-12, "t={t}: overshoot {x}");
        if arrive.is_none() && (x - 0.4).abs() < 1e-12 && v == 0.0 {
            arrive = Some(t - 0.5);
        }
    }
    let got = arrive.expect("arrives");
    let want = t_min(0.3, 0.5, 1.0, 1.0);
    // The output at sample j is the state before step j: one sample of filter latency.
    assert!(
        (got - want).abs() <= T + 1e-9,
        "arrival {got} s after the jump, minimum {want} s"
    );
}

#[test]
fn ramp_through_differences_is_tracked_exactly() {
    // 0.3 m/s ramp from 0.5 s: differences are exact two samples after the kink.
    let tr = planned(|t| 0.1 + 0.3 * (t - 0.5).max(0.0), 600);
    // (Until 1.9 s, at 0.52 m: later the plan brakes for the end of the usable stroke at 0.595 m.)
    for &(t, x, v, _) in tr.iter().filter(|s| s.0 > 1.5 && s.0 < 1.9) {
        let xd = 0.1 + 0.3 * (t - 0.5);
        assert!((x - xd).abs() < 1e-9 && (v - 0.3).abs() < 1e-9, "t={t}: x_r={x} v={v}");
    }
}

#[test]
fn c3_passes_the_reference_through() {
    let p = ControllerParams::default().with_mode(Mode::C3);
    let m = |xd: f64| Measurements {
        x: 0.1,
        x_dot: 0.0,
        p1: 2e6,
        p2: 2e6,
        x_d: xd,
    };
    let s = ControllerState::new(&p, &m(0.1));
    let (s, o) = update(&p, &s, &m(0.1));
    assert_eq!((o.x_r, o.x_r_dot, o.x_r_ddot), (0.1, 0.0, 0.0));
    let (_, o) = update(&p, &s, &m(0.11));
    assert_eq!(o.x_r, 0.11);
    assert!((o.x_r_dot - 2.0).abs() < 1e-9 && (o.x_r_ddot - 400.0).abs() < 1e-6);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Any reference (random steps, steep ramps, fast sines), any bounds: (37) holds at every sample.
    #[test]
    fn bounds_always_hold(
        amp in 0.0..2.0f64, w in 0.1..60.0f64, jump in -1.0..1.0f64, slope in -5.0..5.0f64,
        a_min in -5.0..-0.1f64, a_max in 0.1..5.0f64, v_min in -2.0..-0.05f64, v_max in 0.05..2.0f64,
    ) {
        let l = Limits { t_s: T, v_min, v_max, a_min, a_max, ff_guard: 0.03 };
        let r = |t: f64| amp * (w * t).sin() + if t > 0.7 { jump } else { 0.0 } + slope * (t - 1.2).max(0.0);
        let mut xr = Vector2::new(0.0, 0.0);
        let (mut xd_prev, mut xdd_prev) = (r(0.0), 0.0);
        for j in 0..600 {
            let x = r(j as f64 * T);
            let xd = if j == 0 { 0.0 } else { (x - xd_prev) / T };
            let xdd = if j == 0 { 0.0 } else { (xd - xdd_prev) / T };
            let st = planner::step(&l, xr, x, xd, xdd).unwrap();
            prop_assert!(st.xr_ddot >= a_min - 1e-9 && st.xr_ddot <= a_max + 1e-9, "acc {}", st.xr_ddot);
            prop_assert!(st.next[1] >= v_min - 1e-9 && st.next[1] <= v_max + 1e-9, "vel {}", st.next[1]);
            xr = st.next;
            xd_prev = x;
            xdd_prev = xd;
        }
    }
}

#[test]
fn transformation_isolates_the_sample_time() {
    // Eqs. (12)-(16): with W = [[T^2, -T^2/2], [0, T]], W^-1 A_c W = A_d and W^-1 B_c = B_d.
    for t in [1e-3, 5e-3, 0.02] {
        let w = nalgebra::Matrix2::new(t * t, -t * t / 2.0, 0.0, t);
        let wi = planner::w_inv(t);
        assert!((wi * w - nalgebra::Matrix2::identity()).norm() < 1e-12);
        assert!((w.try_inverse().unwrap() - wi).norm() < 1e-9 * wi.norm());
        let a_d = wi * planner::a_c(t) * w;
        let b_d = wi * planner::b_c(t);
        assert!(
            (a_d - nalgebra::Matrix2::new(1.0, 1.0, 0.0, 1.0)).norm() < 1e-12,
            "{a_d}"
        );
        assert!((b_d - Vector2::new(1.0, 1.0)).norm() < 1e-12, "{b_d}");
    }
}

// ---------------------------------------------------------------- usable stroke

/// The usable stroke of the default parameters.
fn stroke() -> planner::Stroke {
    ControllerParams::default().stroke()
}

#[test]
fn the_default_stroke_lies_a_few_mm_inside_the_end_stops() {
    let s = stroke();
    assert_eq!((s.lo, s.hi), (0.005, 0.595));
}

#[test]
fn a_ramp_ending_near_the_stroke_end_is_stopped_inside_it() {
    // A feasible 0.3 m/s ramp from 0.1 m to 0.58 m that stops abruptly: without the stroke the filter
    // needs v^2/(2|a_min|) = 45 mm to stop and plans x_r to 0.6265 m, into the end stop at 0.6 m.
    let ramp = |t: f64| (0.1 + 0.3 * (t - 0.5).max(0.0)).min(0.58);
    let tr = planned(ramp, 1200);
    let peak = tr.iter().map(|s| s.1).fold(f64::MIN, f64::max);
    assert!(peak <= stroke().hi, "x_r peaks at {peak}");
    assert!(
        peak > 0.58,
        "the move still overshoots the reference a little ({peak}): it is the stroke that stops it"
    );
    // It decelerates in time: the velocity reaches zero at the stroke end, never with speed at it.
    for w in tr.windows(2) {
        assert!(w[1].1 <= stroke().hi);
        if w[1].1 >= stroke().hi - 1e-12 {
            assert!(w[1].2.abs() < 0.01, "at the end with {} m/s", w[1].2);
        }
    }
    // And comes back to the reference.
    let last = tr.last().unwrap();
    assert!((last.1 - 0.58).abs() < 1e-9 && last.2.abs() < 1e-9, "{last:?}");
}

#[test]
fn a_reference_beyond_the_stroke_is_clamped() {
    let tr = planned(|t| if t > 0.2 { 0.7 } else { 0.1 }, 1200);
    assert!(tr.iter().all(|s| s.1 <= stroke().hi));
    let last = tr.last().unwrap();
    assert!((last.1 - stroke().hi).abs() < 1e-12 && last.2 == 0.0, "{last:?}");
    let tr = planned(|t| if t > 0.2 { -0.3 } else { 0.1 }, 1200);
    assert!(tr.iter().all(|s| s.1 >= stroke().lo));
    assert!((tr.last().unwrap().1 - stroke().lo).abs() < 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Any reference, any bounds, any start inside the stroke: x_r never leaves the usable stroke, and
    /// the acceleration and velocity bounds still hold.
    #[test]
    fn the_plan_never_leaves_the_stroke(
        amp in 0.0..2.0f64, w in 0.1..60.0f64, jump in -1.0..1.0f64, slope in -5.0..5.0f64,
        a_min in -5.0..-0.1f64, a_max in 0.1..5.0f64, v_min in -2.0..-0.05f64, v_max in 0.05..2.0f64,
        x0 in 0.005..0.595f64,
    ) {
        let l = Limits { t_s: T, v_min, v_max, a_min, a_max, ff_guard: 0.03 };
        let s = stroke();
        let r = |t: f64| s.clamp(x0 + amp * (w * t).sin() + if t > 0.7 { jump } else { 0.0 } + slope * (t - 1.2).max(0.0));
        let mut xr = Vector2::new(x0, 0.0);
        let (mut xd_prev, mut xdd_prev) = (r(0.0), 0.0);
        for j in 0..800 {
            let x = r(j as f64 * T);
            let xd = if j == 0 { 0.0 } else { (x - xd_prev) / T };
            let xdd = if j == 0 { 0.0 } else { (xd - xdd_prev) / T };
            let st = planner::step_in_stroke(&l, &s, xr, x, xd, xdd, 0.0, planner::Band::NONE).unwrap();
            prop_assert!(s.contains(st.next[0]), "x_r {} outside the stroke at sample {j}", st.next[0]);
            prop_assert!(st.xr_ddot >= a_min - 1e-9 && st.xr_ddot <= a_max + 1e-9, "acc {}", st.xr_ddot);
            prop_assert!(st.next[1] >= v_min - 1e-9 && st.next[1] <= v_max + 1e-9, "vel {}", st.next[1]);
            xr = st.next;
            xd_prev = x;
            xdd_prev = xd;
        }
    }
}

/// A plan far behind a reference that then brakes to rest (re-enabled mid-move, or a reference faster
/// than v_max) brakes for where the reference stops, not only for its speed: x_r never passes the final
/// set-point and comes to rest on it. Case 1's reference, the plan held at 0.39 m until 3.5 s (as
/// after a disabled spell): it catches up the descent faster than the reference moves just as the
/// reference brakes near the planner's limit.
#[test]
fn a_plan_catching_up_a_braking_reference_does_not_pass_its_set_point() {
    let l = lim(-1.0, 1.0);
    let s = stroke();
    let r = |t: f64| ims_cases::Case::One.reference(t);
    let mut xr = Vector2::new(0.39, 0.0);
    let (mut under, mut end) = (0.0f64, xr);
    for j in 700..1400 {
        let x = r(j as f64 * T);
        let st = planner::step_in_stroke(&l, &s, xr, x.x_d, x.x_d_dot, x.x_d_ddot, 0.0, planner::Band::NONE).unwrap();
        xr = st.next;
        under = under.max(0.1 - xr[0]);
        end = xr;
    }
    assert!(under <= 1e-9, "x_r passes the set-point by {:.3} mm", under * 1e3);
    assert!((end[0] - 0.1).abs() < 1e-9 && end[1] == 0.0, "x_r ends at {end:?}");
}

/// Deterministic pseudo-noise, uniform in [-1, 1].
fn lcg(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

#[test]
fn equal_margins_keep_a_plan_on_a_noisy_reference_near_the_limit() {
    // A reference accelerating at 0.9 m/s^2 (limit 1 m/s^2), seen through an estimate whose position
    // scatters by 0.2 mm and velocity by 10 mm/s: the full margins (0.1 up, 1.9 down) correct every
    // scatter ahead at once and every one behind slowly, so the plan falls behind; equal margins do not.
    let l = Limits {
        t_s: T,
        v_min: -0.5,
        v_max: 0.5,
        a_min: -1.0,
        a_max: 1.0,
        ff_guard: 0.03,
    };
    let s = planner::Stroke { lo: 0.0, hi: 1.0 };
    let lag = |band: planner::Band| {
        let mut seed = 7u64;
        let mut xr = Vector2::new(0.1, 0.0);
        let mut sum = 0.0;
        let n = 100;
        for k in 0..n {
            let t = k as f64 * T;
            let (x, v) = (0.1 + 0.45 * t * t, 0.9 * t);
            let (xn, vn) = (x + 0.2e-3 * lcg(&mut seed), v + 0.01 * lcg(&mut seed));
            let st = planner::step_in_stroke(&l, &s, xr, xn, vn, 0.9, 0.0, band).unwrap();
            sum += xr[0] - x;
            xr = st.next;
        }
        sum / n as f64
    };
    let full = lag(planner::Band::NONE);
    let equal = lag(planner::Band { x: 1e-3, v: 0.05 });
    println!(
        "mean error of the plan: full margins {:.3} mm, equal margins {:.3} mm",
        full * 1e3,
        equal * 1e3
    );
    assert!(full < -0.25e-3, "full margins: {:.3} mm", full * 1e3);
    assert!(equal.abs() < 0.1e-3, "equal margins: {:.3} mm", equal * 1e3);
}
