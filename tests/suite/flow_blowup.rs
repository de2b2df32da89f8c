//! A run that blows up stops with a message naming the step, the time and the
//! cell; the checkpoints written before stay intact and the run resumes from the
//! last one. The blow-up is forced: a uniform body force accelerates a periodic
//! flow at a fixed time step, so the CFL number dt·|u|/h grows linearly (exact:
//! u = a t) until it passes the limit.

use octograin::flow::{Boundaries, Flow, FlowError, FlowParams, NoHooks};
use octograin::octree::{Domain, Tree};
use octograin::parallel::{Comm, Partition};
use std::path::Path;

#[test]
fn forced_blow_up_stops_cleanly_and_resumes_from_the_last_checkpoint() {
    let c = Comm::Serial;
    let dir =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("flow_blowup_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let d = Domain::new([1, 1, 1], [0.0; 3], 1.0, [true; 3]).unwrap();
    let tree = Tree::uniform(d.clone(), 3);
    // h = 1/8, dt = 0.01, a = 50: CFL = dt a t / h reaches 1.5 at t = 0.375 (step 38)
    let params = FlowParams {
        nu: 0.01,
        fixed_dt: Some(0.01),
        body_force: [50.0, 0.0, 0.0],
        cfl_limit: 1.5,
        ..FlowParams::default()
    };
    let swirl = |x: [f64; 3]| [0.1 * (std::f64::consts::TAU * x[1]).sin(), 0.0, 0.0];
    let mut flow = Flow::new(
        &c,
        tree.clone(),
        Partition::uniform(&tree, 1),
        Boundaries::walls(&d),
        params.clone(),
        swirl,
    )
    .unwrap();
    flow.check_fixed_dt(&c).unwrap();
    let err = flow
        .run_steps(&c, &mut NoHooks, 100, 10, &dir, "blowup")
        .unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err.source, FlowError::Cfl { .. }), "{msg}");
    let FlowError::Cfl { step, time, .. } = err.source else {
        unreachable!()
    };
    assert!((36..=40).contains(&step), "blow-up at step {step}: {msg}");
    assert!((time - 0.01 * step as f64).abs() < 1e-12);
    assert!(
        msg.contains(&format!("step {step}"))
            && msg.contains("cell at")
            && msg.contains("blowup_000030.ckpt.h5"),
        "{msg}"
    );
    let last = err.last_checkpoint.expect("checkpoints were written");
    for s in [10, 20, 30] {
        assert!(dir.join(format!("blowup_{s:06}.ckpt.h5")).exists());
    }
    // resume from the last good checkpoint and take a few good steps
    let mut resumed = Flow::load(&c, &last, Boundaries::walls(&d), params).unwrap();
    assert_eq!(resumed.step, 30);
    assert!((resumed.t - 0.3).abs() < 1e-12);
    resumed
        .run_steps(&c, &mut NoHooks, 3, 0, &dir, "blowup")
        .unwrap();
    // the mean velocity follows u = 0.1·mean(sin) + a t exactly (periodic, no walls)
    let n = resumed.n_own();
    let mean: f64 = (0..n).map(|i| resumed.u[0][i]).sum::<f64>() / n as f64;
    assert!(
        (mean - 50.0 * resumed.t).abs() < 1e-6 * 50.0 * resumed.t,
        "mean u {mean} at t = {}",
        resumed.t
    );
    // a truncated checkpoint is refused, naming the file
    let bad = dir.join("corrupt.ckpt.h5");
    let bytes = std::fs::read(&last).unwrap();
    std::fs::write(&bad, &bytes[..bytes.len() / 2]).unwrap();
    let e = Flow::load(&c, &bad, Boundaries::walls(&d), FlowParams::default())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("corrupt.ckpt.h5"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
