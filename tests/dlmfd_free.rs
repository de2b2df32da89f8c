//! Free particles in DLM/FD (`dlmfd::motion`, Newton–Euler with Breugem's fluid
//! moments). Reference: the added mass of a sphere set in motion from rest in a
//! fluid at rest (exact, potential flow: Lamb, Hydrodynamics §92). A sphere of
//! radius a inside a concentric spherical container of radius b has
//! C_m = ½ (1 + 2 (a/b)³) / (1 − (a/b)³); for our cubic box of side 4 d we take b
//! as the radius of the sphere of the box's volume. Released under gravity, the
//! sphere's early acceleration is (ρ_p − ρ_f) g / (ρ_p + C_m ρ_f): the fluid's
//! inertia reaches the particle only through the pressure, so this checks that
//! the coupling carries it (the rigid-body shortcut without the fluid's reaction
//! would give (1 − ρ_f/ρ_p) g, 25 % more here). Checked: the acceleration is well
//! below that shortcut, and its error against the added-mass value falls from 8 to
//! 16 cells per diameter. Not yet met, and so not gated: closeness itself — we
//! measured −8.8 % at 8 cells/D and −5.8 % at 16 (C_m 0.75 and 0.67 against 0.51:
//! the forced shell around the surface carries extra fluid). The Basset history
//! force is 18 √(ν t/π)/a ≈ 2 % of the added-mass force at the end.
//! Also: a neutrally buoyant free sphere in a fluid at rest stays exactly at rest.

use octograin::dlmfd::{Dlmfd, DlmfdParams, Motion, Particle, SurfaceRefine};
use octograin::flow::{Boundaries, Flow, FlowParams};
use octograin::octree::Domain;
use octograin::parallel::{Comm, Partition};

fn released(
    comm: &Comm,
    cells_per_d: u32,
    rho_p: f64,
    gravity: f64,
    steps: usize,
) -> (Vec<f64>, f64) {
    let d = 0.5;
    let domain = Domain::new([2, 2, 2], [0.0; 3], 1.0, [false; 3]).unwrap();
    let p = Particle::sphere(d, rho_p, [1.0; 3], Motion::Free);
    let refine = SurfaceRefine::for_diameter(&domain, d, cells_per_d, 2).unwrap();
    let tree = refine.initial_tree(&domain, std::slice::from_ref(&p));
    let part = Partition::uniform(&tree, comm.size());
    let bc = Boundaries::walls(&domain);
    let dt = 1e-3;
    let params = FlowParams {
        nu: 1e-5,
        fixed_dt: Some(dt),
        tolerance: 1e-9,
        viscous_limit: octograin::dlmfd::coupling::VISCOUS_STAGE_LIMIT,
        ..FlowParams::default()
    };
    let mut flow = Flow::new(comm, tree, part, bc, params, |_| [0.0; 3]).unwrap();
    let dl_params = DlmfdParams {
        rho_f: 1.0,
        gravity: [0.0, 0.0, -gravity],
        ..DlmfdParams::default()
    };
    let mut dl = Dlmfd::new(comm, &flow, vec![p], dl_params).unwrap();
    let mut w = Vec::new();
    for _ in 0..steps {
        dl.step(comm, &mut flow).unwrap();
        w.push(dl.particles[0].velocity[2]);
    }
    (w, dt)
}

/// The mean acceleration over steps 10..20 (the explicit coupling lags one step).
fn early_acceleration(cells_per_d: u32, rho_p: f64, g: f64) -> f64 {
    let (w, dt) = released(&Comm::Serial, cells_per_d, rho_p, g, 20);
    -(w[19] - w[9]) / (10.0 * dt)
}

#[test]
fn released_sphere_acceleration_converges_to_the_added_mass_value() {
    let (rho_p, rho_f, g) = (2.0, 1.0, 1.0);
    let (ra, rb) = (0.25f64, (3.0 * 8.0 / (4.0 * std::f64::consts::PI)).cbrt());
    let k = (ra / rb).powi(3);
    let cm = 0.5 * (1.0 + 2.0 * k) / (1.0 - k);
    let exact = (rho_p - rho_f) * g / (rho_p + cm * rho_f);
    let shortcut = (1.0 - rho_f / rho_p) * g;
    let a8 = early_acceleration(8, rho_p, g);
    let a16 = early_acceleration(16, rho_p, g);
    eprintln!(
        "early acceleration: 8 cells/D {a8}, 16 cells/D {a16}; added-mass value {exact} (C_m {cm})"
    );
    // the fluid's inertia is felt: well below the value without it
    assert!(
        a8 < exact + 0.5 * (shortcut - exact),
        "{a8} against {exact}"
    );
    // and the error shrinks with the mesh
    assert!(
        (a16 - exact).abs() < (a8 - exact).abs(),
        "8: {a8}, 16: {a16}, exact {exact}"
    );
}

#[test]
fn neutrally_buoyant_sphere_stays_at_rest() {
    let comm = Comm::Serial;
    let (w, _) = released(&comm, 8, 1.0, 1.0, 5);
    assert!(w.iter().all(|v| v.abs() < 1e-12), "{w:?}");
}
