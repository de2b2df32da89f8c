//! Hertz–Mindlin tangential stiffness against the Mindlin–Deresiewicz no-slip
//! formula k_t = 8 G_e a, a = √(R δ) (Mindlin & Deresiewicz 1953): a sphere resting
//! on a plane under gravity at the static Hertz overlap δ_s = (3 m g/(4 Y_e √R))^{2/3}
//! (Hertz 1882) is nudged sideways. Its contact point then oscillates with
//! ξ'' = −k_t ξ (1/m + R²/I) (translation and rolling both load the spring), so the
//! tangential force oscillates at ω_t = √(7 k_t/(2m)) for a solid sphere. Exact for
//! small amplitudes (no slip); the measured period must match within 1 %.

use octograin::dem::law::{ContactLaw, Damping, Normal, Tangential};
use octograin::dem::{Dem, Params, Plane, Setup};
use octograin::parallel::Comm;
use std::f64::consts::PI;

const R: f64 = 1e-3;
const RHO: f64 = 2500.0;
const Y_E: f64 = 1e8;
const G_E: f64 = 4e7;
const G: f64 = 9.81;

fn law() -> ContactLaw {
    ContactLaw {
        normal: Normal::Hertz { young_eff: Y_E },
        damping: Damping::Restitution(1.0),
        tangential: Tangential::Mindlin {
            shear_modulus_eff: G_E,
            gamma_t: 0.0,
        },
        mu: 1.0,
        rolling: 0.0,
    }
}

/// Expected: the period of the tangential force is 2π/√(7 k_t/(2m)) with the
/// Mindlin stiffness at the static overlap.
#[test]
fn tangential_oscillation_has_the_mindlin_period() {
    let c = Comm::Serial;
    let m = RHO * 4.0 / 3.0 * PI * R.powi(3);
    let delta = (3.0 * m * G / (4.0 * Y_E * R.sqrt())).powf(2.0 / 3.0);
    let kt = 8.0 * G_E * (R * delta).sqrt();
    let period = 2.0 * PI / (7.0 * kt / (2.0 * m)).sqrt();

    let mut s = Setup::new(Params::new(law(), law()));
    s.walls.push(Plane::axis(2, 0.0, true));
    s.add_sphere([0.0, 0.0, R - delta], [1e-4, 0.0, 0.0], R, RHO);
    let mut dem = Dem::new(&c, s).unwrap();
    assert!(
        period / dem.dt > 20.0,
        "resolve the oscillation: {} steps",
        period / dem.dt
    );
    let mut ups = Vec::new();
    let (mut t_prev, mut f_prev) = (0.0, 0.0);
    while ups.len() < 13 {
        dem.run(&c, 1);
        let (t, f) = (dem.stats.time, dem.particles.f[0][0]);
        if f_prev < 0.0 && f >= 0.0 {
            ups.push(t_prev + (t - t_prev) * (-f_prev) / (f - f_prev));
        }
        (t_prev, f_prev) = (t, f);
        assert!(t < 100.0 * period, "no oscillation of the tangential force");
    }
    let measured = (ups[12] - ups[0]) / 12.0;
    eprintln!("Mindlin: k_t = {kt:.4} N/m, period {measured:.6e} s, expected {period:.6e} s");
    assert!(
        (measured / period - 1.0).abs() < 0.01,
        "period {measured:e} s, Mindlin-Deresiewicz {period:e} s"
    );
}

/// Bad input: a non-positive shear modulus is refused, naming the key.
#[test]
fn bad_shear_modulus_is_refused() {
    let mut l = law();
    l.tangential = Tangential::Mindlin {
        shear_modulus_eff: 0.0,
        gamma_t: 0.0,
    };
    let e = l.resolve("pair contact law").unwrap_err();
    assert!(e.to_string().contains("shear_modulus_eff"), "{e}");
}
