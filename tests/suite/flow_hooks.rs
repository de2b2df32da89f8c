//! The coupling hook: an acceleration given through `Hooks::accelerate` acts as a
//! body force does, on the faces and (through the projection's cell average) on
//! the cells. Reference: exact identity — a uniform hook acceleration gives the
//! same bits as the same `body_force`. A hook that fails stops the step with its
//! own error.

use octograin::flow::{Boundaries, Flow, FlowError, FlowMesh, FlowParams, Hooks, NoHooks};
use octograin::octree::{Domain, Tree};
use octograin::parallel::{Comm, Partition};
use std::f64::consts::TAU;

struct Push(f64);
impl Hooks for Push {
    type Error = FlowError;
    fn accelerate(
        &mut self,
        m: &FlowMesh,
        _t: f64,
        _dt: f64,
        af: &mut [f64],
        _abf: &mut [f64],
    ) -> Result<(), FlowError> {
        for k in 0..m.faces.len() {
            if m.axis(k) == 0 {
                af[k] += self.0;
            }
        }
        Ok(())
    }
}

#[test]
fn a_hook_acceleration_is_a_body_force() {
    let c = Comm::Serial;
    let d = Domain::new([1, 1, 1], [0.0; 3], 1.0, [true; 3]).unwrap();
    let mut t = Tree::uniform(d.clone(), 3);
    t.refine_where(4, |k| d.cell_centre(k)[2] > 0.5);
    let init = |x: [f64; 3]| [(TAU * x[1]).sin(), 0.0, (TAU * x[0]).cos()];
    let make = |a: f64| {
        let part = Partition::uniform(&t, 1);
        let params = FlowParams {
            nu: 0.01,
            body_force: [a, 0.0, 0.0],
            ..FlowParams::default()
        };
        Flow::new(&c, t.clone(), part, Boundaries::walls(&d), params, init).unwrap()
    };
    let mut body = make(2.0);
    let mut hooked = make(0.0);
    for _ in 0..5 {
        body.advance(&c, &mut NoHooks).unwrap();
        hooked.advance(&c, &mut Push(2.0)).unwrap();
    }
    let n = body.n_own();
    for k in 0..3 {
        assert!(
            body.u[k][..n]
                .iter()
                .zip(&hooked.u[k][..n])
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "component {k}"
        );
    }
    // the mean x velocity gained a·t
    let mean: f64 = (0..n).map(|i| hooked.mesh.volume(i) * hooked.u[0][i]).sum();
    assert!(
        (mean - 2.0 * hooked.t).abs() < 1e-9,
        "mean {mean} vs {}",
        2.0 * hooked.t
    );
}

/// A hook's own error type, which a flow error converts into.
#[derive(Debug)]
enum Refused {
    Hook(u64),
    Flow(FlowError),
}
impl From<FlowError> for Refused {
    fn from(e: FlowError) -> Self {
        Refused::Flow(e)
    }
}

/// Fails inside the viscous solve once called more than `.0` times (`.1` calls).
struct FailsAt(u64, u64);
impl Hooks for FailsAt {
    type Error = Refused;
    fn accelerate_viscous(
        &mut self,
        _at: &octograin::flow::HookState,
        _ac: &mut [Vec<f64>; 3],
    ) -> Result<(), Refused> {
        self.1 += 1;
        if self.1 > self.0 {
            return Err(Refused::Hook(self.1));
        }
        Ok(())
    }
}

/// Reference: exact — a hook that fails stops the step with its own error, before
/// the clock moves; the steps before it ran as without the hook.
#[test]
fn a_hook_error_stops_the_step() {
    let c = Comm::Serial;
    let d = Domain::new([1, 1, 1], [0.0; 3], 1.0, [true; 3]).unwrap();
    let t = Tree::uniform(d.clone(), 3);
    let params = FlowParams {
        nu: 0.01,
        ..FlowParams::default()
    };
    let init = |x: [f64; 3]| [(TAU * x[1]).sin(), 0.0, 0.0];
    let part = Partition::uniform(&t, 1);
    let mut flow = Flow::new(&c, t, part, Boundaries::walls(&d), params, init).unwrap();
    let mut hook = FailsAt(2, 0);
    for _ in 0..2 {
        flow.advance(&c, &mut hook).unwrap();
    }
    let (step, time) = (flow.step, flow.t);
    match flow.advance(&c, &mut hook) {
        Err(Refused::Hook(3)) => {}
        Err(Refused::Flow(e)) => panic!("expected the hook's error, got {e}"),
        other => panic!("expected the hook's error, got {other:?}"),
    }
    assert_eq!((flow.step, flow.t), (step, time));
}
