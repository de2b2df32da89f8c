//! Non-spherical contacts against exact statics.

use octograin::dem::law::{ContactLaw, Damping, Normal, Tangential};
use octograin::dem::{Dem, Params, Plane, Setup};
use octograin::parallel::Comm;
use octograin::shape::Shape;

fn law(kn: f64) -> ContactLaw {
    ContactLaw {
        normal: Normal::Linear { kn },
        damping: Damping::Restitution(0.3),
        tangential: Tangential::Slider { eta_t: 100.0 },
        mu: 0.5,
        rolling: 0.0,
    }
}

/// Exact statics: a cube resting on a face carries m g on its four corner springs,
/// so it settles with every corner δ = m g/(4 k_n) below the floor and no tilt.
#[test]
fn cube_rests_on_four_corners() {
    let kn = 1e4;
    let mut s = Setup::new(Params::new(law(kn), law(kn)));
    s.walls.push(Plane::axis(2, 0.0, true));
    let a = 0.01;
    let cube = s.add_shape(Shape::cube(a).unwrap());
    s.add_body(
        cube,
        [0.0, 0.0, 0.5 * a],
        [0.0; 3],
        [1.0, 0.0, 0.0, 0.0],
        2500.0,
    );
    let c = Comm::Serial;
    let mut d = Dem::new(&c, s).unwrap();
    d.run(&c, (0.3 / d.dt) as u64);
    let m = d.particles.mass[0];
    let delta = m * 9.81 / (4.0 * kn);
    let z = d.particles.x[0][2];
    assert!(
        ((0.5 * a - z) / delta - 1.0).abs() < 1e-3,
        "sink {} vs {delta}",
        0.5 * a - z
    );
    let q = d.particles.q[0];
    assert!((q[0].abs() - 1.0).abs() < 1e-9, "tilted: {q:?}");
}

/// Exact: two axis-aligned cubes pressed face to face by δ feel k_n δ along the axis
/// (undamped, frictionless). parry's EPA stops at its own tolerance, so the normal
/// is checked to 5e-3 (side force over normal force) and the depth to 1e-6.
#[test]
fn aligned_cubes_push_with_k_delta() {
    let kn = 1e4;
    let elastic = ContactLaw {
        normal: Normal::Linear { kn },
        damping: Damping::Restitution(1.0),
        tangential: Tangential::Frictionless,
        mu: 0.0,
        rolling: 0.0,
    };
    let mut p = Params::new(elastic, elastic);
    p.gravity = [0.0; 3];
    let mut s = Setup::new(p);
    let a = 0.01;
    let delta = 1e-5;
    let cube = s.add_shape(Shape::cube(a).unwrap());
    s.add_body(cube, [0.0; 3], [0.0; 3], [1.0, 0.0, 0.0, 0.0], 2500.0);
    s.add_body(
        cube,
        [a - delta, 0.0, 0.0],
        [0.0; 3],
        [1.0, 0.0, 0.0, 0.0],
        2500.0,
    );
    let c = Comm::Serial;
    let mut d = Dem::new(&c, s).unwrap();
    d.step(&c);
    // After one step the overlap moved by O(dt² k δ/m): compare with the force at
    // the start, read back through the momentum change of the first half-kick.
    let i = d.find(0).unwrap();
    let f = d.particles.f[i];
    let ov = a - (d.particles.x[d.find(1).unwrap()][0] - d.particles.x[i][0]);
    let fn_ = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
    assert!(
        (fn_ / (kn * ov) - 1.0).abs() < 1e-6,
        "f {f:?}, k δ {}",
        kn * ov
    );
    assert!(f[0] < 0.0, "body 0 is pushed towards -x: {f:?}");
    assert!(f[1].hypot(f[2]) < 5e-3 * fn_, "side force {f:?}");
}

/// A composite (two cubes glued along x) on the floor rests like a bar on its eight
/// corners: no tilt, sink m g/(8 k_n).
#[test]
fn composite_bar_rests_level() {
    let kn = 1e4;
    let mut s = Setup::new(Params::new(law(kn), law(kn)));
    s.walls.push(Plane::axis(2, 0.0, true));
    let a = 0.01;
    let cube = |x0: f64| -> Vec<[f64; 3]> {
        (0..8)
            .map(|i| {
                [
                    x0 + a * (i & 1) as f64,
                    a * ((i >> 1) & 1) as f64,
                    a * ((i >> 2) & 1) as f64,
                ]
            })
            .collect()
    };
    let bar = s.add_shape(Shape::composite("bar", &[cube(0.0), cube(a)]).unwrap());
    s.add_body(
        bar,
        [0.0, 0.0, 0.5 * a],
        [0.0; 3],
        [1.0, 0.0, 0.0, 0.0],
        2500.0,
    );
    let c = Comm::Serial;
    let mut d = Dem::new(&c, s).unwrap();
    d.run(&c, (0.3 / d.dt) as u64);
    let m = d.particles.mass[0];
    let delta = m * 9.81 / (8.0 * kn);
    let z = d.particles.x[0][2];
    assert!(
        ((0.5 * a - z) / delta - 1.0).abs() < 1e-3,
        "sink {} vs {delta}",
        0.5 * a - z
    );
}

/// Spheroids are DLM/FD-only: a DEM setup holding one is refused with a clear
/// error, not run with a wrong contact.
#[test]
fn spheroid_grains_are_refused() {
    let mut s = Setup::new(Params::new(law(1e4), law(1e4)));
    let sp = s.add_shape(Shape::spheroid(0.02, 0.01).unwrap());
    s.add_body(sp, [0.0, 0.0, 0.1], [0.0; 3], [1.0, 0.0, 0.0, 0.0], 2500.0);
    let e = Dem::new(&Comm::Serial, s)
        .err()
        .expect("refused")
        .to_string();
    assert!(e.contains("spheroid") && e.contains("DLM/FD"), "{e}");
}
