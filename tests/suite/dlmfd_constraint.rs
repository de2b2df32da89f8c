//! DLM/FD rigidity constraint (seed eq. 4, Glowinski et al. 1999): after a coupled
//! step the velocity interpolated at every boundary point equals U + ω × r to the
//! Uzawa tolerance and every interior cell is exactly rigid (reference: the
//! constraint itself, exact); the spreading is the exact transpose of the
//! interpolation; with `rigid_faces` every MAC face inside the particle ends the
//! step at its rigid velocity but for the projection's pressure increment, exactly;
//! bad particles are refused before the run.

use octograin::dlmfd::stencil::Constraint;
use octograin::dlmfd::{Dlmfd, DlmfdError, DlmfdParams, Motion, Particle};
use octograin::flow::{Boundaries, Flow, FlowParams, Wall};
use octograin::octree::Domain;
use octograin::parallel::{Comm, Partition};

fn small_flow(comm: &Comm, p: &Particle) -> Flow {
    let domain = Domain::new([1, 1, 1], [0.0; 3], 1.0, [false; 3]).unwrap();
    let refine =
        octograin::dlmfd::SurfaceRefine::for_diameter(&domain, 2.0 * p.radius, 8, 2).unwrap();
    let tree = refine.initial_tree(&domain, std::slice::from_ref(p));
    let part = Partition::uniform(&tree, comm.size());
    let mut bc = Boundaries::walls(&domain);
    bc.sides = [
        Wall::Inlet {
            velocity: [1.0, 0.0, 0.0],
        },
        Wall::Outflow,
        Wall::FreeSlip,
        Wall::FreeSlip,
        Wall::FreeSlip,
        Wall::FreeSlip,
    ];
    let params = FlowParams {
        nu: 0.05,
        tolerance: 1e-8,
        viscous_limit: octograin::dlmfd::coupling::VISCOUS_STAGE_LIMIT,
        ..FlowParams::default()
    };
    Flow::new(comm, tree, part, bc, params, |_| [1.0, 0.0, 0.0]).unwrap()
}

/// An imposed sphere that translates and turns: U and ω along every axis.
fn moving_sphere() -> Particle {
    let mut p = Particle::sphere(0.25, 2.0, [0.5, 0.5, 0.5], Motion::Imposed);
    p.velocity = [0.2, -0.1, 0.05];
    p.omega = [0.0, 1.5, -2.0];
    p
}

#[test]
fn moving_particle_is_rigid_after_the_step() {
    let comm = Comm::Serial;
    let p = moving_sphere();
    let mut flow = small_flow(&comm, &p);
    // the post-projection stage makes the end-of-step velocity exactly rigid (the
    // forcing stage alone leaves the projection's Δt C∇(pⁿ⁺¹ − pⁿ) on it)
    let params = DlmfdParams {
        post: true,
        ..DlmfdParams::default()
    };
    let tol = params.uzawa.tolerance;
    let mut dl = Dlmfd::new(&comm, &flow, vec![p.clone()], params).unwrap();
    let mut at = p.clone();
    for _ in 0..3 {
        // the step holds the body where it is at its start, then moves it U Δt
        at = dl.particles[0].clone();
        let st = dl.step(&comm, &mut flow).unwrap();
        assert!(st.uzawa.converged && st.uzawa.iterations > 0);
    }
    let moved = dl.particles[0].centre;
    for a in 0..3 {
        assert!((moved[a] - p.centre[a] - p.velocity[a] * flow.t).abs() < 1e-14);
    }
    let p = at;
    let b: &Constraint = dl.constraint();
    let ug: Vec<Vec<f64>> = (0..3)
        .map(|c| b.owned.iter().map(|o| flow.u[c][o.unwrap()]).collect())
        .collect();
    let mut bu = vec![0.0; b.n_points()];
    let scale = 2.0; // the largest velocity in the run is below 2 U
    for c in 0..3 {
        b.apply(&ug[c], &mut bu);
        for (k, s) in b.points.iter().enumerate() {
            let w = p.rigid_velocity(s.x)[c];
            assert!(
                (bu[k] - w).abs() < 100.0 * tol * scale,
                "point {k}: {} vs {w}",
                bu[k]
            );
        }
    }
    assert!(!b.interior.is_empty());
    for &(l, _) in &b.interior {
        let w = p.rigid_velocity(flow.mesh.centre(l));
        for c in 0..3 {
            assert_eq!(flow.u[c][l], w[c]);
        }
    }
    // a force record every step
    assert_eq!(dl.series.len(), 3);
}

/// After three coupled steps with the post-projection stage, the interpolated
/// velocity at every boundary point of `p` is its rigid velocity to the Uzawa
/// tolerance and every interior cell is exactly rigid.
fn rigid_after_three_steps(p: Particle) {
    let comm = Comm::Serial;
    let mut flow = small_flow(&comm, &p);
    let params = DlmfdParams {
        post: true,
        ..DlmfdParams::default()
    };
    let tol = params.uzawa.tolerance;
    let mut dl = Dlmfd::new(&comm, &flow, vec![p.clone()], params).unwrap();
    let mut p = p;
    for _ in 0..3 {
        // the step holds the body where it is at its start, then moves it along
        // its path: the constraint is that of the last step's start
        p = dl.particles[0].clone();
        let st = dl.step(&comm, &mut flow).unwrap();
        assert!(st.uzawa.converged && st.uzawa.iterations > 0);
    }
    let b: &Constraint = dl.constraint();
    let mut bu = vec![0.0; b.n_points()];
    for c in 0..3 {
        let ug: Vec<f64> = b.owned.iter().map(|o| flow.u[c][o.unwrap()]).collect();
        b.apply(&ug, &mut bu);
        for (k, s) in b.points.iter().enumerate() {
            let w = p.rigid_velocity(s.x)[c];
            assert!(
                (bu[k] - w).abs() < 200.0 * tol,
                "point {k}: {} vs {w}",
                bu[k]
            );
        }
    }
    assert!(!b.interior.is_empty());
    for &(l, _) in &b.interior {
        let w = p.rigid_velocity(flow.mesh.centre(l));
        for c in 0..3 {
            assert_eq!(flow.u[c][l], w[c]);
        }
    }
}

#[test]
fn moving_spheroid_and_cube_are_rigid_after_the_step() {
    // reference: the constraint itself, exact (as above), on the analytic spheroid
    // (a = 0.25, b = 0.125, turned) and on a turned cube through parry
    let (s, c) = (0.3f64).sin_cos();
    let mut p = Particle::sphere(0.25, 2.0, [0.5, 0.5, 0.5], Motion::Imposed);
    p.shape = octograin::shape::Shape::spheroid(0.25, 0.125).unwrap();
    p.orientation = [c, 0.0, s * 0.6, s * 0.8];
    p.velocity = [0.2, -0.1, 0.05];
    p.omega = [0.0, 1.5, -2.0];
    rigid_after_three_steps(p.clone());
    p.shape = octograin::shape::Shape::cube(0.25).unwrap();
    rigid_after_three_steps(p);
}

/// The largest |u_k − W_a(x_k) + Δt ∂(pⁿ⁺¹ − pⁿ)/∂n| over the MAC faces whose centre
/// is inside `p`, after three steps with `rigid_faces` as given, and their number.
fn face_rigidity_defect(rigid_faces: bool) -> (f64, usize) {
    let comm = Comm::Serial;
    let p = moving_sphere();
    let mut flow = small_flow(&comm, &p);
    let params = DlmfdParams {
        rigid_faces,
        ..DlmfdParams::default()
    };
    let mut dl = Dlmfd::new(&comm, &flow, vec![p.clone()], params).unwrap();
    let (mut at, mut p_old, mut t_old) = (p.clone(), flow.p.clone(), flow.t);
    for _ in 0..3 {
        at = dl.particles[0].clone();
        p_old = flow.p.clone();
        t_old = flow.t;
        dl.step(&comm, &mut flow).unwrap();
    }
    let dt = flow.t - t_old;
    let m = &flow.mesh;
    let dp: Vec<f64> = flow.p.iter().zip(&p_old).map(|(a, b)| a - b).collect();
    let gdp = m.face_gradient(&dp);
    let (mut worst, mut inside) = (0.0f64, 0);
    for (k, f) in m.faces.iter().enumerate() {
        let (lo, hi, a) = (f.lo as usize, f.hi as usize, m.axis(k));
        let x = if m.h(hi) < m.h(lo) {
            m.side_centre(hi, 2 * a)
        } else {
            m.side_centre(lo, 2 * a + 1)
        };
        if at.signed_distance(x) < 0.0 {
            inside += 1;
            let w = at.rigid_velocity(x)[a];
            worst = worst.max((flow.uf[k] - w + dt * gdp[k]).abs());
        }
    }
    (worst, inside)
}

#[test]
fn rigid_faces_hold_the_mac_faces_inside_the_particle() {
    // reference: the rigid motion W = U + ω × r itself (seed eq. 4), exact: with
    // `rigid_faces` the step leaves each face inside at W but for the projection's
    // −Δt ∂(pⁿ⁺¹ − pⁿ)/∂n, to round-off; without it the faces miss W by far more
    let (held, n) = face_rigidity_defect(true);
    assert!(n > 100, "{n} faces inside");
    assert!(held < 1e-12, "rigid_faces: largest defect {held:e}");
    let (free, _) = face_rigidity_defect(false);
    assert!(free > 1e-3, "without rigid_faces: largest defect {free:e}");
}

#[test]
fn spreading_is_the_transpose_of_interpolation() {
    // reference: exact, <Bv, μ> = <v, Bᵀμ>
    let comm = Comm::Serial;
    let p = Particle::sphere(0.25, 1.0, [0.45, 0.52, 0.5], Motion::Fixed);
    let flow = small_flow(&comm, &p);
    let b = Constraint::build(&comm, &flow, &[p], 1.0, false, 0.0, 0).unwrap();
    let v: Vec<f64> = (0..b.cells.len())
        .map(|j| ((j * 7919) % 13) as f64 - 6.0)
        .collect();
    let mu: Vec<f64> = (0..b.n_points())
        .map(|k| ((k * 104729) % 11) as f64 - 5.0)
        .collect();
    let mut bv = vec![0.0; b.n_points()];
    b.apply(&v, &mut bv);
    let mut btmu = vec![0.0; b.cells.len()];
    b.spread(&mu, &mut btmu);
    let l: f64 = bv.iter().zip(&mu).map(|(a, m)| a * m).sum();
    let r: f64 = v.iter().zip(&btmu).map(|(a, m)| a * m).sum();
    assert!((l - r).abs() < 1e-12 * l.abs().max(1.0), "{l} vs {r}");
    // each row interpolates constants exactly (weights sum to 1)
    for k in 0..b.n_points() {
        let s: f64 = (b.off[k]..b.off[k + 1]).map(|e| b.w[e]).sum();
        assert!((s - 1.0).abs() < 1e-14);
    }
}

#[test]
fn bad_particles_are_refused_before_the_run() {
    let comm = Comm::Serial;
    let ok = Particle::sphere(0.25, 1.0, [0.5, 0.5, 0.5], Motion::Fixed);
    let flow = small_flow(&comm, &ok);
    let params = DlmfdParams::default;
    // partly outside the bounded side x = 1
    let out = Particle::sphere(0.25, 1.0, [0.9, 0.5, 0.5], Motion::Fixed);
    let e = Dlmfd::new(&comm, &flow, vec![out], params()).err().unwrap();
    assert!(matches!(e, DlmfdError::Outside { axis: 0, .. }), "{e}");
    assert!(e.to_string().contains("outside the domain"));
    // overlapping at start
    let a = Particle::sphere(0.25, 1.0, [0.4, 0.5, 0.5], Motion::Fixed);
    let b = Particle::sphere(0.25, 1.0, [0.6, 0.5, 0.5], Motion::Fixed);
    let e = Dlmfd::new(&comm, &flow, vec![a, b], params())
        .err()
        .unwrap();
    assert!(matches!(e, DlmfdError::Overlap { a: 0, b: 1, .. }), "{e}");
    // non-positive density
    let light = Particle::sphere(0.25, -1.0, [0.5, 0.5, 0.5], Motion::Free);
    let e = Dlmfd::new(&comm, &flow, vec![light], params())
        .err()
        .unwrap();
    assert!(e.to_string().contains("density -1"), "{e}");
    // alpha out of range
    let mut bad = params();
    bad.alpha = 0.0;
    let e = Dlmfd::new(&comm, &flow, vec![ok], bad).err().unwrap();
    assert!(e.to_string().contains("alpha"), "{e}");
}
