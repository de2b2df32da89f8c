//! Rolling resistance (constant directional torque, `law.rs`) against the exact
//! rolling deceleration: a sphere rolling without slip on a plane, resisted by
//! M_r = −μ_r R F_n ω̂, obeys m a = F_t and I a/R = −F_t R − μ_r R m g, so
//! a = −μ_r g/(1 + I/(m R²)) = −(5/7) μ_r g (I = 2/5 m R²). Exact for rigid rolling;
//! the contact springs only add a small oscillation about it.

use octograin::dem::law::{ContactLaw, Damping, Normal, Tangential};
use octograin::dem::{Dem, Params, Plane, Setup};
use octograin::parallel::Comm;

const R: f64 = 0.5e-3;
const RHO: f64 = 2500.0;
const KN: f64 = 1e3;
const G: f64 = 9.81;

fn law(mu_r: f64) -> ContactLaw {
    ContactLaw {
        normal: Normal::Linear { kn: KN },
        damping: Damping::Restitution(0.5),
        tangential: Tangential::History {
            kt: 2.0 / 7.0 * KN,
            gamma_t: 0.0,
        },
        mu: 0.5,
        rolling: mu_r,
    }
}

/// Least-squares slope of v_x(t) over 10..50 ms of rolling at 5 cm/s.
fn deceleration(mu_r: f64) -> f64 {
    let c = Comm::Serial;
    let mut s = Setup::new(Params::new(law(mu_r), law(mu_r)));
    s.walls.push(Plane::axis(2, 0.0, true));
    let v0 = 0.05;
    s.add_sphere([0.0, 0.0, R], [v0, 0.0, 0.0], R, RHO);
    // Rolling without slip from the start: v + ω × (−R ẑ) = 0, ω_y = v/R.
    s.particles[0].w = [0.0, v0 / R, 0.0];
    let mut dem = Dem::new(&c, s).unwrap();
    let every = (1e-3 / dem.dt).round() as u64;
    let (mut t, mut v) = (Vec::new(), Vec::new());
    while dem.stats.time < 0.05 {
        dem.run(&c, every);
        if dem.stats.time > 0.01 {
            t.push(dem.stats.time);
            v.push(dem.particles.v[0][0]);
        }
    }
    let n = t.len() as f64;
    let (mt, mv) = (t.iter().sum::<f64>() / n, v.iter().sum::<f64>() / n);
    let sxy: f64 = t.iter().zip(&v).map(|(a, b)| (a - mt) * (b - mv)).sum();
    let sxx: f64 = t.iter().map(|a| (a - mt) * (a - mt)).sum();
    -sxy / sxx
}

/// Expected: a = (5/7) μ_r g for μ_r = 0.05 and 0.1, within 1 %.
#[test]
fn rolling_sphere_decelerates_at_five_sevenths_mu_r_g() {
    for mu_r in [0.05, 0.1] {
        let a = deceleration(mu_r);
        let want = 5.0 / 7.0 * mu_r * G;
        eprintln!("mu_r {mu_r}: deceleration {a:.6} m/s², (5/7) mu_r g = {want:.6}");
        assert!(
            (a / want - 1.0).abs() < 0.01,
            "mu_r {mu_r}: deceleration {a} m/s², expected (5/7) mu_r g = {want}"
        );
    }
}

/// Exact: with μ_r = 0 a rolling sphere keeps its speed (no rolling resistance).
#[test]
fn without_rolling_friction_it_keeps_rolling() {
    let a = deceleration(0.0);
    assert!(a.abs() < 1e-3 * 5.0 / 7.0 * 0.05 * G, "deceleration {a}");
}

/// Bad input: a negative μ_r is refused, naming the key.
#[test]
fn negative_rolling_friction_is_refused() {
    let e = law(-0.1).resolve("wall contact law").unwrap_err();
    assert!(e.to_string().contains("rolling"), "{e}");
}
