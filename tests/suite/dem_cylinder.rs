//! Finite-cylinder walls against exact statics: a sphere at rest against the inside
//! of a cylinder under gravity normal to the axis compresses the linear spring by
//! δ = m g/k_n, so its centre sits at R_c − R + δ from the axis, along g (exact;
//! the dashpot has damped every oscillation to round-off after 40 ms).

use octograin::dem::law::{ContactLaw, Damping, Normal, Tangential};
use octograin::dem::{Dem, Params, Plane, Setup};
use octograin::parallel::Comm;
use std::f64::consts::PI;

const R: f64 = 0.5e-3;
const RC: f64 = 5e-3;
const RHO: f64 = 2500.0;
const KN: f64 = 1e3;
const G: f64 = 9.81;

fn law() -> ContactLaw {
    ContactLaw {
        normal: Normal::Linear { kn: KN },
        damping: Damping::Restitution(0.5),
        tangential: Tangential::Frictionless,
        mu: 0.0,
        rolling: 0.0,
    }
}

/// Expected: the rest position R_c − R + m g/k_n from the axis, along g, for g
/// along x and along the diagonal of x and y.
#[test]
fn sphere_rests_against_the_cylinder_at_the_spring_overlap() {
    let c = Comm::Serial;
    let m = RHO * 4.0 / 3.0 * PI * R.powi(3);
    let delta = m * G / KN;
    for dir in [[1.0, 0.0], [std::f64::consts::FRAC_1_SQRT_2; 2]] {
        let mut p = Params::new(law(), law());
        p.gravity = [G * dir[0], G * dir[1], 0.0];
        let mut s = Setup::new(p);
        s.walls
            .push(Plane::cylinder(0, [0.0; 3], [0.0, 0.0, 1.0], RC, [0.0, 0.01]).unwrap());
        let d0 = RC - R;
        s.add_sphere([d0 * dir[0], d0 * dir[1], 5e-3], [0.0; 3], R, RHO);
        let mut dem = Dem::new(&c, s).unwrap();
        let n = (0.04 / dem.dt) as u64;
        dem.run(&c, n);
        let x = dem.particles.x[0];
        let along = x[0] * dir[0] + x[1] * dir[1];
        let across = -x[0] * dir[1] + x[1] * dir[0];
        let want = RC - R + delta;
        eprintln!("cylinder: rest at {along:.12e} m from the axis, expected {want:.12e} (delta {delta:.3e})");
        assert!(
            (along - want).abs() < 1e-6 * delta,
            "at {along}, expected {want}"
        );
        assert!(across.abs() < 1e-9 * delta, "drifted sideways by {across}");
        assert!((x[2] - 5e-3).abs() < 1e-15, "moved along the axis");
    }
}

/// Exact: past the end of the cylinder's span there is no side wall.
#[test]
fn no_contact_past_the_span() {
    let c = Comm::Serial;
    let mut p = Params::new(law(), law());
    p.gravity = [G, 0.0, 0.0];
    let mut s = Setup::new(p);
    s.walls
        .push(Plane::cylinder(0, [0.0; 3], [0.0, 0.0, 1.0], RC, [0.0, 0.01]).unwrap());
    s.add_sphere([RC - R, 0.0, 0.02], [0.0; 3], R, RHO);
    let mut dem = Dem::new(&c, s).unwrap();
    dem.run(&c, 1000);
    let t = dem.stats.time;
    let want = RC - R + 0.5 * G * t * t;
    assert!(
        (dem.particles.x[0][0] - want).abs() < 1e-12,
        "free fall past the span"
    );
}

/// Bad input: a non-positive radius or an empty span is refused, naming the key.
#[test]
fn bad_cylinders_are_refused() {
    let e = Plane::cylinder(3, [0.0; 3], [0.0, 0.0, 1.0], -1.0, [0.0, 1.0]).unwrap_err();
    assert!(e.to_string().contains("radius"), "{e}");
    let e = Plane::cylinder(3, [0.0; 3], [0.0, 0.0, 1.0], 1.0, [1.0, 0.0]).unwrap_err();
    assert!(e.to_string().contains("span"), "{e}");
}
