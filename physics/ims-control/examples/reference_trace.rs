//! Traces the reference estimate ([`ims_control::reference`]) on Case 1's x_d as an integrator may
//! deliver it: `cargo run -p ims-control --example reference_trace -- <exact|q<mm>|hold<ms>> [from] [to]`.
//! Prints per sample: t, the smooth x_d, the sample, the estimate, its error, trusted, hold, rest, and the
//! plan's error and velocity. `SHIFT=<ms>` starts the trajectory that much later (where the samples fall);
//! `A_MAX=<m/s^2>` sets the planner's acceleration limits to +-A_MAX. With `--summary` (after the times) it
//! prints only the RMS errors over [from, to] of the estimate and of the plan against the smooth x_d.

use ims_cases::Case;
use ims_control::planner::{step_in_stroke, Limits};
use ims_control::reference::{RefParams, RefState};
use ims_control::ControllerParams;
use nalgebra::Vector2;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind = args.get(1).map_or("exact", String::as_str);
    let from: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2.0);
    let to: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(2.2);
    let t_s = 0.005;
    let case = match std::env::var("CASE").as_deref() {
        Ok("3") => Case::Three,
        Ok("2") => Case::Two,
        _ => Case::One,
    };
    // SHIFT [ms]: the trajectory later by that much, to see how a result depends on where the samples fall.
    let shift: f64 = std::env::var("SHIFT")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .unwrap_or(0.0)
        * 1e-3;
    let x = |t: f64| case.reference(t - shift).x_d;
    let seen = |k: usize| {
        let t = k as f64 * t_s;
        if let Some(q) = kind.strip_prefix('q') {
            let q: f64 = q.parse::<f64>().unwrap_or(1.0) * 1e-3;
            (x(t) / q).round() * q
        } else if let Some(h) = kind.strip_prefix("hold") {
            let h: f64 = h.parse::<f64>().unwrap_or(10.0) * 1e-3;
            x((t / h + 1e-9).floor() * h)
        } else {
            x(t)
        }
    };
    let mut s = RefState::new(seen(0));
    let mut c = ControllerParams::default();
    if let Some(a) = std::env::var("A_MAX").ok().and_then(|s| s.parse::<f64>().ok()) {
        (c.a_min, c.a_max) = (-a, a);
    }
    let summary = args.iter().any(|a| a == "--summary");
    let (mut se, mut sp, mut n_s) = (0.0, 0.0, 0usize);
    let p = RefParams {
        t_s,
        w: c.ref_w,
        jerk: c.ref_jerk,
    };
    let lim = Limits { t_s, ..c.limits() };
    let mut xr = Vector2::new(seen(0), 0.0);
    for k in 0..1400 {
        let t = k as f64 * t_s;
        let (n, r) = s.step(&p, t, 0.0, seen(k));
        let plan = xr;
        if let Some(st) = step_in_stroke(
            &lim,
            &c.stroke(),
            xr,
            r.x,
            r.v,
            r.a,
            r.catch_up(c.ref_w),
            r.band(c.ref_w, c.a_max - c.a_min),
        ) {
            xr = st.next;
        }
        if t >= from && t <= to && summary {
            se += (r.x - x(t)).powi(2);
            sp += (plan[0] - x(t)).powi(2);
            n_s += 1;
        } else if t >= from && t <= to {
            println!(
                "{t:.3} {:.6} {:.6} {:.6} {:+.4}mm v {:.4} a {:.3} trusted {} hold {} rest {:?} x_r {:+.4}mm v_r {:.4}",
                x(t),
                seen(k),
                r.x,
                (r.x - x(t)) * 1e3,
                r.v,
                r.a,
                r.trusted,
                n.hold(),
                n.rest.is_some(),
                (plan[0] - x(t)) * 1e3,
                plan[1]
            );
        }
        s = n;
    }
    if summary {
        let rms = |s: f64| (s / n_s.max(1) as f64).sqrt() * 1e3;
        println!(
            "{kind} over [{from}, {to}] s: estimate RMS {:.3} mm, plan RMS {:.3} mm",
            rms(se),
            rms(sp)
        );
    }
}
