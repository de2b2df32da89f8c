//! The volume-averaged form (seed eqs. 9–10, `flow::voidage`):
//! - ε = 1 everywhere is the plain solver, bit for bit (reference: exact identity);
//! - a stream through a porous plug, ε(x) = 1 − ½ e^{−((x − ½)/0.1)²}, between an
//!   inlet and an outflow: continuity ∇·(εu) = 0 makes the flux ε_f u_f through
//!   every x-face the inlet's, U (reference: exact, 1-D mass conservation);
//! - a bed of ε = ½ right against the inlet: the inlet's velocity is the
//!   superficial one, so the flux ε_f u_f through every x-face is U (reference:
//!   exact, 1-D mass conservation) and the interstitial velocity 2U;
//! - a voidage outside (0, 1] is refused with the cell named.

use octograin::flow::{Boundaries, Flow, FlowParams, NoHooks, Wall};
use octograin::octree::{Domain, Tree};
use octograin::parallel::{Comm, Partition};

fn adapted_box() -> (Tree, Boundaries) {
    let d = Domain::new([2, 1, 1], [0.0; 3], 0.5, [false, false, true]).unwrap();
    let mut t = Tree::uniform(d.clone(), 3);
    t.refine_where(4, |k| {
        let c = d.cell_centre(k);
        c[1] > 0.35
    });
    let mut bc = Boundaries::walls(&d);
    bc.sides[3] = Wall::NoSlip {
        velocity: [1.0, 0.0, 0.0],
    };
    (t, bc)
}

#[test]
fn unit_voidage_is_the_plain_solver_bit_for_bit() {
    let c = Comm::Serial;
    let params = FlowParams {
        nu: 0.01,
        tolerance: 1e-9,
        body_force: [0.0, -1.0, 0.0],
        ..FlowParams::default()
    };
    let make = || {
        let (t, bc) = adapted_box();
        let part = Partition::uniform(&t, 1);
        Flow::new(&c, t, part, bc, params.clone(), |x| {
            [0.0, 0.0, (6.0 * x[0]).sin()]
        })
        .unwrap()
    };
    let mut plain = make();
    let mut meso = make();
    let n = meso.n_own();
    meso.set_voidage(&c, &vec![1.0; n]).unwrap();
    for _ in 0..6 {
        plain.advance(&c, &mut NoHooks).unwrap();
        meso.advance(&c, &mut NoHooks).unwrap();
    }
    for k in 0..3 {
        let same = plain.u[k][..n]
            .iter()
            .zip(&meso.u[k][..n])
            .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(same, "component {k} differs with ε = 1");
    }
    assert_eq!(plain.uf, meso.uf);
}

#[test]
fn the_flux_through_a_porous_plug_is_the_inlets() {
    let c = Comm::Serial;
    let d = Domain::new([4, 1, 1], [0.0; 3], 0.25, [false, true, true]).unwrap();
    let t = Tree::uniform(d.clone(), 3);
    let part = Partition::uniform(&t, 1);
    let u_in = 1.0;
    let mut bc = Boundaries::walls(&d);
    bc.sides[0] = Wall::Inlet {
        velocity: [u_in, 0.0, 0.0],
    };
    bc.sides[1] = Wall::Outflow;
    let params = FlowParams {
        nu: 0.01,
        tolerance: 1e-10,
        ..FlowParams::default()
    };
    let mut flow = Flow::new(&c, t, part, bc, params, |_| [u_in, 0.0, 0.0]).unwrap();
    let eps = |x: f64| 1.0 - 0.5 * (-((x - 0.5) / 0.1f64).powi(2)).exp();
    let n = flow.n_own();
    let e: Vec<f64> = (0..n).map(|i| eps(flow.mesh.centre(i)[0])).collect();
    flow.set_voidage(&c, &e).unwrap();
    for _ in 0..20 {
        let st = flow.advance(&c, &mut NoHooks).unwrap();
        assert!(
            st.max_divergence < 1e-7,
            "mass defect {}",
            st.max_divergence
        );
    }
    let v = flow.voidage.as_ref().unwrap();
    let worst = flow
        .mesh
        .faces
        .iter()
        .enumerate()
        .filter(|(k, _)| flow.mesh.axis(*k) == 0)
        .map(|(k, _)| (v.face[k] * flow.uf[k] - u_in).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-7 * u_in, "ε_f u_f deviates from U by {worst:e}");
    // the stream speeds up through the plug: u ≈ U/ε at its centre
    let mid = (0..n)
        .min_by(|&a, &b| {
            let da = (flow.mesh.centre(a)[0] - 0.5).abs();
            let db = (flow.mesh.centre(b)[0] - 0.5).abs();
            da.partial_cmp(&db).unwrap()
        })
        .unwrap();
    let expect = u_in / eps(flow.mesh.centre(mid)[0]);
    assert!(
        (flow.u[0][mid] - expect).abs() < 0.1 * expect,
        "u {} vs U/ε {expect}",
        flow.u[0][mid]
    );
}

#[test]
fn an_inlet_against_a_bed_blows_in_the_superficial_velocity() {
    let c = Comm::Serial;
    let d = Domain::new([4, 1, 1], [0.0; 3], 0.25, [false, true, true]).unwrap();
    let t = Tree::uniform(d.clone(), 3);
    let part = Partition::uniform(&t, 1);
    let u_in = 1.0;
    let mut bc = Boundaries::walls(&d);
    bc.sides[0] = Wall::Inlet {
        velocity: [u_in, 0.0, 0.0],
    };
    bc.sides[1] = Wall::Outflow;
    let params = FlowParams {
        nu: 0.01,
        tolerance: 1e-10,
        ..FlowParams::default()
    };
    let mut flow = Flow::new(&c, t, part, bc, params, |_| [2.0 * u_in, 0.0, 0.0]).unwrap();
    let n = flow.n_own();
    flow.set_voidage(&c, &vec![0.5; n]).unwrap();
    for _ in 0..10 {
        flow.advance(&c, &mut NoHooks).unwrap();
    }
    let v = flow.voidage.as_ref().unwrap();
    let worst = flow
        .mesh
        .faces
        .iter()
        .enumerate()
        .filter(|(k, _)| flow.mesh.axis(*k) == 0)
        .map(|(k, _)| (v.face[k] * flow.uf[k] - u_in).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-7 * u_in, "ε_f u_f deviates from U by {worst:e}");
    // the cells' velocity is the interstitial U/ε away from the sides
    let mid = (0..n)
        .min_by(|&a, &b| {
            let da = (flow.mesh.centre(a)[0] - 0.5).abs();
            let db = (flow.mesh.centre(b)[0] - 0.5).abs();
            da.total_cmp(&db)
        })
        .unwrap();
    let u = flow.u[0][mid];
    assert!((u - 2.0 * u_in).abs() < 0.1 * u_in, "u {u} vs U/ε = 2");
}

#[test]
fn a_voidage_outside_the_unit_interval_is_refused() {
    let c = Comm::Serial;
    let (t, bc) = adapted_box();
    let part = Partition::uniform(&t, 1);
    let mut flow = Flow::new(&c, t, part, bc, FlowParams::default(), |_| [0.0; 3]).unwrap();
    let n = flow.n_own();
    let mut e = vec![0.5; n];
    e[7] = 1.5;
    let msg = flow.set_voidage(&c, &e).unwrap_err().to_string();
    assert!(msg.contains("1.5") && msg.contains("(0, 1]"), "{msg}");
    let msg = flow.set_voidage(&c, &e[..3]).unwrap_err().to_string();
    assert!(msg.contains("owns"), "{msg}");
}
