//! Bad DEM input is refused before the first step with an error naming the
//! parameter, its value and the allowed range (never a panic).

use octograin::dem::law::{ContactLaw, Damping, Normal, Tangential};
use octograin::dem::{Dem, DemError, Params, Plane, Setup};
use octograin::parallel::Comm;

fn law(kn: f64) -> ContactLaw {
    ContactLaw {
        normal: Normal::Linear { kn },
        damping: Damping::Restitution(0.5),
        tangential: Tangential::Slider { eta_t: 100.0 },
        mu: 0.3,
        rolling: 0.0,
    }
}

fn two_spheres(gap: f64, params: Params) -> Setup {
    let mut s = Setup::new(params);
    s.add_sphere([0.0; 3], [0.0; 3], 1e-3, 2500.0);
    s.add_sphere([2e-3 + gap, 0.0, 0.0], [0.0; 3], 1e-3, 2500.0);
    s
}

#[test]
fn overlap_beyond_the_stated_fraction_is_refused() {
    // 10 % of the radius against the default 5 %.
    let err = Dem::new(
        &Comm::Serial,
        two_spheres(-1e-4, Params::new(law(100.0), law(100.0))),
    )
    .err()
    .expect("refused");
    match err {
        DemError::Overlap {
            fraction, allowed, ..
        } => {
            assert!((fraction - 0.1).abs() < 1e-9 && allowed == 0.05);
        }
        other => panic!("wrong error: {other}"),
    }
    // 1 % is accepted.
    assert!(Dem::new(
        &Comm::Serial,
        two_spheres(-1e-5, Params::new(law(100.0), law(100.0)))
    )
    .is_ok());
}

#[test]
fn overlap_with_a_wall_is_refused() {
    let mut s = Setup::new(Params::new(law(100.0), law(100.0)));
    s.walls.push(Plane::axis(2, 0.0, true));
    s.add_sphere([0.0, 0.0, 0.5e-3], [0.0; 3], 1e-3, 2500.0);
    let err = Dem::new(&Comm::Serial, s).err().expect("refused");
    assert!(matches!(err, DemError::WallOverlap { .. }), "{err}");
}

#[test]
fn non_positive_stiffness_is_refused() {
    for kn in [0.0, -5.0, f64::NAN] {
        let err = Dem::new(
            &Comm::Serial,
            two_spheres(1e-4, Params::new(law(kn), law(100.0))),
        )
        .err()
        .expect("refused");
        let text = err.to_string();
        assert!(text.contains("kn") && text.contains("kn > 0"), "{text}");
    }
}

#[test]
fn unstable_time_step_is_refused() {
    let mut p = Params::new(law(100.0), law(100.0));
    // m = 1.05e-5 kg, t_c(pair) ≈ π √(m/2/k) ≈ 7.3e-4 s: dt = 1e-3 resolves nothing.
    p.dt = Some(1e-3);
    let err = Dem::new(&Comm::Serial, two_spheres(1e-4, p))
        .err()
        .expect("refused");
    match &err {
        DemError::UnstableDt { dt, max, .. } => assert!(dt > max),
        other => panic!("wrong error: {other}"),
    }
    assert!(err.to_string().contains("t_c"));
}

#[test]
fn bad_restitution_and_friction_are_refused() {
    let mut l = law(100.0);
    l.damping = Damping::Restitution(0.0);
    assert!(Dem::new(&Comm::Serial, two_spheres(1e-4, Params::new(l, law(100.0)))).is_err());
    let mut l = law(100.0);
    l.mu = -1.0;
    assert!(Dem::new(&Comm::Serial, two_spheres(1e-4, Params::new(law(100.0), l))).is_err());
}
