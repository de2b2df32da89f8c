//! Navier–Stokes against an exact 3-D solution: the Arnold–Beltrami–Childress flow
//! u = (sin kz + cos ky, sin kx + cos kz, sin ky + cos kx) is a Beltrami field
//! (∇×u = k u), so (u·∇)u = ∇(|u|²/2) and it decays exactly as e^{−νk²t}
//! (Ethier & Steinman 1994 use the same property). Periodic unit box, k = 2π.

use octograin::flow::{Boundaries, Flow, FlowParams, NoHooks};
use octograin::octree::{Domain, Tree};
use octograin::parallel::{reduce, Comm, Partition};
use std::f64::consts::PI;

fn abc(x: [f64; 3], s: f64) -> [f64; 3] {
    let k = 2.0 * PI;
    [
        s * ((k * x[2]).sin() + (k * x[1]).cos()),
        s * ((k * x[0]).sin() + (k * x[2]).cos()),
        s * ((k * x[1]).sin() + (k * x[0]).cos()),
    ]
}

fn run(level: u8, nu: f64, t_end: f64) -> (f64, f64, usize) {
    let c = Comm::Serial;
    let d = Domain::new([1, 1, 1], [0.0; 3], 1.0, [true; 3]).unwrap();
    let tree = Tree::uniform(d.clone(), level);
    let part = Partition::uniform(&tree, 1);
    let bc = Boundaries::walls(&d);
    let params = FlowParams {
        nu,
        cfl: 0.5,
        tolerance: 1e-10,
        ..FlowParams::default()
    };
    let mut flow = Flow::new(&c, tree, part, bc, params, |x| abc(x, 1.0)).unwrap();
    let mut max_div_ratio: f64 = 0.0;
    while flow.t < t_end - 1e-12 {
        flow.params.dt_max = t_end - flow.t;
        let st = flow.advance(&c, &mut NoHooks).unwrap();
        max_div_ratio = max_div_ratio.max(st.divergence_after / st.divergence_before.max(1e-300));
    }
    let decay = (-nu * 4.0 * PI * PI * flow.t).exp();
    let n = flow.n_own();
    let m = &flow.mesh;
    let err = reduce::sum_by(&c, n, |i| {
        let e = abc(m.centre(i), decay);
        m.volume(i)
            * ((flow.u[0][i] - e[0]).powi(2)
                + (flow.u[1][i] - e[1]).powi(2)
                + (flow.u[2][i] - e[2]).powi(2))
    })
    .sqrt();
    (err, max_div_ratio, flow.step as usize)
}

#[test]
fn beltrami_flow_converges_at_second_order() {
    let (e1, d1, _) = run(4, 0.05, 0.1);
    let (e2, d2, _) = run(5, 0.05, 0.1);
    let order = (e1 / e2).log2();
    println!("errors {e1:.3e} {e2:.3e} order {order:.2}, divergence ratios {d1:.1e} {d2:.1e}");
    assert!(order >= 1.8, "velocity L2 order {order}");
    // every projection leaves the face divergence at the solver's relative tolerance
    assert!(
        d1 <= 1e-10 * 1.01 && d2 <= 1e-10 * 1.01,
        "divergence ratio {d1} {d2}"
    );
}
