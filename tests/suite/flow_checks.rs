//! The flow refuses what cannot work before it runs, and its projection leaves
//! the face velocities divergence-free to the solver tolerance (exact: the
//! projected divergence is dt × the multigrid residual, by construction of the face
//! gradient from the multigrid stencil).

use octograin::flow::{Boundaries, BoundaryError, Flow, FlowError, FlowParams, NoHooks, Wall};
use octograin::octree::{Domain, Key, Tree};
use octograin::parallel::{Comm, Partition};

fn box_domain(periodic: [bool; 3]) -> Domain {
    Domain::new([1, 1, 1], [0.0; 3], 1.0, periodic).unwrap()
}

#[test]
fn bad_boundary_combinations_are_refused_with_the_reason() {
    let c = Comm::Serial;
    let d = box_domain([true, false, false]);
    let tree = Tree::uniform(d.clone(), 2);
    let mut bc = Boundaries::walls(&d);
    // an inlet with no outflow: mass cannot be conserved
    bc.sides[2] = Wall::Inlet {
        velocity: [0.0, 1.0, 0.0],
    };
    let e = Flow::new(
        &c,
        tree.clone(),
        Partition::uniform(&tree, 1),
        bc,
        FlowParams::default(),
        |_| [0.0; 3],
    )
    .err()
    .unwrap();
    assert!(
        matches!(e, FlowError::Boundary(BoundaryError::NoOutflow { .. })),
        "{e}"
    );
    assert!(e.to_string().contains("outflow"), "{e}");
    // a wall on a periodic axis
    let mut bc = Boundaries::walls(&d);
    bc.sides[0] = Wall::FreeSlip;
    let e = Flow::new(
        &c,
        tree.clone(),
        Partition::uniform(&tree, 1),
        bc,
        FlowParams::default(),
        |_| [0.0; 3],
    )
    .err()
    .unwrap();
    assert!(
        e.to_string().contains("x-") && e.to_string().contains("periodic"),
        "{e}"
    );
    // an inlet blowing outwards
    let mut bc = Boundaries::walls(&d);
    bc.sides[3] = Wall::Inlet {
        velocity: [0.0, 1.0, 0.0],
    };
    bc.sides[2] = Wall::Outflow;
    let e = Flow::new(
        &c,
        tree.clone(),
        Partition::uniform(&tree, 1),
        bc,
        FlowParams::default(),
        |_| [0.0; 3],
    )
    .err()
    .unwrap();
    assert!(
        e.to_string().contains("y+") && e.to_string().contains("out of the domain"),
        "{e}"
    );
}

#[test]
fn an_unstable_fixed_time_step_is_refused_before_the_run() {
    let c = Comm::Serial;
    let d = box_domain([true; 3]);
    let tree = Tree::uniform(d.clone(), 3);
    // |u| = 1 on cells of 1/8: the CFL limit at cfl = 0.8 is dt = 0.1
    let params = FlowParams {
        fixed_dt: Some(0.5),
        ..FlowParams::default()
    };
    let flow = Flow::new(
        &c,
        tree.clone(),
        Partition::uniform(&tree, 1),
        Boundaries::walls(&d),
        params,
        |_| [1.0, 0.0, 0.0],
    )
    .unwrap();
    let e = flow.check_fixed_dt(&c).unwrap_err().to_string();
    assert!(e.contains("unstable") && e.contains("0.5"), "{e}");
}

#[test]
fn projection_leaves_the_faces_divergence_free_on_an_adapted_mesh() {
    let c = Comm::Serial;
    let d = box_domain([false; 3]);
    let mut tree = Tree::uniform(d.clone(), 3);
    tree.refine_where(5, |k: Key| {
        let x = d.cell_centre(k);
        ((x[0] - 0.5).powi(2) + (x[1] - 0.4).powi(2) + (x[2] - 0.5).powi(2)).sqrt() < 0.25
    });
    let tol = 1e-9;
    let params = FlowParams {
        nu: 0.01,
        tolerance: tol,
        body_force: [0.0, 0.0, -1.0],
        ..FlowParams::default()
    };
    let mut bc = Boundaries::walls(&d);
    bc.sides[5] = Wall::NoSlip {
        velocity: [1.0, 0.0, 0.0],
    };
    let swirl = |x: [f64; 3]| [(3.0 * x[1]).sin(), (2.0 * x[2]).cos() * x[0], x[0] * x[1]];
    let mut flow = Flow::new(
        &c,
        tree.clone(),
        Partition::uniform(&tree, 1),
        bc,
        params,
        swirl,
    )
    .unwrap();
    for _ in 0..5 {
        let st = flow.advance(&c, &mut NoHooks).unwrap();
        assert!(
            st.divergence_after <= tol * st.divergence_before * 1.0001 + 1e-300,
            "‖div‖ {} after, {} before",
            st.divergence_after,
            st.divergence_before
        );
    }
}

/// Periodic Taylor–Green vortices (plus a drift) on a uniform level-3 tree of
/// the unit box: a field the wavelet criterion refines.
fn vortices(c: &Comm) -> Flow {
    let d = box_domain([true; 3]);
    let tree = Tree::uniform(d.clone(), 3);
    let k = 2.0 * std::f64::consts::PI;
    let tg = move |x: [f64; 3]| {
        [
            (k * x[0]).sin() * (k * x[1]).cos() + 0.3,
            -(k * x[0]).cos() * (k * x[1]).sin(),
            0.1 * (k * x[2]).sin(),
        ]
    };
    let params = FlowParams {
        nu: 0.01,
        tolerance: 1e-8,
        ..FlowParams::default()
    };
    let part = Partition::uniform(&tree, 1);
    Flow::new(c, tree, part, Boundaries::walls(&d), params, tg).unwrap()
}

/// Expected: the conservative remap keeps ∫u dV through refinement and coarsening
/// to round-off (restriction averages, prolongation offsets integrate to zero).
#[test]
fn adaptation_conserves_momentum_and_follows_the_vortices() {
    use octograin::flow::AdaptParams;
    let c = Comm::Serial;
    let mut flow = vortices(&c);
    let momentum = |f: &Flow| -> [f64; 3] {
        let m = &f.mesh;
        std::array::from_fn(|a| (0..f.n_own()).map(|i| m.volume(i) * f.u[a][i]).sum::<f64>())
    };
    let before = momentum(&flow);
    let ap = AdaptParams {
        tolerance: 0.02,
        min_level: 2,
        max_level: 5,
        wavelet_max_level: 5,
    };
    let st = flow
        .adapt(&c, &ap, |_| None)
        .unwrap()
        .expect("the vortices need finer cells");
    assert!(st.cells_after > st.cells_before && st.refined > 0);
    flow.tree.validate().unwrap();
    let after = momentum(&flow);
    for a in 0..3 {
        assert!(
            (after[a] - before[a]).abs() <= 1e-13,
            "momentum {a}: {} -> {}",
            before[a],
            after[a]
        );
    }
    // and the flow still steps, divergence-free
    let s = flow.advance(&c, &mut NoHooks).unwrap();
    assert!(s.divergence_after <= 1e-8 * s.divergence_before * 1.0001);
}

/// Expected (the criterion's definition): with the wavelet criterion capped one
/// level below `max_level`, the vortices refine to the cap and no further, and
/// only a geometric target takes cells past it, exactly where it asks.
#[test]
fn the_wavelet_cap_stops_the_wake_below_the_targets_level() {
    use octograin::flow::AdaptParams;
    let c = Comm::Serial;
    let mut flow = vortices(&c);
    let d = flow.tree.domain().clone();
    let ap = AdaptParams {
        tolerance: 0.002,
        min_level: 2,
        max_level: 5,
        wavelet_max_level: 4,
    };
    // the target: level 5 in the corner cell of level 2 at the origin
    let corner = |key: Key| {
        let x = d.cell_centre(key);
        (x.iter().all(|&v| v < d.root_size() / 4.0)).then_some(5)
    };
    for _ in 0..3 {
        flow.adapt(&c, &ap, corner).unwrap();
    }
    flow.tree.validate().unwrap();
    let levels: Vec<(u8, bool)> = (0..flow.tree.len())
        .map(|i| {
            let key = flow.tree.key(i);
            (key.level(), corner(key).is_some())
        })
        .collect();
    assert!(
        levels.iter().any(|&(l, inside)| l == 4 && !inside),
        "the cap is reached"
    );
    assert!(
        levels.iter().all(|&(l, inside)| l <= 4 || inside),
        "only the target passes it"
    );
    assert!(levels
        .iter()
        .filter(|&&(_, inside)| inside)
        .all(|&(l, _)| l == 5));
}

/// Expected (exact mass balance): with an inlet and an outflow, the projected face
/// velocities carry out through the outflow exactly what comes in, to the solver
/// tolerance, and the flow stays divergence-free.
#[test]
fn inlet_and_outflow_balance_the_mass() {
    let c = Comm::Serial;
    let d = Domain::new([2, 1, 1], [0.0; 3], 0.5, [false, false, true]).unwrap();
    let tree = Tree::uniform(d.clone(), 3);
    let mut bc = Boundaries::walls(&d);
    bc.sides[0] = Wall::Inlet {
        velocity: [1.0, 0.0, 0.0],
    };
    bc.sides[1] = Wall::Outflow;
    let params = FlowParams {
        nu: 0.01,
        tolerance: 1e-10,
        ..FlowParams::default()
    };
    let mut flow = Flow::new(
        &c,
        tree.clone(),
        Partition::uniform(&tree, 1),
        bc,
        params,
        |_| [0.0; 3],
    )
    .unwrap();
    for _ in 0..10 {
        let st = flow.advance(&c, &mut NoHooks).unwrap();
        assert!(
            st.divergence_after <= 1e-10 * st.divergence_before * 1.0001 + 1e-12,
            "{} -> {}",
            st.divergence_before,
            st.divergence_after
        );
    }
    let m = &flow.mesh;
    let (mut inflow, mut outflow) = (0.0, 0.0);
    for (b, f) in m.bfaces.iter().enumerate() {
        match f.face {
            0 => inflow += flow.ubf[b] * f.area,
            1 => outflow += flow.ubf[b] * f.area,
            _ => assert!(flow.ubf[b].abs() < 1e-14, "no flow through the walls"),
        }
    }
    assert!(
        (inflow - 0.25).abs() < 1e-12,
        "inlet flux {inflow} (area 0.5 × 0.5, U = 1)"
    );
    assert!(
        (outflow - inflow).abs() < 1e-8 * inflow,
        "outflow {outflow} vs inflow {inflow}"
    );
    // the core of the channel accelerates towards the inlet speed
    let n = flow.n_own();
    let mean: f64 = (0..n).map(|i| flow.u[0][i]).sum::<f64>() / n as f64;
    assert!(mean > 0.5 && mean < 1.5, "mean streamwise velocity {mean}");
}

/// Expected (exact: developed plane Poiseuille flow u = 4U y(1 − y) with a
/// uniform pressure gradient solves the equations, and the second-order
/// operators are exact for it): a parabolic inlet feeding a channel between two
/// walls, 16 cells across, started from the developed profile, keeps it to 1e-3
/// of the peak (the channel criterion of the Navier–Stokes issue) in the core of
/// the channel, x in [0.25, 0.75]; the inlet flux is the profile's. Known limit:
/// the projection's pressure conditions (∂p/∂n = 0 at the inlet, p = 0 at the
/// outflow) leave boundary layers of a few cells at both ends (measured: 2e-3 of
/// U in the inlet cell, 4e-3 in the outflow cell), not gated here.
#[test]
fn a_parabolic_inlet_feeds_developed_poiseuille_flow() {
    let c = Comm::Serial;
    let d = Domain::new([2, 1, 1], [0.0; 3], 0.5, [false, false, true]).unwrap();
    let tree = Tree::uniform(d.clone(), 4);
    let u_peak = 1.0;
    let mut bc = Boundaries::walls(&d);
    bc.sides[0] = Wall::ParabolicInlet {
        velocity: [u_peak, 0.0, 0.0],
    };
    bc.sides[1] = Wall::Outflow;
    bc.check(&d).unwrap();
    let params = FlowParams {
        nu: 0.05,
        tolerance: 1e-11,
        ..FlowParams::default()
    };
    let profile = |x: [f64; 3]| [4.0 * u_peak * (x[1] / 0.5) * (1.0 - x[1] / 0.5), 0.0, 0.0];
    let mut flow = Flow::new(
        &c,
        tree.clone(),
        Partition::uniform(&tree, 1),
        bc,
        params,
        profile,
    )
    .unwrap();
    for _ in 0..40 {
        flow.advance(&c, &mut NoHooks).unwrap();
    }
    let n = flow.n_own();
    let err = (0..n)
        .filter(|&i| (0.25..=0.75).contains(&flow.mesh.centre(i)[0]))
        .map(|i| {
            let e = profile(flow.mesh.centre(i));
            (0..3)
                .map(|k| (flow.u[k][i] - e[k]).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    assert!(
        err < 1e-3 * u_peak,
        "max deviation from the developed profile {err:e}"
    );
    let inflow: f64 = flow
        .mesh
        .bfaces
        .iter()
        .enumerate()
        .filter(|(_, f)| f.face == 0)
        .map(|(b, f)| flow.ubf[b] * f.area)
        .sum();
    // the midpoint rule of 4s(1 − s) over 16 cells: (2/3)(1 + 1/(2·16²))·U·area
    let exact = 2.0 / 3.0 * (1.0 + 1.0 / (2.0 * 16.0 * 16.0)) * u_peak * 0.25;
    assert!(
        (inflow - exact).abs() < 1e-12,
        "inlet flux {inflow} vs {exact}"
    );
}
